#include "model/torque_muscle_curves.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace bodytwin {

namespace {

SegmentedQuinticBezier sorted_curve(std::vector<BezierKnot> knots, std::vector<double> c, const std::string& name) {
  if (knots.front().x > knots.back().x) {
    std::reverse(knots.begin(), knots.end());
    std::reverse(c.begin(), c.end());
  }
  return SegmentedQuinticBezier(knots, c, name);
}

/// The Hill hyperbola h(ω) = a(1 − ω)/(a + ω) and its slope.
struct Hill {
  double a;
  double h(double w) const { return a * (1 - w) / (a + w); }
  double dh(double w) const { return -a * (1 + a) / ((a + w) * (a + w)); }
};

SegmentedQuinticBezier velocity_curve_with(double tv_ecc, const Hill& hill, double c_conc, const std::string& name) {
  const std::vector<BezierKnot> knots = {{-1.0, tv_ecc, 0.0},
                                         {-0.9, tv_ecc, 0.0},
                                         {0.0, 1.0, hill.dh(0.0)},
                                         {0.9, hill.h(0.9), hill.dh(0.9)},
                                         {1.0, 0.0, 0.0}};
  const double c_ecc = curviness_to_c(0.75);
  return SegmentedQuinticBezier(knots, {c_ecc, c_ecc, c_conc, c_conc}, name);
}

void require(bool ok, const std::string& name, const std::string& what) {
  if (!ok) throw ModelError(name + ": " + what);
}

}  // namespace

SegmentedQuinticBezier anderson_active_curve(double c2, double c3, const std::string& name) {
  require(std::isfinite(c2) && c2 > 0, name, "Anderson width c2 must be positive [1/rad]");
  require(std::isfinite(c3), name, "Anderson peak angle c3 must be finite [rad]");
  const double half = M_PI / (2 * c2);
  const double f[5] = {-1.05, -0.95, 0.0, 0.95, 1.05};
  std::vector<BezierKnot> knots;
  for (int i = 0; i < 5; ++i) {
    const double x = c3 + f[i] * half;
    const bool end = i == 0 || i == 4;
    knots.push_back({x, end ? 0.0 : std::cos(c2 * (x - c3)), end ? 0.0 : -c2 * std::sin(c2 * (x - c3))});
  }
  knots[2] = {c3, 1.0, 0.0};
  const double c = curviness_to_c(0.5);
  return SegmentedQuinticBezier(knots, {c, c, c, c}, name);
}

SegmentedQuinticBezier gaussian_active_curve(double theta_peak, double sigma, const std::string& name) {
  require(std::isfinite(sigma) && sigma > 0, name, "Gaussian width sigma must be positive [rad]");
  require(std::isfinite(theta_peak), name, "peak angle must be finite [rad]");
  const double w = sigma * std::sqrt(-2.0 * std::log(0.001));
  const double e = std::exp(-0.5);
  const std::vector<BezierKnot> knots = {{theta_peak - w, 0.0, 0.0},
                                         {theta_peak - sigma, e, e / sigma},
                                         {theta_peak, 1.0, 0.0},
                                         {theta_peak + sigma, e, -e / sigma},
                                         {theta_peak + w, 0.0, 0.0}};
  const double c = curviness_to_c(0.5);
  return SegmentedQuinticBezier(knots, {c, c, c, c}, name);
}

double torque_velocity_concentric_c(double tv_half) {
  require(std::isfinite(tv_half) && tv_half > 0 && tv_half < 0.5, "torque-velocity curve",
          "tV at half of omega_max must lie in (0, 0.5)");
  const Hill hill{0.5 * tv_half / (0.5 - tv_half)};
  // The plateau value does not change the concentric sections; any valid one will do.
  const double tv_ecc = 1.1;
  auto error = [&](double c) {
    const SegmentedQuinticBezier curve = velocity_curve_with(tv_ecc, hill, c, "torque-velocity curve");
    double sum = 0;
    for (int j = 0; j <= 9; ++j) {
      const double w = (j - 1) / 9.0;
      sum += std::abs(curve.eval(w).y - hill.h(w));
    }
    return sum;
  };
  double c = 0.5, step = 0.25, err = error(c);
  for (int it = 0; it < 10; ++it) {
    const double e_lo = error(c - step), e_hi = error(c + step);
    if (e_lo < err && e_lo <= e_hi) {
      c -= step;
      err = e_lo;
    } else if (e_hi < err) {
      c += step;
      err = e_hi;
    }
    step *= 0.5;
  }
  return c;
}

SegmentedQuinticBezier torque_velocity_curve(double tv_eccentric, double tv_half, const std::string& name) {
  require(std::isfinite(tv_half) && tv_half > 0 && tv_half < 0.5, name,
          "tV at half of omega_max must lie in (0, 0.5), got " + std::to_string(tv_half));
  const Hill hill{0.5 * tv_half / (0.5 - tv_half)};
  const double ecc_max = 1.0 + 0.9 * (1.0 + hill.a) / hill.a;
  require(
      std::isfinite(tv_eccentric) && tv_eccentric > 1.0 && tv_eccentric < ecc_max, name,
      "eccentric plateau tV(-1) must lie in (1, " + std::to_string(ecc_max) + "), got " + std::to_string(tv_eccentric));
  return velocity_curve_with(tv_eccentric, hill, torque_velocity_concentric_c(tv_half), name);
}

SegmentedQuinticBezier anderson_passive_curve(double b, double k, double tau_ref, const std::string& name) {
  require(std::isfinite(b) && b > 0, name, "Anderson passive coefficient b must be positive [N·m]");
  require(std::isfinite(k) && k != 0, name, "Anderson passive exponent k must be non-zero [1/rad]");
  require(std::isfinite(tau_ref) && tau_ref > 0, name, "reference torque tau_iso must be positive [N·m]");
  const double x3 = std::log(tau_ref / b) / k;         // b e^(k x) = τref
  const double x1 = std::log(0.01 * tau_ref / b) / k;  // = 0.01 τref
  const double x2 = 0.5 * (x1 + x3);
  const double x0 = x1 - 2.0 / k;  // x1 − 2·y1/y1' with y1' = k·y1
  auto y = [&](double x) { return b * std::exp(k * x) / tau_ref; };
  const double c = curviness_to_c(0.75);
  return sorted_curve({{x0, 0.0, 0.0}, {x1, y(x1), k * y(x1)}, {x2, y(x2), k * y(x2)}, {x3, 1.0, k}}, {c, c, c}, name);
}

SegmentedQuinticBezier angle_passive_curve(double theta_zero, double theta_one, const std::string& name) {
  require(std::isfinite(theta_zero) && std::isfinite(theta_one), name, "passive angles must be finite [rad]");
  require(std::abs(theta_one - theta_zero) > 1e-6, name,
          "the angles of zero and of unit passive torque must differ (got " + std::to_string(theta_zero) + " and " +
              std::to_string(theta_one) + " rad)");
  const double k = 4.6 / (theta_one - theta_zero);
  const double x_low = theta_zero + 2.0 / k;
  const double c = curviness_to_c(0.5);
  return sorted_curve({{theta_zero, 0.0, 0.0}, {x_low, 0.01, 0.01 * k}, {theta_one, 1.0, k}}, {c, c}, name);
}

}  // namespace bodytwin
