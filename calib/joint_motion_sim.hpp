#pragma once
/// \file
/// Synthetic functional-calibration trials with known truth, for accuracy
/// tests, benchmarks and for planning a protocol (how much motion is enough):
/// a pelvis-like parent and a thigh-like child with 4 markers each, joined by
/// a ball joint moved in a "star" pattern (rays out and back in `rays`
/// directions, Camomilla et al. 2006) or by a hinge flexed repeatedly, while
/// the parent itself rotates and translates. Marker noise is Gaussian and
/// isotropic; a soft-tissue artefact can displace the child cluster in
/// proportion to the joint angle.
///
/// Units and frames: metres, radians; lab frame x anterior, y left, z up. The
/// segment frames are those of segment_pose.hpp built from the noise-free
/// neutral-pose ("static") geometry, which is returned with the trial.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "calib/segment_pose.hpp"

namespace bodytwin::calib {

/// What to simulate.
struct JointMotionOptions {
  /// Peak joint rotation of every ray (star) or the flexion range (hinge: the
  /// angle goes 0 → amplitude → 0), radians.
  double amplitude = 30.0 * 3.14159265358979323846 / 180.0;
  /// false: star motion of a ball joint; true: hinge about `hinge_axis`.
  bool hinge = false;
  /// Hinge axis in the parent frame (normalised internally); mostly lateral.
  Eigen::Vector3d hinge_axis = Eigen::Vector3d(0.1, 1.0, 0.05);
  /// Directions of the star (rays), or flexion cycles of the hinge.
  int rays = 8;
  /// Axial (internal/external) rotation accompanying each ray, peak, radians.
  double axial_rotation = 5.0 * 3.14159265358979323846 / 180.0;
  /// Frames in the trial (e.g. 1000 = 10 s at 100 Hz).
  int frames = 1000;
  /// Standard deviation of the marker noise per coordinate, metres.
  double noise = 0.001;
  /// Peak rotation (radians) and translation (metres) of the parent segment.
  double parent_rotation = 5.0 * 3.14159265358979323846 / 180.0;
  double parent_translation = 0.03;
  /// Soft-tissue artefact: the child cluster slides rigidly relative to the
  /// bone by this distance (metres) at peak joint angle, in proportion to the
  /// angle, along a fixed oblique direction of the child frame.
  double soft_tissue = 0.0;
  /// Probability that a marker sample is missing (NaN), independently.
  double missing_fraction = 0.0;
  /// Seed of the noise and missing-sample generator.
  std::uint64_t seed = 1;
};

/// A simulated trial and its truth.
struct SimulatedJointTrial {
  std::vector<MarkerTrajectory> parent_markers, child_markers;  ///< noisy, lab frame
  SegmentGeometry parent_geometry, child_geometry;              ///< noise-free neutral pose
  Eigen::Vector3d centre_parent, centre_child;                  ///< joint centre, segment frames
  Eigen::Vector3d axis_parent, axis_child;                      ///< hinge axis (unit); star: zero
  std::vector<Eigen::Vector3d> centre_lab;                      ///< joint centre per frame, lab
  Eigen::VectorXd joint_angle;                                  ///< rotation angle from neutral per frame
};

/// Simulates one trial. Deterministic for a given options.seed.
SimulatedJointTrial simulate_joint_trial(const JointMotionOptions& options);

}  // namespace bodytwin::calib
