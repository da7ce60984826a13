#pragma once
/// \file
/// SVG figure of an inverse-dynamics fit (core/svg_plot.hpp): over the
/// trials' time (trials placed one after another, separated by vertical
/// lines), the required joint torque against what the fitted pair can produce
/// (each muscle at a_max with the other relaxed) and the passive torque, and
/// the required agonist activation against a_max. Torques in N·m, time in s.

#include <string>
#include <vector>

#include "identify/inverse_dynamics_fit.hpp"

namespace bodytwin::identify {

std::string inverse_dynamics_svg(const InverseDynamicsFitSummary& fit, const std::vector<MotionTrial>& trials, int dof,
                                 double max_activation = 1.0);

}  // namespace bodytwin::identify
