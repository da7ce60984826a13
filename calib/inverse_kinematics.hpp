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
///
/// Sagittal plane (`IkOptions::sagittal`): for a 2-D trial (every marker's
/// lateral coordinate y = 0, x forward, z up: a single camera view, or a
/// recording projected on the sagittal plane) the lateral coordinate carries
/// no information, and fitting it would pull left and right markers onto
/// each other. Only x and z are fitted, and every DoF that moves a point out
/// of the x–z plane at q = 0 (a revolute axis not along y, a slide with a
/// y component: root_ty, root_list, root_rotation, bending, rotations,
/// adductions, pronation, inversion) is held at 0, so the model moves as a
/// planar linkage (the planar model of Millard, Sreenivasa & Mombaur 2017,
/// Front Robot AI 4:41, fitted the same way).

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
  /// Fit only x and z and hold the out-of-plane DoFs at 0 (see above).
  bool sagittal = false;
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
  std::vector<std::string> held;         ///< DoFs held at 0 (sagittal fits)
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

/// Marker placement, the last step of OpenSim's Scale tool (its
/// MarkerPlacer): the model is fitted to the trial's `frame` (a standing
/// frame), then each of the model's markers seen there is moved, in its
/// body's frame, onto the measured position, so that the model's markers
/// describe where this person's markers sit rather than the template's
/// averages. A sagittal fit moves them in x and z only (their lateral
/// offset stays). The model's other markers (contact points) are unchanged.
struct MarkerPlacement {
  Model model;         ///< the model with its markers moved
  IkFrame before;      ///< the fit at `frame` before placement
  int moved = 0;       ///< markers moved
  double largest = 0;  ///< [m] the largest move
  std::string largest_marker;
};
MarkerPlacement place_markers(const Model& model, const Recording& trial, long frame, const IkOptions& options = {});

/// The DoFs a sagittal fit holds at 0: those whose motion at q = 0 leaves
/// the x–z plane (see above).
std::vector<int> out_of_plane_dofs(const Model& model);

}  // namespace bodytwin::calib
