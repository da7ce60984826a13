#pragma once
/// \file
/// Pose of a rigid segment in every frame of a trial from the segment's skin
/// markers: a least-squares rigid fit (SVD / Kabsch; Söderkvist & Wedin 1993,
/// J. Biomech. 26(12):1473-1477) of the marker geometry of a reference frame
/// (static trial, or the trial's first fully visible frame) to each frame.
///
/// Units and frames: metres throughout; positions are in the lab frame. The
/// *segment frame* is defined by the reference geometry: origin at the
/// centroid of the segment's markers in the reference frame, axes parallel to
/// the lab axes at that instant. A pose (R, t) maps segment coordinates to lab
/// coordinates: x_lab = R·x_seg + t.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace bodytwin::calib {

/// One marker's trajectory: N frames × 3 (x, y, z) in metres, lab frame; a row
/// containing NaN means the marker is not visible in that frame.
using MarkerTrajectory = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// Marker positions of a segment in its own frame (column k = marker k) and
/// where that frame sits in the lab at the reference instant.
struct SegmentGeometry {
  Eigen::Matrix3Xd local;                                ///< 3 × K, metres, segment frame
  Eigen::Vector3d origin_lab = Eigen::Vector3d::Zero();  ///< reference centroid, metres, lab
  std::vector<std::string> marker_names;                 ///< optional, for messages
};

/// Reference geometry from a static trial: each marker's mean over the
/// frames where it is visible. Throws InputError naming `what` (e.g.
/// "--static FILE") and the marker if a marker is never visible, and
/// InputError if the markers are fewer than 3 or (nearly) collinear.
SegmentGeometry geometry_from_static(const std::vector<MarkerTrajectory>& markers,
                                     const std::vector<std::string>& names, const std::string& what);

/// Reference geometry from the first frame of a movement trial in which every
/// marker is visible. Throws InputError (naming `what`) if no such frame exists.
SegmentGeometry geometry_from_first_frame(const std::vector<MarkerTrajectory>& markers,
                                          const std::vector<std::string>& names, const std::string& what);

/// Options of fit_segment_poses.
struct PoseFitOptions {
  /// Fewest visible markers for a frame to get a pose (3 is the minimum that
  /// fixes a rigid pose; more make the fit robust to one bad marker).
  int min_markers = 3;
  /// Visible markers whose spread (second singular value of the centred
  /// reference subset, metres) is below this are treated as collinear and the
  /// frame is skipped: a pose about their common line would be arbitrary.
  double min_spread = 1e-3;
  /// Empty if valid, else the reason.
  std::string validate() const;
};

/// Per-frame poses of one segment.
struct SegmentPoses {
  std::vector<Eigen::Matrix3d> R;  ///< segment -> lab rotation per frame (identity if invalid)
  std::vector<Eigen::Vector3d> t;  ///< segment origin in the lab per frame, metres
  std::vector<char> valid;         ///< 1 if the frame has a pose
  Eigen::VectorXd residual;        ///< RMS marker fit residual per frame, metres (NaN if invalid)
  std::vector<int> markers_used;   ///< visible markers fitted per frame (0 if invalid)
  int skipped = 0;                 ///< frames without a pose (too few visible markers)
  SegmentGeometry geometry;        ///< the reference geometry that was fitted

  int frames() const { return static_cast<int>(valid.size()); }
  int valid_frames() const { return frames() - skipped; }
};

/// Marker noise σ̂² (m², per coordinate) estimated from the fit residuals:
/// Σ_i K_i·residual_i² / Σ_i (3·K_i − 6), the rigid fit using 6 of each frame's
/// 3·K_i coordinates. 0 if no frame has more than 2 markers.
double marker_noise_variance(const SegmentPoses& poses);

/// Covariance (rad², segment frame) of the rotation error of a rigid fit with
/// marker noise σ² per coordinate, to first order: σ²·(Σ_k |p_k|² I − p_k p_kᵀ)⁻¹
/// over the centred reference markers p_k (all markers visible).
Eigen::Matrix3d rotation_noise_covariance(const SegmentGeometry& geometry, double sigma2);

/// Least-squares rigid fit of `geometry` to every frame of `markers` (same
/// marker order as the geometry). Frames with fewer than
/// options.min_markers visible markers are skipped and counted. Throws
/// InputError if the marker count differs from the geometry or the
/// trajectories differ in length.
SegmentPoses fit_segment_poses(const std::vector<MarkerTrajectory>& markers, const SegmentGeometry& geometry,
                               const PoseFitOptions& options = {});

/// Rigid fit of a single frame: finds R, t minimising Σ_k w_k |R·p_k + t − q_k|²
/// over the columns with w_k > 0 (p = reference, q = observed). Returns the
/// RMS residual (metres). Söderkvist & Wedin 1993, eqs. 3–6.
double rigid_fit(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& q, const Eigen::VectorXd& w, Eigen::Matrix3d& R,
                 Eigen::Vector3d& t);

}  // namespace bodytwin::calib
