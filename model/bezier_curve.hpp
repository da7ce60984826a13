#pragma once
/// \file
/// Segmented quintic Bézier curves y = f(x): C2-continuous chains of quintic
/// Bézier sections ("corners") joined at knots, as in Millard et al. (2013,
/// "Flexing computational muscle", J Biomech Eng 135:021005). Torque-muscle
/// curves (torque_muscle_curves.hpp) are built from them.
///
/// Construction of one section from (x0, y0, slope s0) to (x1, y1, slope s1)
/// with a shape parameter c ∈ (0, 1) (Millard et al. 2013, J Biomech Eng 135:021005):
///   C  = intersection of the two end tangents (midpoint in x if the slopes
///        are equal), P0 = (x0, y0), P5 = (x1, y1),
///   P1 = P0 + c·(C − P0), P4 = P5 + c·(C − P5),
///   P2.x = P1.x + ½(C.x − P1.x), P2.y = 2·P1.y − P0.y + s0·(P2.x − 2·P1.x + P0.x),
///   P3 mirrors P2 from the end.
/// P2 and P3 make d²y/dx² = 0 at both ends, so joined sections match value,
/// slope and (zero) curvature at every knot: the chain is C2. Outside
/// [x_min, x_max] the curve continues as a straight line with the end slope
/// (also C2 there, since the end curvature is zero).
///
/// Evaluation is templated on the argument's scalar: the control points are
/// plain doubles, and the argument may be a ceres::Jet. The Bézier parameter u
/// is found in double precision and then carried into the AD type by one
/// Newton step, u_T = u + (x − X(u))/X'(u), which gives exact first
/// derivatives dy/dx = Y'(u)/X'(u).

#include <array>
#include <string>
#include <vector>

#include "model/scalar.hpp"

namespace bodytwin {

/// One knot of a curve: the curve passes through (x, y) with slope dy/dx.
struct BezierKnot {
  double x = 0, y = 0, slope = 0;
};

/// Maps a user "curviness" k ∈ [0, 1] to the section parameter c = 0.1 + 0.8·k.
inline double curviness_to_c(double k) { return 0.1 + 0.8 * k; }

/// Value and first two derivatives of a curve at one point.
struct CurvePoint {
  double y = 0, dy = 0, ddy = 0;  ///< f(x), df/dx, d²f/dx²
};

/// A C2 chain of quintic Bézier sections; immutable after construction.
class SegmentedQuinticBezier {
 public:
  SegmentedQuinticBezier() = default;

  /// Builds the chain through `knots` (x strictly increasing, at least 2).
  /// `c[i]` is the raw section parameter (0 < c < 1) of the section from knot
  /// i to i+1, so c.size() == knots.size() − 1. `name` is used in errors.
  /// Throws ModelError when the knots are not increasing or a section is not
  /// a valid "C" corner (the end tangents must meet between the knots:
  /// |P0P5|² > |P0C|² and |P5C|²).
  SegmentedQuinticBezier(const std::vector<BezierKnot>& knots, const std::vector<double>& c,
                         const std::string& name = "curve");

  bool empty() const { return sections_.empty(); }
  int num_sections() const { return static_cast<int>(sections_.size()); }
  double x_min() const { return knots_.front().x; }
  double x_max() const { return knots_.back().x; }
  const std::vector<BezierKnot>& knots() const { return knots_; }
  /// Control points of section s: {x0..x5}, {y0..y5}.
  const std::array<double, 6>& control_x(int s) const { return sections_[s].px; }
  const std::array<double, 6>& control_y(int s) const { return sections_[s].py; }

  /// f(x) with the derivatives, in double. NaN x gives NaN y, dy, ddy (as do
  /// eval_slope, value and inverse).
  CurvePoint eval(double x) const;
  /// f(x) and df/dx only (ddy left 0): the torque muscles' hot path, which
  /// needs no curvature.
  CurvePoint eval_slope(double x) const;
  /// f(x) for any scalar (double or ceres::Jet); see the file comment.
  template <typename T>
  T value(const T& x) const;

  /// The smallest x with f(x) = y, searching the sections whose y-range holds
  /// y (and the linear extensions when y lies beyond an end value). Meant for
  /// monotonic curves or a monotonic part of one. Throws NumericalError if no
  /// section reaches y.
  double inverse(double y) const;

 private:
  static constexpr int kTable = 32;
  // Laid out in the order eval touches it (start x, table scale,
  // polynomials, then one (u, du/dx) pair of the table), so an evaluation
  // reads about six cache lines of a section.
  struct Section {
    double x0 = 0;                         ///< px[0], where the table starts
    double inv_width = 0;                  ///< kTable/(x5 − x0)
    std::array<double, 6> ax{}, ay{};      ///< the Bézier polynomials in the power basis, Σ a_k u^k
    std::array<double, 5> dax{}, day{};    ///< coefficients of X'(u), Y'(u)
    std::array<double, 4> ddax{}, dday{};  ///< coefficients of X''(u), Y''(u)
    /// (u, du/dx) at kTable equal x-steps: cubic Hermite start values for Newton.
    std::array<std::array<double, 2>, kTable + 1> table{};
    std::array<double, 6> px{}, py{};  ///< Bézier control points
  };
  std::vector<BezierKnot> knots_;
  std::vector<Section> sections_;
  std::string name_;

  int find_section(double x) const;
  /// eval (kCurvature) and eval_slope share this body.
  template <bool kCurvature>
  CurvePoint eval_impl(double x) const;
  /// Solves X_s(u) = x for u ∈ [0, 1].
  double solve_u(int s, double x) const;
};

// ----------------------------------------------------------------------------
namespace bezier_detail {
/// Σ a_k u^k (Horner) for any scalar.
template <typename T, size_t N>
T power_poly(const std::array<double, N>& a, const T& u) {
  T r = T(a[N - 1]);
  for (int k = static_cast<int>(N) - 2; k >= 0; --k) r = r * u + T(a[k]);
  return r;
}
}  // namespace bezier_detail

template <typename T>
T SegmentedQuinticBezier::value(const T& x) const {
  const double xd = scalar_value(x);
  if (xd <= knots_.front().x) return T(knots_.front().y) + T(knots_.front().slope) * (x - T(knots_.front().x));
  if (xd >= knots_.back().x) return T(knots_.back().y) + T(knots_.back().slope) * (x - T(knots_.back().x));
  const int s = find_section(xd);
  const Section& sec = sections_[s];
  const double u = solve_u(s, xd);
  const double xu = bezier_detail::power_poly(sec.dax, u);
  const double xval = bezier_detail::power_poly(sec.ax, u);
  const T uT = T(u) + (x - T(xval)) / T(xu);
  return bezier_detail::power_poly(sec.ay, uT);
}

}  // namespace bodytwin
