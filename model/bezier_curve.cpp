#include "model/bezier_curve.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin {

namespace {

constexpr double kBinom5[6] = {1, 5, 10, 10, 5, 1};

/// A NaN abscissa gives NaN value and derivatives (never a section lookup).
CurvePoint nan_point() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CurvePoint r;
  r.y = r.dy = r.ddy = nan;
  return r;
}

/// Power-basis coefficients of the quintic Bernstein polynomial with control
/// values b: a_k = C(5,k) Σ_{i≤k} (−1)^(k−i) C(k,i) b_i.
std::array<double, 6> to_power_basis(const std::array<double, 6>& b) {
  static const double binom[6][6] = {{1, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0}, {1, 2, 1, 0, 0, 0},
                                     {1, 3, 3, 1, 0, 0}, {1, 4, 6, 4, 1, 0}, {1, 5, 10, 10, 5, 1}};
  std::array<double, 6> a{};
  for (int k = 0; k < 6; ++k) {
    double s = 0;
    for (int i = 0; i <= k; ++i) s += ((k - i) % 2 ? -1.0 : 1.0) * binom[k][i] * b[i];
    a[k] = kBinom5[k] * s;
  }
  return a;
}

/// p(u), p'(u), p''(u) of a power-basis quintic.
void poly_derivs(const std::array<double, 6>& a, double u, double& p, double& d1, double& d2) {
  p = a[5];
  d1 = 5 * a[5];
  d2 = 20 * a[5];
  for (int k = 4; k >= 0; --k) {
    p = p * u + a[k];
    if (k >= 1) d1 = d1 * u + k * a[k];
    if (k >= 2) d2 = d2 * u + k * (k - 1) * a[k];
  }
}

std::string fmt(double v) { return format_significant(v, 6); }

/// Root of the increasing polynomial a(u) = target in [lo, hi] (a(lo) ≤ target ≤ a(hi)):
/// safeguarded Newton (a bisection step whenever Newton leaves the bracket).
/// `sign` = +1 for increasing, −1 for decreasing polynomials.
double solve_monotone(const std::array<double, 6>& a, double target, double lo, double hi, double sign, double u0) {
  double u = u0;
  const double tol = 1e-14 * (1 + std::abs(target));
  for (int it = 0; it < 60; ++it) {
    double p, d1, d2;
    poly_derivs(a, u, p, d1, d2);
    const double f = sign * (p - target);
    if (std::abs(f) <= tol) return u;
    if (f > 0)
      hi = u;
    else
      lo = u;
    double next = u - (p - target) / d1;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) < 1e-15) return next;
    u = next;
  }
  return u;
}

}  // namespace

