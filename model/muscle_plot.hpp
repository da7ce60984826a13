#pragma once
/// \file
/// SVG pictures of a torque muscle's three normalized curves: active
/// torque–angle tA against the fiber angle [deg], torque–velocity tV against
/// ωn = ω/ωmax, passive tP against the fiber angle [deg]. Plain SVG text (no
/// scripts, no external resources), so it opens in any browser.

#include <string>
#include <utility>
#include <vector>

#include "model/torque_muscle.hpp"

namespace bodytwin {

/// One panel of a line plot.
struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<std::pair<double, double>> points;  ///< (x, y), drawn as one polyline
  std::vector<std::pair<double, double>> marks;   ///< (x, y) dots (e.g. curve knots)
};

/// Panels side by side in one SVG document.
std::string svg_panels(const std::string& title, const std::vector<PlotPanel>& panels);

/// The three panels of `m` (with blending, angle scaling and passive shift applied).
std::string muscle_curves_svg(const TorqueMuscle& m);

}  // namespace bodytwin
