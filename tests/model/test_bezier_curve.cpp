// Segmented quintic Bézier curves and the torque-muscle curves built from them.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "model/bezier_curve.hpp"
#include "model/torque_muscle_curves.hpp"

namespace bodytwin {
namespace {

/// Every curve kind, with parameters of the published sets.
std::vector<SegmentedQuinticBezier> all_curves() {
  return {anderson_active_curve(0.958, 0.932),          // hip extension, Anderson 2007
          gaussian_active_curve(0.942478, 0.509636),    // knee extension, Gymnast
          torque_velocity_curve(1.1484, 0.45),          // hip extension, Anderson-derived
          torque_velocity_curve(1.2656, 0.112303),      // ankle flexion, Gymnast
          anderson_passive_curve(0.476, 5.91, 207.3),   // hip extension (rising)
          anderson_passive_curve(6.25, -4.521, 110.0),  // knee flexion (falling)
          angle_passive_curve(0.79158, 1.5708),         // hip extension, Gymnast (rising)
          angle_passive_curve(-0.0888019, -0.515207)};  // hip flexion, Gymnast (falling)
}

TEST(BezierCurve, ValueSlopeAndCurvatureAreContinuousAtEveryKnot) {
  for (const auto& c : all_curves()) {
    for (const BezierKnot& k : c.knots()) {
      const CurvePoint at = c.eval(k.x);
      EXPECT_NEAR(at.y, k.y, 1e-12);
      EXPECT_NEAR(at.dy, k.slope, 1e-9 * (1 + std::abs(k.slope)));
      EXPECT_NEAR(at.ddy, 0.0, 1e-6 * (1 + std::abs(k.slope)));
      // Just left of the knot: the previous section's end (or the extension).
      const CurvePoint left = c.eval(std::nextafter(k.x, -1e300));
      EXPECT_NEAR(left.y, at.y, 1e-9);
      EXPECT_NEAR(left.dy, at.dy, 1e-6 * (1 + std::abs(k.slope)));
      EXPECT_NEAR(left.ddy, 0.0, 1e-4 * (1 + std::abs(k.slope)));
    }
  }
}

TEST(BezierCurve, DerivativesMatchFiniteDifferences) {
  for (const auto& c : all_curves()) {
    const double lo = c.x_min(), hi = c.x_max(), h = 1e-6 * (hi - lo);
    for (int i = 1; i < 200; ++i) {
      const double x = lo + (hi - lo) * (i + 0.37) / 201.0;
      const CurvePoint p = c.eval(x);
      const CurvePoint pl = c.eval(x - h), pr = c.eval(x + h);
      const double scale = 1 + std::abs(p.dy) + std::abs(p.ddy) * (hi - lo);
      EXPECT_NEAR(p.dy, (pr.y - pl.y) / (2 * h), 1e-5 * scale) << "x = " << x;
      EXPECT_NEAR(p.ddy, (pr.dy - pl.dy) / (2 * h), 1e-4 * scale) << "x = " << x;
      // The templated value with a Jet carries the same first derivative.
      const ceres::Jet<double, 1> xj(x, 0);
      const auto yj = c.value(xj);
      EXPECT_NEAR(yj.a, p.y, 1e-12);
      EXPECT_NEAR(yj.v[0], p.dy, 1e-9 * (1 + std::abs(p.dy)));
    }
  }
}

TEST(BezierCurve, ExtrapolatesLinearlyWithTheEndSlope) {
  const SegmentedQuinticBezier c = angle_passive_curve(0.0, 1.0);
  const BezierKnot last = c.knots().back();
  const CurvePoint p = c.eval(last.x + 0.5);
  EXPECT_NEAR(p.y, last.y + 0.5 * last.slope, 1e-12);
  EXPECT_DOUBLE_EQ(p.dy, last.slope);
  EXPECT_DOUBLE_EQ(p.ddy, 0.0);
  EXPECT_DOUBLE_EQ(c.eval(-3.0).y, 0.0);  // flat foot: no negative passive torque
  EXPECT_NEAR(c.value(last.x + 0.5), p.y, 1e-12);
}

TEST(BezierCurve, InverseOfForwardIsIdentity) {
  // Monotonic curves over their whole domain and beyond.
  for (const auto& c : {torque_velocity_curve(1.2, 0.3), anderson_passive_curve(0.967, 6.09, 120.0),
                        anderson_passive_curve(6.25, -4.521, 110.0), angle_passive_curve(2.0, 2.7)}) {
    const double lo = c.x_min(), hi = c.x_max();
    for (int i = 0; i <= 100; ++i) {
      const double x = lo + (hi - lo) * i / 100.0;
      const double y = c.eval(x).y;
      // Flat parts have many pre-images; compare values there instead.
      const double xi = c.inverse(y);
      EXPECT_NEAR(c.eval(xi).y, y, 1e-10);
      if (std::abs(c.eval(x).dy) > 1e-3) EXPECT_NEAR(xi, x, 1e-8) << "x = " << x;
    }
    const double beyond = c.knots().back().slope != 0 ? hi + 0.3 : lo - 0.3;
    if (c.eval(beyond).dy != 0) EXPECT_NEAR(c.inverse(c.eval(beyond).y), beyond, 1e-9);
  }
  // The rising half of an active curve.
  const SegmentedQuinticBezier a = anderson_active_curve(1.258, 1.133);
  for (double x = a.x_min() + 0.01; x < 1.133 - 0.01; x += 0.01) EXPECT_NEAR(a.inverse(a.eval(x).y), x, 1e-8);
  EXPECT_THROW(a.inverse(1.5), NumericalError);
}

TEST(BezierCurve, SlopeOnlyEvaluationEqualsTheFullOne) {
  // eval_slope is the torque muscles' hot path; it must give eval's y and dy.
  for (const auto& c : all_curves()) {
    const double lo = c.x_min() - 0.2, hi = c.x_max() + 0.2;
    for (int i = 0; i <= 200; ++i) {
      const double x = lo + (hi - lo) * i / 200.0;
      const CurvePoint full = c.eval(x), fast = c.eval_slope(x);
      EXPECT_EQ(fast.y, full.y) << "x = " << x;
      EXPECT_EQ(fast.dy, full.dy) << "x = " << x;
    }
  }
}

TEST(BezierCurve, NaNInputGivesNaNInsteadOfAnOutOfRangeLookup) {
  // A NaN joint angle used to convert to an integer table index (a crash).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& c : all_curves()) {
    EXPECT_TRUE(std::isnan(c.eval(nan).y));
    EXPECT_TRUE(std::isnan(c.eval(nan).dy));
    EXPECT_TRUE(std::isnan(c.eval_slope(nan).y));
    EXPECT_TRUE(std::isnan(c.value(nan)));
    EXPECT_TRUE(std::isnan(c.value(ceres::Jet<double, 1>(nan, 0)).a));
  }
  EXPECT_TRUE(std::isnan(torque_velocity_curve(1.2, 0.3).inverse(nan)));
}

TEST(BezierCurve, RejectsInvalidSections) {
  EXPECT_THROW(SegmentedQuinticBezier({{0, 0, 0}, {0, 1, 0}}, {0.5}), ModelError);      // x not increasing
  EXPECT_THROW(SegmentedQuinticBezier({{0, 0, 0.5}, {1, 1, 0.2}}, {0.5}), ModelError);  // tangents meet at x = 2.67
  EXPECT_THROW(SegmentedQuinticBezier({{0, 0, 2}, {1, 1, 2}}, {0.5}), ModelError);      // parallel, not one line
  EXPECT_THROW(SegmentedQuinticBezier({{0, 0, 0}, {1, 1, 2}}, {1.5}), ModelError);      // c outside (0, 1)
  EXPECT_THROW(SegmentedQuinticBezier({{0, 0, 0}, {1, 1, 2}, {2, 0, 0}}, {0.5}), ModelError);  // c count
  try {
    SegmentedQuinticBezier({{0, 0, 0.5}, {1, 1, 0.2}}, {0.5}, "my curve");
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("my curve: section 0"), std::string::npos) << e.what();
  }
  // A straight line (parallel tangents on one line) is a valid section.
  const SegmentedQuinticBezier line({{0, 1, 2}, {1, 3, 2}}, {0.5});
  EXPECT_NEAR(line.eval(0.3).y, 1.6, 1e-12);
}