SegmentedQuinticBezier::SegmentedQuinticBezier(const std::vector<BezierKnot>& knots, const std::vector<double>& c,
                                               const std::string& name)
    : knots_(knots), name_(name) {
  if (knots.size() < 2) throw ModelError(name + ": a Bézier curve needs at least 2 knots");
  if (c.size() + 1 != knots.size())
    throw ModelError(name + ": " + std::to_string(knots.size()) + " knots need " + std::to_string(knots.size() - 1) +
                     " section parameters, got " + std::to_string(c.size()));
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const BezierKnot& k0 = knots[i];
    const BezierKnot& k1 = knots[i + 1];
    const std::string where = name + ": section " + std::to_string(i) + " (x " + fmt(k0.x) + " .. " + fmt(k1.x) + ")";
    if (!std::isfinite(k0.x + k0.y + k0.slope + k1.x + k1.y + k1.slope))
      throw ModelError(where + ": knot values must be finite");
    if (!(k1.x > k0.x)) throw ModelError(where + ": knot x values must increase strictly");
    if (!(c[i] > 0 && c[i] < 1))
      throw ModelError(where + ": section parameter c = " + fmt(c[i]) + " must lie in (0, 1)");
    // C: intersection of the end tangents y0 + s0 (x − x0) = y1 + s1 (x − x1).
    double cx, cy;
    if (std::abs(k0.slope - k1.slope) <= std::sqrt(std::numeric_limits<double>::epsilon())) {
      // Parallel tangents only make a section if they are one line.
      if (std::abs(k1.y - k0.y - k0.slope * (k1.x - k0.x)) > 1e-9 * (1 + std::abs(k1.y - k0.y)))
        throw ModelError(where + ": the end tangents are parallel (slope " + fmt(k0.slope) +
                         ") but not one line; change a slope or add a knot");
      cx = 0.5 * (k0.x + k1.x);
    } else {
      cx = (k1.y - k0.y + k0.slope * k0.x - k1.slope * k1.x) / (k0.slope - k1.slope);
    }
    cy = k0.y + k0.slope * (cx - k0.x);
    const double d05 = std::pow(k1.x - k0.x, 2) + std::pow(k1.y - k0.y, 2);
    const double d0c = std::pow(cx - k0.x, 2) + std::pow(cy - k0.y, 2);
    const double d5c = std::pow(cx - k1.x, 2) + std::pow(cy - k1.y, 2);
    if (!(d05 > d0c && d05 > d5c && cx > k0.x && cx < k1.x))
      throw ModelError(where + ": the end tangents (slopes " + fmt(k0.slope) + ", " + fmt(k1.slope) +
                       ") do not meet between the knots; change the slopes or add a knot");
    Section s;
    s.px[0] = k0.x;
    s.py[0] = k0.y;
    s.px[5] = k1.x;
    s.py[5] = k1.y;
    s.px[1] = k0.x + c[i] * (cx - k0.x);
    s.py[1] = k0.y + c[i] * (cy - k0.y);
    s.px[4] = k1.x + c[i] * (cx - k1.x);
    s.py[4] = k1.y + c[i] * (cy - k1.y);
    // Zero curvature at the ends: (P2 − 2P1 + P0) parallel to the end slope.
    s.px[2] = s.px[1] + 0.5 * (cx - s.px[1]);
    s.py[2] = 2 * s.py[1] - s.py[0] + k0.slope * (s.px[2] - 2 * s.px[1] + s.px[0]);
    s.px[3] = s.px[4] + 0.5 * (cx - s.px[4]);
    s.py[3] = 2 * s.py[4] - s.py[5] + k1.slope * (s.px[3] - 2 * s.px[4] + s.px[5]);
    s.ax = to_power_basis(s.px);
    s.ay = to_power_basis(s.py);
    for (int k = 0; k < 5; ++k) {
      s.dax[k] = (k + 1) * s.ax[k + 1];
      s.day[k] = (k + 1) * s.ay[k + 1];
    }
    for (int k = 0; k < 4; ++k) {
      s.ddax[k] = (k + 1) * s.dax[k + 1];
      s.dday[k] = (k + 1) * s.day[k + 1];
    }
    // Start values for Newton: u(x) and du/dx = 1/X'(u) at kTable equal steps of x (X is increasing).
    s.x0 = k0.x;
    s.inv_width = kTable / (k1.x - k0.x);
    s.table[0][0] = 0;
    s.table[kTable][0] = 1;
    for (int j = 1; j < kTable; ++j) {
      const double xj = k0.x + (k1.x - k0.x) * j / kTable;
      s.table[j][0] = solve_monotone(s.ax, xj, s.table[j - 1][0], 1.0, 1.0, 0.5 * (s.table[j - 1][0] + 1.0));
    }
    for (int j = 0; j <= kTable; ++j) {
      double p, d1, d2;
      poly_derivs(s.ax, s.table[j][0], p, d1, d2);
      s.table[j][1] = 1.0 / d1;
    }
    sections_.push_back(s);
  }
}

int SegmentedQuinticBezier::find_section(double x) const {
  const int n = num_sections();
  for (int s = 0; s + 1 < n; ++s)
    if (x < knots_[s + 1].x) return s;
  return n - 1;
}

