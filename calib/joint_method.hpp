#pragma once
/// \file
/// The estimators of a functional joint calibration (calib/functional_joint.hpp)
/// and their names, apart so that what only parses a method (the subject file)
/// does not link the estimators.

#include <string>

namespace bodytwin::calib {

/// Estimator of the joint.
enum class JointMethod { Score, Sphere, Sara };

/// "score", "sphere" or "sara".
std::string to_string(JointMethod m);
/// Parses "score" | "sphere" | "sara"; throws InputError naming `what` otherwise.
JointMethod parse_joint_method(const std::string& text, const std::string& what);

}  // namespace bodytwin::calib
