#pragma once
/// \file
/// Inverse kinematics: the model's generalized coordinates that best place
/// its markers (Model::markers, the URDF's marker_<NAME> links written by
/// `bodytwin scale`) on the measured ones, frame by frame — weighted least
/// squares (Lu & O'Connor 1999, "Bone position estimation from skin marker
/// co-ordinates using global optimisation with joint constraints", J Biomech
/// 32:129; OpenSim's InverseKinematicsTool solves the same problem):
///     min_q  Σ_m w_m ‖p_m(q) − x_m‖²   subject to  q_min ≤ q ≤ q_max,
/// with p_m the model marker in the lab frame and x_m the measured one.
/// Solved with Ceres (trust-region Levenberg–Marquardt, analytic Jacobian
/// from model/kinematics.hpp's point Jacobians, joint limits as bounds),
/// each frame warm-started from the previous one. The first solved frame
/// starts from the pelvis placed on the markers' centroid, facing each of
/// four headings in turn (the best fit is kept), so a walk along −x or +y
/// needs no hint.
///
/// A marker missing in a frame (NaN) is left out of that frame; a frame with
/// fewer than `min_markers` usable markers, or less than `min_fraction` of
/// them, is not solved (its row of q is NaN, with a warning). Units: SI
/// (m, rad) in and out.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "calib/recording.hpp"
#include "core/progress.hpp"
#include "model/model.hpp"

namespace bodytwin::calib {

struct IkOptions {
  /// Weight of each marker by name; markers not listed weigh `default_weight`.
  std::map<std::string, double> weights;
  double default_weight = 1.0;
  /// A frame needs at least this many of the model's markers (4 fix a rigid
  /// pelvis; fewer leave the pose undetermined) ...
  int min_markers = 4;
  /// ... and at least this fraction of the model markers the trial has: a
  /// frame at the edge of the capture volume that sees 4 of 30 markers fits
  /// them exactly with a meaningless pose of the unseen limbs.
  double min_fraction = 0.5;
  long first_frame = 0;  ///< 0-based, inclusive
  long last_frame = -1;  ///< 0-based, inclusive; -1 = the last
  int max_iterations = 100;
  /// "" if usable, else one line naming the bad option.
  std::string validate() const;
};

/// One frame's fit.
struct IkFrame {
  double time = 0;         ///< [s]
  bool solved = false;     ///< false: too few markers (q is NaN)
  int markers = 0;         ///< markers used
  double rms = 0;          ///< [m] root mean square marker error (unweighted)
  double max = 0;          ///< [m] largest marker error
  std::string worst;       ///< the marker with the largest error
  int iterations = 0;      ///< Ceres iterations
  bool converged = false;  ///< Ceres reported CONVERGENCE
};

struct IkSummary {
  std::vector<std::string> dofs;  ///< the model's DoF names, the columns of q
  Eigen::MatrixXd q;              ///< frames × nv [rad | m]; NaN rows for unsolved frames
  std::vector<IkFrame> frames;
  std::vector<std::string> markers;      ///< model markers found in the trial
  std::vector<std::string> warnings;     ///< markers not in the model, unsolved or unconverged frames
  int solved = 0, converged = 0;         ///< frame counts
  double median_rms = 0, worst_rms = 0;  ///< [m] over solved frames
};

/// Fits every frame in options' range. Throws InputError when fewer than
/// options.min_markers of the model's markers are in the trial at all (the
/// message names the trial, the model's markers and what the trial has),
/// and for bad options.
IkSummary inverse_kinematics(const Model& model, const Recording& trial, const IkOptions& options = {},
                             const Progress& progress = {});

}  // namespace bodytwin::calib