TEST(MuscleCurves, ActiveCurvesPeakAtOneAndFallMonotonically) {
  const SegmentedQuinticBezier a = anderson_active_curve(0.958, 0.932);
  EXPECT_DOUBLE_EQ(a.eval(0.932).y, 1.0);
  const SegmentedQuinticBezier g = gaussian_active_curve(0.733038, 1.21999);
  EXPECT_DOUBLE_EQ(g.eval(0.733038).y, 1.0);
  for (const auto* c : {&a, &g}) {
    const double peak = c->knots()[2].x;
    for (double x = c->x_min(); x < c->x_max(); x += 0.005) {
      const double d = c->eval(x).dy;
      if (x < peak)
        EXPECT_GE(d, -1e-12) << x;
      else
        EXPECT_LE(d, 1e-12) << x;
      EXPECT_GE(c->eval(x).y, -1e-12);
    }
  }
  // Anderson's curve is close to (not equal to) the cosine it stands for.
  for (double t = -0.9; t <= 0.9; t += 0.05) {
    const double x = 0.932 + t * M_PI / (2 * 0.958);
    EXPECT_NEAR(a.eval(x).y, std::cos(0.958 * (x - 0.932)), 0.03) << x;
  }
  // The Gaussian curve passes through e^-1/2 at one sigma.
  EXPECT_NEAR(g.eval(0.733038 + 1.21999).y, std::exp(-0.5), 1e-12);
}

