#pragma once
/// \file
/// An SVG figure of a solved Problem for people: one panel with the states and
/// one with the controls against global time [s], in the problem's units (SI
/// in bodytwin), with a vertical line at every stage boundary.

#include <string>

#include "ocp/solver.hpp"

namespace bodytwin::ocp {

/// The figure as a standalone SVG document (core/svg_plot.hpp); `title` heads it.
std::string results_svg(const Problem& problem, const Solution& solution, const std::string& title);

/// results_svg written with write_file_atomic.
void write_results_svg(const Problem& problem, const Solution& solution, const std::string& title,
                       const std::string& path);

}  // namespace bodytwin::ocp