double SegmentedQuinticBezier::solve_u(int s, double x) const {
  const Section& sec = sections_[s];
  const double t = (x - sec.x0) * sec.inv_width;
  // `!(t > 0)` also catches NaN, whose integer conversion below would index
  // outside the table.
  if (!(t > 0)) return 0;
  if (t >= kTable) return 1;
  const int j = static_cast<int>(t);
  const double f = t - j, h = 1.0 / sec.inv_width;
  double lo = sec.table[j][0], hi = sec.table[j + 1][0];
  // Cubic Hermite guess from the tabulated u and du/dx: error O(h^4), so one
  // or two Newton steps reach round-off.
  const double f2 = f * f, f3 = f2 * f;
  double u = (2 * f3 - 3 * f2 + 1) * lo + (f3 - 2 * f2 + f) * h * sec.table[j][1] + (-2 * f3 + 3 * f2) * hi +
             (f3 - f2) * h * sec.table[j + 1][1];
  if (!(u > lo && u < hi)) u = lo + f * (hi - lo);
  const std::array<double, 6>& a = sec.ax;
  for (int it = 0; it < 30; ++it) {
    const double r = bezier_detail::power_poly(a, u) - x;
    const double inv_d = 1.0 / bezier_detail::power_poly(sec.dax, u);
    if (r > 0)
      hi = u;
    else
      lo = u;
    const double step = r * inv_d;
    // A small step s leaves an error ≈ (X''/2X')·s² after Newton; taking that
    // second-order term too (Chebyshev's method) leaves O(s³) ≈ 1e-18.
    if (std::abs(step) < 1e-6) {
      const double next = u - step - 0.5 * bezier_detail::power_poly(sec.ddax, u) * inv_d * step * step;
      if (next >= lo && next <= hi) return next;
    }
    double next = u - step;
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) <= 1e-15) return next;
    u = next;
  }
  return u;
}

template <bool kCurvature>
CurvePoint SegmentedQuinticBezier::eval_impl(double x) const {
  if (std::isnan(x)) return nan_point();
  CurvePoint r;
  if (x <= knots_.front().x || x >= knots_.back().x) {
    const BezierKnot& k = x <= knots_.front().x ? knots_.front() : knots_.back();
    r.y = k.y + k.slope * (x - k.x);
    r.dy = k.slope;
    return r;
  }
  const int s = find_section(x);
  const double u = solve_u(s, x);
  const Section& sec = sections_[s];
  using bezier_detail::power_poly;
  const double Xu = power_poly(sec.dax, u), Yu = power_poly(sec.day, u);
  r.y = power_poly(sec.ay, u);
  r.dy = Yu / Xu;
  if (kCurvature) {
    const double Xuu = power_poly(sec.ddax, u), Yuu = power_poly(sec.dday, u);
    r.ddy = (Yuu * Xu - Yu * Xuu) / (Xu * Xu * Xu);
  }
  return r;
}

CurvePoint SegmentedQuinticBezier::eval(double x) const { return eval_impl<true>(x); }
CurvePoint SegmentedQuinticBezier::eval_slope(double x) const { return eval_impl<false>(x); }

double SegmentedQuinticBezier::inverse(double y) const {
  if (std::isnan(y)) return y;
  const BezierKnot& first = knots_.front();
  const BezierKnot& last = knots_.back();
  // Left linear extension reaches y < y0 when rising, y > y0 when falling.
  if ((first.slope > 0 && y < first.y) || (first.slope < 0 && y > first.y))
    return first.x + (y - first.y) / first.slope;
  for (int s = 0; s < num_sections(); ++s) {
    const Section& sec = sections_[s];
    const double y0 = sec.py[0], y5 = sec.py[5];
    if (y < std::min(y0, y5) || y > std::max(y0, y5)) continue;
    if (y == y0) return sec.px[0];
    if (y0 == y5) continue;  // flat section: y == y0 already returned
    const double sign = y5 > y0 ? 1.0 : -1.0;
    const double u = solve_monotone(sec.ay, y, 0.0, 1.0, sign, (y - y0) / (y5 - y0));
    return bezier_detail::power_poly(sec.ax, u);
  }
  if ((last.slope > 0 && y > last.y) || (last.slope < 0 && y < last.y)) return last.x + (y - last.y) / last.slope;
  throw NumericalError(name_ + ": no x gives y = " + fmt(y) + " (the curve does not reach it)");
}

}  // namespace bodytwin
