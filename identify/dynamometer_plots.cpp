#include "identify/dynamometer_plots.hpp"

#include <cmath>
#include <limits>

#include "core/svg_plot.hpp"

namespace bodytwin::identify {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* kColors[2] = {"#1f77b4", "#d62728"};

double gravity(const DynamometerFitSummary& f, double q) {
  return f.gravity_cos * std::cos(q) + f.gravity_sin * std::sin(q);
}

std::array<double, 2> activation(int active) {
  std::array<double, 2> a = {0, 0};
  if (active >= 0) a[active] = 1;
  return a;
}

/// Model torque of the pair without gravity.
double model(const std::array<TorqueMuscle, 2>& m, double q, double qdot, int active) {
  const auto a = activation(active);
  return m[0].joint_torque(q, qdot, a[0]) + m[1].joint_torque(q, qdot, a[1]);
}

std::string label_of(const DynamometerFitSummary& f, int active) {
  return active < 0 ? std::string("passive") : f.muscles[active].name;
}

}  // namespace

std::string torque_angle_svg(const DynamometerFitSummary& f, const std::vector<SessionInput>& sessions) {
  const std::array<TorqueMuscle, 2> m = {TorqueMuscle(f.muscles[0]), TorqueMuscle(f.muscles[1])};
  SvgPlot plot("Torque-angle: data and fit", "joint angle [deg]", "torque - gravity [N m]");
  for (int active : {0, 1, -1}) {
    std::vector<double> xd, yd, xf, yf;
    for (const auto& r : f.repetitions) {
      if (r.active_muscle != active) continue;
      const auto& s = sessions[r.session].session;
      for (long k = r.rep.begin; k < r.rep.end; ++k) {
        xd.push_back(s.q[k] * kDeg);
        yd.push_back(s.tau[k] - gravity(f, s.q[k]));
        xf.push_back(s.q[k] * kDeg);
        yf.push_back(model(m, s.q[k], s.qdot[k], active));
      }
      xf.push_back(kNaN);
      yf.push_back(kNaN);
    }
    if (xd.empty()) continue;
    const std::string color = active < 0 ? "#2ca02c" : kColors[active];
    plot.add_points(xd, yd, label_of(f, active) + " data", color);
    plot.add_line(xf, yf, label_of(f, active) + " fit", "#000000", active < 0);
  }
  return plot.to_svg();
}

std::string torque_velocity_svg(const DynamometerFitSummary& f, const std::vector<SessionInput>& sessions) {
  const std::array<TorqueMuscle, 2> m = {TorqueMuscle(f.muscles[0]), TorqueMuscle(f.muscles[1])};
  SvgPlot plot("Torque-velocity at the peak angle: data and fit", "concentric velocity [deg/s]",
               "|torque - gravity| [N m]");
  for (int active : {0, 1}) {
    const TorqueMuscleParams& p = f.muscles[active];
    const double q_peak = p.angle_offset + p.angle_sign * p.theta_peak;
    std::vector<double> xd, yd;
    double w_hi = 0;
    for (const auto& r : f.repetitions) {
      if (r.active_muscle != active) continue;
      const auto& s = sessions[r.session].session;
      long best = r.rep.begin;
      for (long k = r.rep.begin; k < r.rep.end; ++k)
        if (std::abs(s.q[k] - q_peak) < std::abs(s.q[best] - q_peak)) best = k;
      const double w = p.torque_sign * s.qdot[best];
      xd.push_back(w * kDeg);
      yd.push_back(std::abs(s.tau[best] - gravity(f, s.q[best])));
      w_hi = std::max(w_hi, w);
    }
    if (xd.empty()) continue;
    std::vector<double> xf, yf;
    const double top = std::max(1.2 * w_hi, 0.2 * p.omega_max);
    for (int i = 0; i <= 60; ++i) {
      const double w = top * i / 60.0;
      xf.push_back(w * kDeg);
      yf.push_back(std::abs(model(m, q_peak, p.torque_sign * w, active)));
    }
    plot.add_points(xd, yd, p.name + " data", kColors[active]);
    plot.add_line(xf, yf, p.name + " fit", kColors[active]);
  }
  return plot.to_svg();
}

std::string fit_trace_svg(const DynamometerFitSummary& f, const std::vector<SessionInput>& sessions) {
  const std::array<TorqueMuscle, 2> m = {TorqueMuscle(f.muscles[0]), TorqueMuscle(f.muscles[1])};
  SvgPlot plot("Data and fit over the used samples", "sample (recording order)", "torque [N m]");
  std::vector<double> x, yd, yf;
  double i = 0;
  for (const auto& r : f.repetitions) {
    const auto& s = sessions[r.session].session;
    for (long k = r.rep.begin; k < r.rep.end; ++k, ++i) {
      x.push_back(i);
      yd.push_back(s.tau[k]);
      yf.push_back(model(m, s.q[k], s.qdot[k], r.active_muscle) + gravity(f, s.q[k]));
    }
    x.push_back(kNaN);
    yd.push_back(kNaN);
    yf.push_back(kNaN);
  }
  plot.add_line(x, yd, "measured", "#888888");
  plot.add_line(x, yf, "fit", "#d62728");
  plot.size(900, 400);
  return plot.to_svg();
}

}  // namespace bodytwin::identify
