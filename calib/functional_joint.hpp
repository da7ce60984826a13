#pragma once
/// \file
/// Functional joint calibration from a movement trial: the joint centre (ball
/// joints such as hip and shoulder, SCoRE or sphere fit) or hinge axis (knee,
/// elbow, SARA) between a parent and a child segment, optionally refined
/// robustly with Ceres, with the diagnostics a clinician needs to trust it:
/// RMS residual, range of motion about each parent axis, conditioning of the
/// stacked pose system (with a warning when motion is insufficient) and a 95 %
/// confidence region by a block bootstrap over frames (fixed seed).
///
/// Units: metres and radians inside (the CLI converts to mm and degrees).
/// Frames: *_parent / *_child in the segment frames of segment_pose.hpp
/// (origin at the reference marker centroid, axes = lab axes at the reference
/// instant); *_lab averaged over the trial's frames.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "calib/joint_centre.hpp"
#include "calib/joint_centre_refine.hpp"
#include "calib/joint_method.hpp"
#include "calib/segment_pose.hpp"

namespace bodytwin::calib {

/// Options of estimate_functional_joint.
struct FunctionalJointOptions {
  JointMethod method = JointMethod::Score;
  /// Robust Ceres refinement after the closed form (joint_centre_refine.hpp).
  bool refine = true;
  RefineOptions refine_options;
  /// Sphere fit settings (bias compensation on by default).
  SphereFitOptions sphere_options;
  /// Bootstrap resamples for the 95 % region (0 disables it). 200 gives the
  /// 95th percentile to about ±2 % relative. At most kMaxBootstrapSamples.
  int bootstrap_samples = 200;
  /// 100 000: each resample is a fit over the whole trial and its estimate is
  /// kept for the percentiles, so a count near INT_MAX (a mistyped
  /// --bootstrap) would run for days while its memory grew to tens of GB;
  /// 10^5 already gives the percentile to about ±0.1 %.
  static constexpr int kMaxBootstrapSamples = 100000;
  /// Block length (frames) of the moving-block bootstrap: consecutive frames
  /// of a motion capture trial are correlated, so resampling single frames
  /// would understate the uncertainty. 1 = classical bootstrap.
  int bootstrap_block = 10;
  /// Seed of the bootstrap's generator (results are reproducible).
  std::uint64_t seed = 20021;
  /// Fewest frames with poses of both segments; fewer is an InputError.
  int min_frames = 20;
  /// Smallest acceptable conditioning (the smallest singular value of the
  /// normalised pose system for centres, the second smallest for an axis);
  /// below it the estimate is rejected as singular. 0.02 corresponds to an
  /// RMS rotation of roughly 2–3° in the least-moved direction.
  double min_conditioning = 0.02;
  /// Warn when the range of motion is below this (radians): for a centre in
  /// fewer than two parent planes, for an axis in every plane.
  double warn_range_of_motion = 20.0 * 3.14159265358979323846 / 180.0;
  /// Empty if valid, else the reason.
  std::string validate() const;
};

/// A 95 % confidence region of the centre (or axis point), parent frame.
struct ConfidenceRegion {
  int samples = 0;                                      ///< bootstrap samples that gave an estimate
  double radius = 0;                                    ///< 95th percentile distance of resampled estimates, metres
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Zero();  ///< 95 % ellipsoid (χ²₃) semi-axes, metres, ascending
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();   ///< ellipsoid axes (columns), parent frame
  double axis_angle = 0;                                ///< SARA: 95th percentile axis direction change, radians
};

/// Result of a functional calibration.
struct FunctionalJointSummary {
  JointMethod method = JointMethod::Score;
  Eigen::Vector3d centre_parent = Eigen::Vector3d::Zero();    ///< centre (SARA: axis point), parent frame, m
  Eigen::Vector3d centre_child = Eigen::Vector3d::Zero();     ///< the same point, child frame, m
  Eigen::Vector3d centre_lab = Eigen::Vector3d::Zero();       ///< mean lab position over the used frames, m
  bool has_axis = false;                                      ///< true for SARA
  Eigen::Vector3d axis_parent = Eigen::Vector3d::Zero();      ///< unit axis, parent frame (SARA)
  Eigen::Vector3d axis_child = Eigen::Vector3d::Zero();       ///< unit axis, child frame (SARA)
  Eigen::Vector3d axis_lab = Eigen::Vector3d::Zero();         ///< mean unit axis in the lab (SARA)
  Eigen::VectorXd residual;                                   ///< per frame model residual, m (NaN: frame unused)
  double rms_residual = 0;                                    ///< RMS of residual over the used frames, m
  Eigen::Vector3d range_of_motion = Eigen::Vector3d::Zero();  ///< about parent x, y, z, radians
  Eigen::Matrix<double, 6, 1> singular_values;                ///< normalised pose system, ascending
  double conditioning = 0;  ///< the singular value the method depends on (see options)
  ConfidenceRegion ci95;
  int frames = 0;                                ///< frames in the trial
  int frames_used = 0;                           ///< frames with poses of both segments
  int parent_skipped = 0, child_skipped = 0;     ///< frames without a pose (too few markers)
  double parent_fit_rms = 0, child_fit_rms = 0;  ///< RMS marker pose-fit residual, m
  bool refined = false;
  RefineSummary refinement;  ///< valid if refined
  std::vector<std::string> warnings;
};

/// Range of motion of the child relative to the parent: the rotation vector
/// of R_pᵀR_d relative to its mean rotation, range (max − min) of each
/// component, radians, about the parent frame's x, y and z axes.
Eigen::Vector3d range_of_motion(const SegmentPoses& parent, const SegmentPoses& child);

/// Runs the chosen method with diagnostics. `child_markers` (the child's
/// marker trajectories, lab, metres) are needed by the sphere fit only.
/// Throws InputError if fewer than options.min_frames frames have poses of
/// both segments, NumericalError if the motion is singular or too small.
FunctionalJointSummary estimate_functional_joint(const SegmentPoses& parent, const SegmentPoses& child,
                                                 const std::vector<MarkerTrajectory>& child_markers,
                                                 const FunctionalJointOptions& options = {});

}  // namespace bodytwin::calib
