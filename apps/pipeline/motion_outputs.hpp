#pragma once
/// \file
/// The files of inverse kinematics and inverse dynamics, one writer for
/// `bodytwin ik`, `bodytwin id` and the pipeline's motion step:
///   <prefix>ik.mot   OpenSim motion: time, one column per DoF, rotations in
///                    degrees (inDegrees=yes), translations in m; under an
///                    OpenSim model's coordinate names when asked (ik.csv
///                    and id.csv keep bodytwin's)
///   <prefix>ik.csv   the same in SI (rad, m)
///   <prefix>marker_errors.csv  per frame: solved, markers used, RMS and
///                    largest marker error [m], which marker, Ceres iterations
///   <prefix>marker_errors.svg
///   <prefix>angles.svg   hip, knee, ankle (right) and lumbar angles [deg]
///   <prefix>id.sto   OpenSim storage: <dof>_moment [N·m], <dof>_force [N]
///   <prefix>id.csv   identify-muscles' --inverse-dynamics format: time,
///                    q_DOF [rad], qdot_DOF [rad/s], tau_DOF [N·m | N]
///   <prefix>moments.svg  hip, knee, ankle (right) and lumbar moments
///   <prefix>moments_clinical.csv  with MotionPlotOptions::clinical: time [s]
///                    (and gait_cycle_pct), then the sagittal moments in the
///                    clinical convention, per kg of model mass [N·m/kg]:
///                    hip_extensor_{r,l}, knee_extensor_{r,l},
///                    ankle_plantarflexor_{r,l}, lumbar_extensor
///
/// Sign convention: every moment is the net internal moment about the DoF's
/// axis, positive in the DoF's own direction (hip/knee/lumbar flexion, ankle
/// dorsiflexion), in id.sto, id.csv and moments.svg alike. The clinical option
/// (Plug-in-Gait's convention) negates the sagittal ones, so that extensor
/// and plantarflexor moments are positive, and divides by the model's mass.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "calib/gait_cycle.hpp"
#include "calib/inverse_dynamics.hpp"
#include "calib/inverse_kinematics.hpp"
#include "calib/opensim_names.hpp"
#include "calib/opensim_table.hpp"
#include "calib/recording.hpp"
#include "model/model.hpp"

namespace bodytwin::pipeline {

/// Writes one named file (atomically, never over an input).
using WriteFile = std::function<void(const std::string& name, const std::string& content)>;
/// The OpenSim model whose coordinate names ik.mot and id.sto use
/// (calib/opensim_names.hpp); none: bodytwin's DoF names.
using OpenSimNames = std::optional<calib::OpenSimGaitModel>;

/// How angles.svg and moments.svg show time and moments.
struct MotionPlotOptions {
  /// Time axes in % of this gait cycle, only the samples inside it; none: time [s].
  std::optional<calib::GaitCycle> cycle;
  /// moments.svg in the clinical convention (see above) and moments_clinical.csv.
  bool clinical = false;
};

void write_ik_files(const Model& model, const calib::IkSummary& ik, const std::string& prefix, const WriteFile& write,
                    const OpenSimNames& names = {}, const MotionPlotOptions& plot = {});
void write_id_files(const Model& model, const calib::IdSummary& id, const std::string& prefix, const WriteFile& write,
                    const OpenSimNames& names = {}, const MotionPlotOptions& plot = {});

/// {"side", "start_s", "end_s", "source"}: the cycle a summary reports.
nlohmann::json gait_cycle_json(const calib::GaitCycle& cycle);

/// The IK motion for the report's 3D view: at most max_frames solved frames
/// (every k-th), q per frame in `dofs` order, and the measured positions of
/// the fitted markers in the same frames (null where the marker is missing).
/// `first_frame` is the trial frame of the summary's first frame.
nlohmann::json ik_playback_json(const calib::IkSummary& ik, const calib::Recording& trial, long first_frame,
                                int max_frames = 200);

/// The summaries `bodytwin ik` / `bodytwin id` print and the motion step records.
nlohmann::json ik_json(const calib::IkSummary& ik);
nlohmann::json id_json(const calib::IdSummary& id);

/// The IK solution as ID's input: the longest run of solved frames (q rows
/// in model DoF order, times), with a warning for the rows left out. Throws
/// InputError naming `source` when a model DoF has no column or fewer than 5
/// consecutive frames were solved.
Eigen::MatrixXd solved_motion(const calib::OpenSimTable& motion, const Model& model, const std::string& source,
                              std::vector<double>& time, std::vector<std::string>& warnings);

/// The IK summary as a motion table in SI (the columns of `bodytwin ik`'s ik.csv).
calib::OpenSimTable ik_motion_si(const calib::IkSummary& ik);

}  // namespace bodytwin::pipeline
