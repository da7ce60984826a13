#pragma once
/// \file
/// SVG figures of a dynamometer fit (core/svg_plot.hpp): data against the
/// fitted model. Angles in degrees, velocities in deg/s, torques in N·m with
/// the fitted gravity torque removed.

#include <string>
#include <vector>

#include "identify/dynamometer_fit.hpp"

namespace bodytwin::identify {

/// Torque–angle: every repetition's samples (points) and the fitted model
/// along the same angles at the repetition's speed (lines), per muscle.
std::string torque_angle_svg(const DynamometerFitSummary& fit, const std::vector<SessionInput>& sessions);

/// Torque–velocity: each repetition's torque at the angle nearest the active
/// muscle's fitted peak (points, concentric velocity positive) and the fitted
/// τ(θpeak, ω) with a = 1 (lines).
std::string torque_velocity_svg(const DynamometerFitSummary& fit, const std::vector<SessionInput>& sessions);

/// Data and fit over the used samples in recording order (sample index).
std::string fit_trace_svg(const DynamometerFitSummary& fit, const std::vector<SessionInput>& sessions);

}  // namespace bodytwin::identify
