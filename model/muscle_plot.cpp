#include "model/muscle_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/format.hpp"

namespace bodytwin {

namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr int kSamples = 200;
constexpr int kPanelW = 360, kPanelH = 280;

std::string num(double v) { return format_significant(v, 4); }

/// A panel with y from 0 to just above the curve's maximum (the curves are normalized).
SvgPlot panel(const std::string& title, const std::string& x_label, const std::string& y_label,
              const std::vector<double>& x, const std::vector<double>& y) {
  SvgPlot p(title, x_label, y_label);
  p.size(kPanelW, kPanelH);
  double hi = 1.0;
  for (double v : y)
    if (std::isfinite(v)) hi = std::max(hi, v);
  p.y_range(0, 1.05 * hi).x_range(x.front(), x.back());
  p.add_line(x, y, "", "#1f77b4");
  return p;
}

}  // namespace

std::vector<SvgPlot> muscle_curve_plots(const TorqueMuscle& m) {
  const TorqueMuscleParams& p = m.params();
  // Evaluate the whole muscle at a = 1 (active, velocity) or a = 0 (passive),
  // so the panels show exactly what the torque uses (blending, scaling, shift).
  auto eval = [&](double theta_f, double omega_n, double a) {
    const double q = p.angle_offset + theta_f / p.angle_sign;
    const double qdot = omega_n * p.omega_max / p.torque_sign;
    return m.evaluate(q, qdot, a);
  };
  std::vector<SvgPlot> out;

  const SegmentedQuinticBezier& A = m.active_curve();
  const double a_lo = (A.x_min() - p.theta_peak) * p.active_angle_scale + p.theta_peak;
  const double a_hi = (A.x_max() - p.theta_peak) * p.active_angle_scale + p.theta_peak;
  {
    const double pad = 0.1 * (a_hi - a_lo);
    std::vector<double> x, y, kx, ky;
    for (int i = 0; i <= kSamples; ++i) {
      const double th = a_lo - pad + (a_hi - a_lo + 2 * pad) * i / kSamples;
      x.push_back(th * kDeg);
      y.push_back(eval(th, 0, 1).ta);
    }
    for (const auto& k : A.knots()) {
      kx.push_back(((k.x - p.theta_peak) * p.active_angle_scale + p.theta_peak) * kDeg);
      ky.push_back(k.y);
    }
    SvgPlot a = panel("active torque-angle tA", "fiber angle [deg]", "tA", x, y);
    a.add_markers(kx, ky, "knots", "#d62728").add_vertical(p.theta_peak * kDeg, "peak");
    out.push_back(a);
  }
  {
    std::vector<double> x, y, kx, ky;
    for (int i = 0; i <= kSamples; ++i) {
      const double w = -1.2 + 2.4 * i / kSamples;
      x.push_back(w);
      y.push_back(eval(p.theta_peak, w, 1).tv);
    }
    for (const auto& k : m.velocity_curve().knots()) kx.push_back(k.x), ky.push_back(k.y);
    SvgPlot v = panel("torque-velocity tV", "w / wmax (+ concentric)", "tV", x, y);
    v.add_markers(kx, ky, "knots", "#d62728").add_vertical(0.0, "isometric");
    out.push_back(v);
  }
  {
    std::vector<double> x, y, kx, ky;
    std::string title = "passive tP";
    if (m.passive_curve().empty()) {
      title += " (none)";
      for (int i = 0; i <= 10; ++i) x.push_back((a_lo + (a_hi - a_lo) * i / 10.0) * kDeg), y.push_back(0.0);
    } else {
      const SegmentedQuinticBezier& P = m.passive_curve();
      const double lo = P.x_min() + p.passive_angle_shift, hi = P.x_max() + p.passive_angle_shift;
      const double pad = 0.25 * (hi - lo);
      for (int i = 0; i <= kSamples; ++i) {
        const double th = lo - pad + (hi - lo + 2 * pad) * i / kSamples;
        x.push_back(th * kDeg);
        y.push_back(eval(th, 0, 0).tp);
      }
      for (const auto& k : P.knots()) kx.push_back((k.x + p.passive_angle_shift) * kDeg), ky.push_back(k.y);
    }
    SvgPlot ps = panel(title, "fiber angle [deg]", "tP", x, y);
    if (!kx.empty()) ps.add_markers(kx, ky, "knots", "#d62728");
    out.push_back(ps);
  }
  return out;
}

SvgPlot joint_torque_plot(const std::string& title, const std::vector<const TorqueMuscle*>& muscles, double q_lo,
                          double q_hi) {
  static const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  SvgPlot plot(title, "joint angle q [deg]", "joint torque at zero velocity [N m]");
  plot.size(480, 320);
  std::vector<double> x;
  for (int i = 0; i <= kSamples; ++i) x.push_back((q_lo + (q_hi - q_lo) * i / kSamples) * kDeg);
  for (std::size_t k = 0; k < muscles.size(); ++k) {
    std::vector<double> full, relaxed;
    for (double qd : x) {
      full.push_back(muscles[k]->evaluate(qd / kDeg, 0, 1).joint_torque);
      relaxed.push_back(muscles[k]->evaluate(qd / kDeg, 0, 0).joint_torque);
    }
    const char* color = kColors[k % 4];
    plot.add_line(x, full, muscles[k]->name() + " (a = 1)", color);
    plot.add_line(x, relaxed, muscles[k]->name() + " (passive)", color, true);
  }
  plot.add_vertical(0.0);
  return plot;
}

std::string muscle_curves_svg(const TorqueMuscle& m) {
  const TorqueMuscleParams& p = m.params();
  return svg_figure(p.name + ": tau_iso " + num(p.tau_iso) + " N m, omega_max " + num(p.omega_max) + " rad/s",
                    muscle_curve_plots(m));
}

}  // namespace bodytwin
