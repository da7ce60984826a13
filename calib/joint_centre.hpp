#pragma once
/// \file
/// Closed-form centre-of-rotation estimators between a parent (proximal) and a
/// child (distal) segment whose poses are known per frame (segment_pose.hpp):
///
/// - Sphere fit (Gamage & Lasenby 2002, J. Biomech. 35:87-93): the child's
///   markers v_ik expressed in the parent frame move on spheres about the
///   centre c. Linear system A·c = b with
///     A = 2·Σ_k [mean_i(v v^T) − v̄_k v̄_k^T],
///     b = Σ_k [mean_i(|v|² v) − mean_i(|v|²)·v̄_k],
///   optionally with the bias compensation of Halvorsen 2003 (J. Biomech.
///   36:999-1008): marker noise σ² biases b by 2σ²·Σ_k(v̄_k − c); iterate
///   c = A⁻¹(b − 2σ̂²·Σ_k(v̄_k − c)) with σ̂² from the radial residuals.
/// - SCoRE (Ehrig et al. 2006, J. Biomech. 39:2798-2809): local points c_p,
///   c_d with R_p c_p + t_p = R_d c_d + t_d in every frame; least squares on
///   the stacked system [R_p  −R_d]·[c_p; c_d] = t_d − t_p.
///
/// Units: metres; c_parent in the parent's segment frame, c_child in the
/// child's. Frame weights `w` (size N, >= 0) select and weight frames: the
/// bootstrap passes resampling counts, the robust refinement its weights.
/// Frames without a valid pose of both segments are ignored.

#include <Eigen/Core>
#include <vector>

#include "calib/segment_pose.hpp"

namespace bodytwin::calib {

/// The 6-unknown stacked pose system Σ_i w_i A_iᵀA_i x = Σ_i w_i A_iᵀ b_i of
/// SCoRE and SARA with A_i = [R_p,i  −R_d,i], b_i = t_d,i − t_p,i.
struct PoseSystem {
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();  ///< Σ w AᵀA
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();     ///< Σ w Aᵀb, metres
  double weight = 0;                                                         ///< Σ w over the frames used
  int frames = 0;                                                            ///< frames with w > 0 and both poses valid
};

/// Accumulates the stacked system (Ehrig 2006, eq. 6) over the frames with
/// w_i > 0 and both poses valid. Empty `w` means weight 1 for every frame.
PoseSystem accumulate_pose_system(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::VectorXd& w = {});

/// Singular values of the stacked system scaled by 1/sqrt(Σw), ascending.
/// They are dimensionless (A's rows are rotation matrices, so each lies in
/// [0, √2]); the smallest is the conditioning of a centre estimate: about
/// half the RMS rotation angle (rad) of the child relative to the parent in
/// the least-excited direction, ~0 for a pure hinge or no motion.
Eigen::Matrix<double, 6, 1> pose_system_singular_values(const PoseSystem& s);

/// Removes the leading bias that marker noise puts into the stacked system
/// (this project's derivation, the SCoRE counterpart of Halvorsen's sphere-fit
/// compensation): a fitted rotation R̃ = R·exp([δ]×) with body-frame error
/// covariance Σ (rotation_noise_covariance) has E[R̃] = R·M, M = I + ½(Σ − tr Σ·I),
/// so Σ R̃_pᵀR̃_d and the right-hand side are shrunk by M_p, M_d; they are
/// unshrunk here. The pose translations (marker centroids) are independent of
/// the rotation errors, so no other term is biased. σ² comes from each
/// segment's fit residuals (marker_noise_variance).
PoseSystem compensate_pose_noise(const PoseSystem& system, const SegmentPoses& parent, const SegmentPoses& child);

/// SCoRE result; metres.
struct ScoreFit {
  Eigen::Vector3d centre_parent = Eigen::Vector3d::Zero();  ///< c_p, parent frame
  Eigen::Vector3d centre_child = Eigen::Vector3d::Zero();   ///< c_d, child frame
  Eigen::Matrix<double, 6, 1> singular_values;              ///< see pose_system_singular_values
};

/// SCoRE least squares, with compensate_pose_noise unless `compensate` is
/// false (the plain Ehrig 2006 estimate). Throws NumericalError if no frame
/// is usable or the system is exactly singular (the caller checks
/// conditioning for "too small").
ScoreFit score_fit(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::VectorXd& w = {},
                   bool compensate = true);

/// Per-frame SCoRE residual |R_p c_p + t_p − R_d c_d − t_d| (metres); NaN
/// where a pose is missing.
Eigen::VectorXd score_residuals(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::Vector3d& c_parent,
                                const Eigen::Vector3d& c_child);

/// The child's markers in the parent's frame per frame: column i of element k
/// is R_p,iᵀ(m_k,i − t_p,i), NaN where the marker or the parent pose is missing.
std::vector<Eigen::Matrix3Xd> markers_in_parent_frame(const SegmentPoses& parent,
                                                      const std::vector<MarkerTrajectory>& child_markers);

/// Options of sphere_fit.
struct SphereFitOptions {
  /// Halvorsen's bias compensation (default on: without it marker noise pulls
  /// the centre towards the markers, the more the smaller the range of motion).
  bool bias_compensation = true;
  /// Fixed-point iterations of the compensation.
  int max_iterations = 100;
  /// Stop when the centre moves less than this between iterations (metres).
  double tolerance = 1e-10;
};

/// Sphere-fit result; metres, in the frame of the points (the parent frame).
struct SphereFit {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::VectorXd radius;     ///< per marker, mean distance to the centre
  double sigma = 0;           ///< σ̂, RMS radial residual (metres)
  double min_eigenvalue = 0;  ///< of A / (2·K): the conditioning of the fit (m²)
  int iterations = 0;         ///< bias-compensation iterations run
  bool converged = true;      ///< false if max_iterations was reached
};

/// Gamage–Lasenby sphere fit (+ Halvorsen compensation) of `points` (per
/// marker 3 × N, NaN = missing) with frame weights `w` (empty: all 1).
/// Throws NumericalError if fewer than 4 weighted frames or A is singular.
SphereFit sphere_fit(const std::vector<Eigen::Matrix3Xd>& points, const Eigen::VectorXd& w = {},
                     const SphereFitOptions& options = {});

/// Per-frame RMS over visible markers of |v_ik − c| − r_k (metres); NaN where
/// no marker is visible.
Eigen::VectorXd sphere_residuals(const std::vector<Eigen::Matrix3Xd>& points, const Eigen::Vector3d& center,
                                 const Eigen::VectorXd& radius);

/// Maps a centre known in the parent frame into the child frame: the mean over
/// the valid frames of R_d,iᵀ(R_p,i c_p + t_p,i − t_d,i) (weighted by w).
Eigen::Vector3d parent_point_in_child(const SegmentPoses& parent, const SegmentPoses& child,
                                      const Eigen::Vector3d& c_parent, const Eigen::VectorXd& w = {});

}  // namespace bodytwin::calib
