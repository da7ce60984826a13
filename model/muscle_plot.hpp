#pragma once
/// \file
/// SVG pictures of a torque muscle's three normalized curves, drawn with the
/// project's plot writer (core/svg_plot.hpp): active torque–angle tA against
/// the fiber angle [deg], torque–velocity tV against ωn = ω/ωmax, passive tP
/// against the fiber angle [deg]; the curves' Bézier knots as markers. Plain
/// SVG (no scripts, no external resources), so it opens in any browser and
/// inlines in the HTML report.

#include <string>
#include <vector>

#include "core/svg_plot.hpp"
#include "model/torque_muscle.hpp"

namespace bodytwin {

/// The three panels of `m` (with blending, angle scaling and passive shift
/// applied), in the order tA, tV, tP.
std::vector<SvgPlot> muscle_curve_plots(const TorqueMuscle& m);

/// Joint torque [N·m] of the muscles acting on one DoF against the joint
/// angle q [deg] at q̇ = 0, from q_lo to q_hi [rad]: each muscle at full
/// activation (a = 1: active + passive, solid) and relaxed (a = 0: passive
/// only, dashed), legend by muscle name.
SvgPlot joint_torque_plot(const std::string& title, const std::vector<const TorqueMuscle*>& muscles, double q_lo,
                          double q_hi);

/// The three panels side by side in one <svg> element titled with the
/// muscle's name, τiso [N·m] and ωmax [rad/s].
std::string muscle_curves_svg(const TorqueMuscle& m);

}  // namespace bodytwin
