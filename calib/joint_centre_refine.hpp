#pragma once
/// \file
/// Robust refinement of the closed-form joint estimates with Ceres: the same
/// geometric models minimised with a Huber loss per frame, so frames that do
/// not fit (a marker swap, a skin jump, a frame where the joint is not a ball
/// joint) are down-weighted automatically instead of dragging the estimate.
///
/// - SCoRE model: per frame r_i = R_p,i c_p + t_p,i − R_d,i c_d − t_d,i
///   (3 residuals, metres; both segments move), unknowns c_p, c_d.
/// - Sphere model: per frame r_i,k = |v_ik − c| − ρ_k over the child markers k
///   visible in frame i (v in the parent frame), unknowns c and radii ρ_k.
/// - SARA: the SCoRE residual robustly minimised, then the axis from the
///   stacked system weighted by the final robust weights (joint_axis.hpp).
///
/// The loss of frame i is Huber(|r_i|²) with scale δ (metres): quadratic for
/// |r_i| ≤ δ, linear beyond; the frame's effective weight is min(1, δ/|r_i|).
/// With huber_scale = 0, δ is set automatically to huber_factor × the median
/// frame residual of the starting estimate.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calib/joint_axis.hpp"
#include "calib/joint_centre.hpp"
#include "calib/segment_pose.hpp"

namespace bodytwin::calib {

/// Options of the robust refinement.
struct RefineOptions {
  /// Huber scale δ in metres; 0 = automatic (see huber_factor).
  double huber_scale = 0.0;
  /// Automatic δ = huber_factor × median frame residual of the start. 2 keeps
  /// about 90 % of Gaussian-noise frames at full weight.
  double huber_factor = 2.0;
  /// Levenberg–Marquardt iteration limit.
  int max_iterations = 50;
  /// Ceres function tolerance (relative cost change that counts as converged).
  double function_tolerance = 1e-10;
  /// Threads for Ceres' residual evaluation (the machine may be shared).
  int num_threads = 1;
  /// Empty if valid, else the reason.
  std::string validate() const;
};

/// Outcome of a refinement (never claims more than Ceres reported).
struct RefineSummary {
  enum class Status { Converged, NoConvergence, Failed };
  Status status = Status::Failed;
  std::string message;  ///< Ceres' termination message
  int iterations = 0;
  double initial_cost = 0;      ///< ½ Σ ρ(|r|²) at the start, m²
  double final_cost = 0;        ///< at the end, m²
  double huber_scale = 0;       ///< δ used, metres
  Eigen::VectorXd weights;      ///< per frame min(1, δ/|r_i|) at the end; 0 for unused frames
  int downweighted_frames = 0;  ///< frames with weight < 1
  /// True if Ceres says the solution is usable (converged or ran out of
  /// iterations with a decreased cost).
  bool usable() const { return status != Status::Failed; }
  /// One line: status, iterations, costs, δ and down-weighted frames.
  std::string brief() const;
};

/// Refines SCoRE's c_p, c_d (metres, in/out). Frames without both poses are ignored.
RefineSummary refine_score(const SegmentPoses& parent, const SegmentPoses& child, Eigen::Vector3d& c_parent,
                           Eigen::Vector3d& c_child, const RefineOptions& options = {});

/// Refines a sphere fit of `points` (child markers in the parent frame,
/// markers_in_parent_frame): centre and radii in/out, metres.
RefineSummary refine_sphere(const std::vector<Eigen::Matrix3Xd>& points, Eigen::Vector3d& center,
                            Eigen::VectorXd& radius, const RefineOptions& options = {});

/// Refines a SARA fit (in/out): robust SCoRE residual, then SARA on the
/// robustly weighted system.
RefineSummary refine_sara(const SegmentPoses& parent, const SegmentPoses& child, SaraFit& fit,
                          const RefineOptions& options = {});

}  // namespace bodytwin::calib
