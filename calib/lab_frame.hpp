#pragma once
/// \file
/// Turning a recording into another lab frame: a lab whose vertical is y
/// (OpenSim's ground, many optical systems) into one whose vertical is z
/// (bodytwin's models), or a walk along −x into one along +x.

#include <Eigen/Core>
#include <string>

#include "calib/recording.hpp"

namespace bodytwin::calib {

/// Rotations about the lab axes, applied in order, as a user writes them:
/// "x:90" (y-up to z-up: y becomes z), "z:180" (a walk along −x goes along
/// +x), "x:90,z:-90". Angles in degrees, right-handed about the lab's own
/// (fixed) axes. Throws InputError naming `flag` for anything else.
Eigen::Matrix3d parse_lab_rotation(const std::string& spec, const std::string& flag);

/// Expresses every position and vector of `rec` in the rotated lab frame
/// p' = R p: marker positions, force-plate corners, forces, moments and
/// centres of pressure (a plate's ORIGIN is in its own frame and stays).
/// R must be a rotation (orthonormal, det +1); InputError otherwise.
void rotate_lab(Recording& rec, const Eigen::Matrix3d& R);

}  // namespace bodytwin::calib
