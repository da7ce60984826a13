#include "model/muscle_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace bodytwin {

namespace {

constexpr double kPanelW = 320, kPanelH = 260, kMargin = 50, kTop = 40;

std::string escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    if (c == '<') r += "&lt;";
    else if (c == '>') r += "&gt;";
    else if (c == '&') r += "&amp;";
    else r += c;
  }
  return r;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// Ticks at a round step covering [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double raw = (hi - lo) / 5;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(std::abs(v) < 1e-12 ? 0 : v);
  return t;
}

}  // namespace

std::string svg_panels(const std::string& title, const std::vector<PlotPanel>& panels) {
  std::ostringstream s;
  const double W = panels.size() * (kPanelW + kMargin) + kMargin, H = kPanelH + kTop + 2 * kMargin;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\" font-family=\"sans-serif\" font-size=\"11\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">" << escape(title) << "</text>\n";
  for (size_t k = 0; k < panels.size(); ++k) {
    const PlotPanel& p = panels[k];
    double x0 = 1e300, x1 = -1e300, y0 = 0, y1 = 1;
    for (const auto& [x, y] : p.points) {
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
    if (!(x1 > x0)) x1 = x0 + 1;
    y1 += 0.05 * (y1 - y0);
    const double left = kMargin + k * (kPanelW + kMargin), top = kTop + 10;
    auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * kPanelW; };
    auto Y = [&](double y) { return top + kPanelH - (y - y0) / (y1 - y0) * kPanelH; };
    s << "<g>\n<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << kPanelW << "\" height=\"" << kPanelH
      << "\" fill=\"none\" stroke=\"#444\"/>\n";
    for (double t : ticks(x0, x1))
      s << "<line x1=\"" << X(t) << "\" y1=\"" << top << "\" x2=\"" << X(t) << "\" y2=\"" << top + kPanelH
        << "\" stroke=\"#ddd\"/><text x=\"" << X(t) << "\" y=\"" << top + kPanelH + 14 << "\" text-anchor=\"middle\">"
        << num(t) << "</text>\n";
    for (double t : ticks(y0, y1))
      s << "<line x1=\"" << left << "\" y1=\"" << Y(t) << "\" x2=\"" << left + kPanelW << "\" y2=\"" << Y(t)
        << "\" stroke=\"#ddd\"/><text x=\"" << left - 4 << "\" y=\"" << Y(t) + 4 << "\" text-anchor=\"end\">" << num(t)
        << "</text>\n";
    s << "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\" points=\"";
    for (const auto& [x, y] : p.points) s << num(X(x)) << "," << num(Y(y)) << " ";
    s << "\"/>\n";
    for (const auto& [x, y] : p.marks)
      if (x >= x0 && x <= x1) s << "<circle cx=\"" << X(x) << "\" cy=\"" << Y(y) << "\" r=\"3\" fill=\"#d62728\"/>\n";
    s << "<text x=\"" << left + kPanelW / 2 << "\" y=\"" << top - 6 << "\" text-anchor=\"middle\">" << escape(p.title)
      << "</text>\n<text x=\"" << left + kPanelW / 2 << "\" y=\"" << top + kPanelH + 32
      << "\" text-anchor=\"middle\">" << escape(p.x_label) << "</text>\n<text transform=\"translate("
      << left - 34 << "," << top + kPanelH / 2 << ") rotate(-90)\" text-anchor=\"middle\">" << escape(p.y_label)
      << "</text>\n</g>\n";
  }
  s << "</svg>\n";
  return s.str();
}

std::string muscle_curves_svg(const TorqueMuscle& m) {
  const double deg = 180.0 / M_PI;
  // Evaluate the whole muscle at a = 1 or a = 0 and divide by τiso, so the
  // panels show exactly what the torque uses (blending, scaling, shift).
  auto eval = [&](double theta_f, double omega_n, double a) {
    const TorqueMuscleParams& p = m.params();
    const double q = p.angle_offset + theta_f / p.angle_sign;
    const double qdot = omega_n * p.omega_max / p.torque_sign;
    return m.evaluate(q, qdot, a);
  };
  const TorqueMuscleParams& p = m.params();
  PlotPanel active{"active torque-angle tA", "fiber angle [deg]", "tA", {}, {}};
  const SegmentedQuinticBezier& A = m.active_curve();
  const double a_lo = (A.x_min() - p.theta_peak) * p.active_angle_scale + p.theta_peak;
  const double a_hi = (A.x_max() - p.theta_peak) * p.active_angle_scale + p.theta_peak;
  const double pad = 0.1 * (a_hi - a_lo);
  for (int i = 0; i <= 200; ++i) {
    const double th = a_lo - pad + (a_hi - a_lo + 2 * pad) * i / 200.0;
    active.points.push_back({th * deg, eval(th, 0, 1).ta});
  }
  for (const auto& k : A.knots())
    active.marks.push_back({((k.x - p.theta_peak) * p.active_angle_scale + p.theta_peak) * deg, k.y});

  PlotPanel velocity{"torque-velocity tV", "normalized velocity w/wmax (+ concentric)", "tV", {}, {}};
  for (int i = 0; i <= 200; ++i) {
    const double w = -1.2 + 2.4 * i / 200.0;
    velocity.points.push_back({w, eval(p.theta_peak, w, 1).tv});
  }
  for (const auto& k : m.velocity_curve().knots()) velocity.marks.push_back({k.x, k.y});

  PlotPanel passive{"passive tP", "fiber angle [deg]", "tP", {}, {}};
  if (m.passive_curve().empty()) {
    passive.title = "passive tP (none)";
    for (int i = 0; i <= 10; ++i) passive.points.push_back({(a_lo + (a_hi - a_lo) * i / 10.0) * deg, 0.0});
  } else {
    const SegmentedQuinticBezier& P = m.passive_curve();
    const double lo = P.x_min() + p.passive_angle_shift, hi = P.x_max() + p.passive_angle_shift;
    const double pp = 0.25 * (hi - lo);
    for (int i = 0; i <= 200; ++i) {
      const double th = lo - pp + (hi - lo + 2 * pp) * i / 200.0;
      passive.points.push_back({th * deg, eval(th, 0, 0).tp});
    }
    for (const auto& k : P.knots()) passive.marks.push_back({(k.x + p.passive_angle_shift) * deg, k.y});
  }
  std::ostringstream title;
  title << p.name << ": tau_iso " << num(p.tau_iso) << " N m, omega_max " << num(p.omega_max) << " rad/s";
  return svg_panels(title.str(), {active, velocity, passive});
}

}  // namespace bodytwin