TEST(MuscleCurves, TorqueVelocityHasItsDefiningValues) {
  const double ecc = 1.2656, half = 0.112303;
  const SegmentedQuinticBezier v = torque_velocity_curve(ecc, half);
  EXPECT_DOUBLE_EQ(v.eval(0.0).y, 1.0);
  EXPECT_DOUBLE_EQ(v.eval(1.0).y, 0.0);
  EXPECT_DOUBLE_EQ(v.eval(-1.0).y, ecc);
  EXPECT_DOUBLE_EQ(v.eval(-1.5).y, ecc);  // eccentric plateau
  EXPECT_DOUBLE_EQ(v.eval(1.5).y, 0.0);   // no negative torque beyond ωmax
  // Follows the Hill hyperbola h(0.5) = tV½ closely (the fit is over 10 samples).
  EXPECT_NEAR(v.eval(0.5).y, half, 0.01);
  for (double w = -1.2; w < 1.2; w += 0.01) EXPECT_LE(v.eval(w).dy, 1e-12) << w;
  const double c = torque_velocity_concentric_c(half);
  EXPECT_GT(c, 0.0);
  EXPECT_LT(c, 1.0);
  EXPECT_THROW(torque_velocity_curve(1.1, 0.5), ModelError);
  EXPECT_THROW(torque_velocity_curve(0.9, 0.25), ModelError);
}

TEST(MuscleCurves, PassiveCurvesAreZeroAndOneAtTheirDefiningAngles) {
  for (const auto& [t0, t1] : std::vector<std::pair<double, double>>{
           {0.79158, 1.5708}, {-0.0888019, -0.515207}, {2.00713, 2.70526}, {0, -0.174533}}) {
    const SegmentedQuinticBezier p = angle_passive_curve(t0, t1);
    EXPECT_NEAR(p.eval(t0).y, 0.0, 1e-15);
    EXPECT_NEAR(p.eval(t1).y, 1.0, 1e-15);
    EXPECT_NEAR(p.eval(t1).dy, 4.6 / (t1 - t0), 1e-9);
    const double dir = t1 > t0 ? 1 : -1;
    for (double x = std::min(t0, t1) - 0.2; x < std::max(t0, t1) + 0.2; x += 0.002)
      EXPECT_GE(dir * p.eval(x).dy, -1e-12) << x;
  }
  // Anderson hip extension: b e^(kθ) reaches τref at x3 and 1 % of it at x1.
  const double b = 0.476, k = 5.91, tau = 207.3;
  const SegmentedQuinticBezier p = anderson_passive_curve(b, k, tau);
  const double x3 = std::log(tau / b) / k, x1 = std::log(0.01 * tau / b) / k;
  EXPECT_NEAR(p.eval(x3).y, 1.0, 1e-15);
  EXPECT_NEAR(p.eval(x1).y, 0.01, 1e-15);
  EXPECT_NEAR(p.eval(x1 - 2 / k).y, 0.0, 1e-15);
  EXPECT_THROW(angle_passive_curve(0.3, 0.3), ModelError);
  EXPECT_THROW(anderson_passive_curve(-1, 5, 100), ModelError);
}

}  // namespace
}  // namespace bodytwin
