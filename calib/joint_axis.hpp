#pragma once
/// \file
/// Axis of rotation of a hinge between a parent and a child segment: SARA
/// (symmetrical axis of rotation approach, Ehrig et al. 2007, J. Biomech.
/// 40:2150-2157). It uses the same stacked pose system as SCoRE
/// (joint_centre.hpp): [R_p  −R_d]·[c_p; c_d] = t_d − t_p. For a hinge every
/// point on the axis solves it, so the system has a 1-D null space: the axis
/// direction (a_p; a_d) is the right singular vector of the smallest singular
/// value, a point on the axis the minimum-norm solution over the other five.
///
/// Units: metres; axis vectors are unit vectors; *_parent in the parent's
/// segment frame, *_child in the child's (segment_pose.hpp).

#include <Eigen/Core>

#include "calib/joint_centre.hpp"
#include "calib/segment_pose.hpp"

namespace bodytwin::calib {

/// SARA result.
struct SaraFit {
  Eigen::Vector3d axis_parent = Eigen::Vector3d::UnitX();  ///< unit, parent frame
  Eigen::Vector3d axis_child = Eigen::Vector3d::UnitX();   ///< unit, child frame (same sense in the lab)
  Eigen::Vector3d point_parent = Eigen::Vector3d::Zero();  ///< a point on the axis, parent frame, metres
  Eigen::Vector3d point_child = Eigen::Vector3d::Zero();   ///< the same point, child frame, metres
  Eigen::Matrix<double, 6, 1> singular_values;             ///< ascending; see pose_system_singular_values
};

/// SARA on an accumulated pose system. The sign of the axis is chosen so that
/// its largest parent-frame component is positive (a reproducible sense; the
/// caller may flip it to an anatomical convention). Throws NumericalError if
/// the second-smallest singular value is zero (no rotation at all: the axis
/// is not determined).
SaraFit sara_fit(const PoseSystem& system);

/// SARA on the poses with frame weights `w` (empty: all 1).
SaraFit sara_fit(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::VectorXd& w = {});

/// Per-frame distance between the two segments' images of the axis point,
/// measured perpendicular to the lab axis (metres; NaN where a pose is
/// missing). Zero for a perfect hinge.
Eigen::VectorXd sara_residuals(const SegmentPoses& parent, const SegmentPoses& child, const SaraFit& fit);

}  // namespace bodytwin::calib
