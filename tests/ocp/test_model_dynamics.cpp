// The rigid-body ODE (ABA) used by optimal control: values against a
// hand-derived pendulum, exact sensitivities against central differences, and
// the 12-DoF planar body example.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "model/rnea.hpp"
#include "ocp/examples.hpp"
#include "ocp/integrator.hpp"
#include "ocp/model_dynamics.hpp"

namespace bodytwin::ocp {
namespace {

TEST(OcpModelDynamics, PendulumMatchesHandDerivedOde) {
  // A point-like bob (m, radius of gyration k) on a rod of length l, revolute about y:
  // (I_c + m l²) θ'' = τ - m g l sin θ for the bob hanging at -z.
  const double m = 2.0, l = 0.7, k = 0.05, g = 9.81;
  Model model;
  const Mat3<double> Ic = Mat3<double>::Identity() * m * k * k;
  model.add_body(-1, Transform<double>(), JointType::Revolute, Vec3<double>(0, 1, 0),
                 SpatialInertia<double>::from_com(m, Vec3<double>(0, 0, -l), Ic), "bob", "swing");
  ModelDynamics dyn(model);
  EXPECT_EQ(dyn.nx(), 2);
  EXPECT_EQ(dyn.state_names(), (std::vector<std::string>{"swing", "swing_dot"}));
  EXPECT_EQ(dyn.control_names(), (std::vector<std::string>{"swing_torque"}));
  const NodeFunction f = dyn.function();
  for (double th : {-1.0, 0.3, 2.0}) {
    const double x[2] = {th, 0.4}, u[1] = {1.5};
    double xd[2];
    f(0.0, x, u, nullptr, xd);
    EXPECT_NEAR(xd[0], 0.4, 1e-15);
    // Rotation about +y moves a point at -z towards -x; gravity torque -m g l sin θ.
    EXPECT_NEAR(xd[1], (1.5 - m * g * l * std::sin(th)) / (m * k * k + m * l * l), 1e-12);
  }
  EXPECT_THROW(ModelDynamics(model, {3}), InputError);
}

TEST(OcpModelDynamics, PlanarBodySensitivitiesMatchCentralDifferences) {
  const Model model = examples::planar_body_model();
  ASSERT_EQ(model.nv(), 12);
  EXPECT_NEAR(model.total_mass(), 73.0 * (1 - 2 * 0.0137), 0.2);  // all but the feet
  // Underactuated variant: only the legs and trunk driven.
  ModelDynamics dyn(model, {0, 1, 2, 3, 4});
  const NodeFunction f = dyn.function();
  IntervalSpec spec{&f, nullptr, true, 24, 5, 0, 0, 1};
  IntegratorOptions opt;
  opt.substeps = 2;
  std::vector<double> x0(24), ua(5), ub(5);
  for (int i = 0; i < 24; ++i) x0[i] = 0.1 * std::sin(1.0 + i);
  for (int i = 0; i < 5; ++i) ua[i] = 10.0 * std::cos(i), ub[i] = -5.0 + i;
  IntervalResult r;
  ASSERT_TRUE(integrate_with_sensitivities(spec, opt, x0.data(), ua.data(), ub.data(), nullptr, 0.05, true, r));
  ASSERT_EQ(r.ncols, 24 + 5 + 5 + 1);
  std::vector<double> w = x0;
  w.insert(w.end(), ua.begin(), ua.end());
  w.insert(w.end(), ub.begin(), ub.end());
  w.push_back(0.05);
  double amax = 0, err = 0;
  for (double v : r.dx1) amax = std::max(amax, std::abs(v));
  for (int c = 0; c < r.ncols; ++c) {
    std::vector<double> wp = w, wm = w, xp(24), xm(24);
    const double h = 1e-6 * std::max(1.0, std::abs(w[c]));
    wp[c] += h;
    wm[c] -= h;
    double q;
    ASSERT_TRUE(integrate_interval<double>(spec, opt, &wp[0], &wp[24], &wp[29], nullptr, wp[34], xp.data(), q));
    ASSERT_TRUE(integrate_interval<double>(spec, opt, &wm[0], &wm[24], &wm[29], nullptr, wm[34], xm.data(), q));
    for (int i = 0; i < 24; ++i) {
      const double fd = (xp[i] - xm[i]) / (2 * h), ad = r.dx1[i * r.ncols + c];
      err = std::max(err, std::abs(ad - fd) / std::max(std::abs(ad), 1e-3 * amax));
    }
  }
  EXPECT_LE(err, 1e-6);
}

// The analytic ABA Jacobian (ModelDynamics::function) gives the sensitivities
// the Jet run of the same RK scheme gives — the same discrete derivatives by
// another route, so equal to rounding (1e-9 of the largest entry) — with a
// Lagrange integrand (differentiated by Jets inside the chain rule), a
// global parameter column, the duration column and both control
// interpolations.
TEST(OcpModelDynamics, AnalyticAbaSensitivitiesEqualTheJetOnes) {
  const Model model = examples::planar_body_model();
  ModelDynamics dyn(model, {0, 1, 2, 3, 4, 5});
  const NodeFunction analytic = dyn.function(), jets(dyn.nx(), dyn, SecondOrder{});
  ASSERT_TRUE(analytic.has_jacobian());
  ASSERT_FALSE(jets.has_jacobian());
  const NodeFunction effort(1, [](const auto& t, const auto* x, const auto* u, const auto* p, auto* o) {
    o[0] = p[0] * (u[0] * u[0] + u[5] * u[5]) + x[13] * x[13] * t;
  });
  for (bool linear : {true, false}) {
    IntervalSpec a{&analytic, &effort, linear, 24, 6, 1, 3, 10}, j{&jets, &effort, linear, 24, 6, 1, 3, 10};
    IntegratorOptions opt;
    opt.substeps = 3;
    std::vector<double> x0(24), ua(6), ub(6), p = {0.7};
    for (int i = 0; i < 24; ++i) x0[i] = 0.2 * std::sin(2.0 + i);
    for (int i = 0; i < 6; ++i) ua[i] = 8.0 * std::cos(i), ub[i] = 3.0 - i;
    IntervalResult ra, rj;
    ASSERT_TRUE(integrate_with_sensitivities(a, opt, x0.data(), ua.data(), ub.data(), p.data(), 0.9, true, ra));
    ASSERT_TRUE(integrate_with_sensitivities(j, opt, x0.data(), ua.data(), ub.data(), p.data(), 0.9, true, rj));
    ASSERT_EQ(ra.ncols, rj.ncols);
    ASSERT_EQ(ra.ncols, 24 + 6 + (linear ? 6 : 0) + 1 + 1);
    double scale = 0, worst = 0;
    for (double v : rj.dx1) scale = std::max(scale, std::abs(v));
    for (size_t i = 0; i < rj.dx1.size(); ++i) worst = std::max(worst, std::abs(ra.dx1[i] - rj.dx1[i]));
    EXPECT_LE(worst, 1e-9 * scale) << (linear ? "piecewise linear" : "piecewise constant");
    for (int c = 0; c < ra.ncols; ++c) EXPECT_NEAR(ra.dq[c], rj.dq[c], 1e-9 * (1 + std::abs(rj.dq[c]))) << c;
    for (int i = 0; i < 24; ++i) EXPECT_NEAR(ra.x1[i], rj.x1[i], 1e-12 * (1 + std::abs(rj.x1[i])));
    EXPECT_NEAR(ra.q, rj.q, 1e-12 * (1 + std::abs(rj.q)));
  }
}

TEST(OcpModelDynamics, SquatToStandGuessHoldsPosturesAgainstGravity) {
  InitialGuess g;
  const Problem pb = examples::squat_to_stand(10, 1.2, &g);
  pb.validate();
  ASSERT_EQ(pb.nx(), 24);
  ASSERT_EQ(g.sample_controls.size(), g.sample_time.size());
  // With the guessed torques and zero velocity the accelerations vanish.
  const NodeFunction& f = pb.stages[0].dynamics;
  std::vector<double> x = g.sample_states[3], xd(24);
  for (int i = 12; i < 24; ++i) x[i] = 0;
  f(0.0, x.data(), g.sample_controls[3].data(), nullptr, xd.data());
  for (int i = 12; i < 24; ++i) EXPECT_NEAR(xd[i], 0.0, 1e-9) << pb.state_names[i];
}

TEST(OcpModelDynamics, SquatLeastSquaresIsTheTrapezoidalEffort) {
  // ½Σ|r_k|² over the nodes equals the trapezoidal rule of
  // Σ(τ_i/τ_max,i)² + w Σ q̇_i², evaluated here by hand at the guess.
  const int N = 4;
  const double T = 1.2, w = 1e-4, h = T / N;
  InitialGuess g;
  const Problem pb = examples::squat_to_stand_least_squares(N, T, &g, w);
  pb.validate();
  EXPECT_TRUE(pb.least_squares_only());
  const NodeFunction& r = pb.stages[0].residual;
  ASSERT_EQ(r.dim(), 24);
  const std::vector<double> tau_max = {200, 300, 300, 200, 150, 30, 60, 30, 10, 60, 30, 10};
  double half_sq = 0, trapezoid = 0;
  for (int k = 0; k <= N; ++k) {
    const double t = k * h;
    const std::vector<double> x = interpolate_samples(g.sample_time, g.sample_states, t);
    const std::vector<double> u = interpolate_samples(g.sample_time, g.sample_controls, t);
    std::vector<double> res(24);
    r(t, x.data(), u.data(), nullptr, res.data());
    for (double v : res) half_sq += 0.5 * v * v;
    double integrand = 0;
    for (int i = 0; i < 12; ++i) integrand += std::pow(u[i] / tau_max[i], 2) + w * x[12 + i] * x[12 + i];
    trapezoid += (k == 0 || k == N ? 0.5 : 1.0) * h * integrand;
  }
  EXPECT_GT(trapezoid, 1e-3);
  EXPECT_NEAR(half_sq, trapezoid, 1e-12 * trapezoid);
}

}  // namespace
}  // namespace bodytwin::ocp
