// Optimal-control problems with known (mostly analytic) solutions.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "ocp/examples.hpp"
#include "ocp/solver.hpp"
#include "test_problems.hpp"

namespace bodytwin::ocp {
namespace {

using testing::double_integrator;
using testing::energy;
using testing::quiet;

TEST(OcpKnownSolutions, MinimumEnergyDoubleIntegrator) {
  // Rest to rest over 1 m in 1 s minimising ∫u²: u*(t) = 6 - 12t, J* = 12.
  // Linear u is exactly representable and RK4 is exact here, so the discrete
  // optimum equals the analytic one.
  const Solution sol = solve(examples::min_energy_double_integrator(20), quiet());
  ASSERT_TRUE(sol.summary.converged()) << sol.summary.brief();
  EXPECT_EQ(sol.summary.ipopt_status, "Solve_Succeeded");
  EXPECT_NEAR(sol.objective, 12.0, 1e-6);
  const StageResult& r = sol.stages[0];
  for (size_t k = 0; k < r.time.size(); ++k) {
    const double t = r.time[k];
    EXPECT_NEAR(r.controls[k][0], 6 - 12 * t, 1e-5) << "t = " << t;
    EXPECT_NEAR(r.states[k][0], 3 * t * t - 2 * t * t * t, 1e-7);
  }
  EXPECT_LT(sol.summary.constraint_violation, 1e-8);
}

TEST(OcpKnownSolutions, BrysonDenhamStateConstraint) {
  // Bryson & Ho (1975) sec. 3.11: x(0)=0, v(0)=1, x(1)=0, v(1)=-1, x <= l,
  // min ½∫u². For l = 1/9 <= 1/6 the optimum is J* = 4/(9l) = 4 with the
  // constraint active on [3l, 1-3l] (u = 0 there) and u(0) = -2/(3l) = -6.
  const double l = 1.0 / 9;
  const Problem pb = examples::bryson_denham(90, l);
  const Solution sol = solve(pb, quiet());
  ASSERT_TRUE(sol.summary.converged()) << sol.summary.brief();
  EXPECT_NEAR(sol.objective, 4.0, 0.02);
  const StageResult& r = sol.stages[0];
  double xmax = -1;
  for (size_t k = 0; k < r.time.size(); ++k) {
    xmax = std::max(xmax, r.states[k][0]);
    const double t = r.time[k];
    if (t > 3 * l + 0.03 && t < 1 - 3 * l - 0.03) {
      EXPECT_NEAR(r.controls[k][0], 0.0, 0.05) << "t = " << t;
    }
  }
  EXPECT_LE(xmax, l + 1e-7);
  EXPECT_GE(xmax, l - 1e-6);  // the constraint is active
  EXPECT_NEAR(r.controls[0][0], -6.0, 0.15);
}

Problem minimum_time(ControlInterpolation ci) {
  // Rest to rest over 1 m with |u| <= 1: bang-bang, T* = 2 s.
  Problem pb = double_integrator(20, 1.0);
  pb.controls = ci;
  Stage& st = pb.stages[0];
  st.free_duration = true;
  st.duration_min = 0.1;
  st.duration_max = 10;
  st.mayer = NodeFunction(1, [](const auto& t, const auto*, const auto*, const auto*, auto* o) { o[0] = t; });
  st.u_lower = {-1};
  st.u_upper = {1};
  pb.fix_state(0, 0, {0, 0});
  pb.fix_state(0, -1, {1, 0});
  return pb;
}

TEST(OcpKnownSolutions, MinimumTimeFreeFinalTime) {
  // Piecewise constant controls with an even number of intervals represent
  // the bang-bang optimum exactly.
  const Solution pwc = solve(minimum_time(ControlInterpolation::PiecewiseConstant), quiet());
  ASSERT_TRUE(pwc.summary.converged()) << pwc.summary.brief();
  EXPECT_NEAR(pwc.stages[0].duration, 2.0, 1e-5);
  EXPECT_NEAR(pwc.stages[0].controls[0][0], 1.0, 1e-5);
  EXPECT_NEAR(pwc.stages[0].controls[15][0], -1.0, 1e-5);
  // Active control bounds are reported in the diagnosis.
  EXPECT_GE(pwc.diagnosis.active_bound_count, 18);
  // Piecewise linear controls need one interval to switch: slightly slower.
  const Solution pwl = solve(minimum_time(ControlInterpolation::PiecewiseLinear), quiet());
  ASSERT_TRUE(pwl.summary.converged()) << pwl.summary.brief();
  EXPECT_GE(pwl.stages[0].duration, 2.0 - 1e-6);
  EXPECT_LE(pwl.stages[0].duration, 2.05);
}

TEST(OcpKnownSolutions, CartPoleSwingUp) {
  const Problem pb = examples::cart_pole_swing_up(50);
  const Solution sol = solve(pb, quiet());
  ASSERT_TRUE(sol.summary.converged()) << sol.summary.brief();
  // Re-simulate the optimal piecewise-linear force with a tight adaptive
  // integrator: the motion must reach the upright target at rest.
  const NodeFunction& f = pb.stages[0].dynamics;
  IntegratorOptions tight;
  tight.method = IntegratorMethod::RKF45;
  tight.rtol = 1e-11;
  tight.atol = 1e-12;
  const StageResult& r = sol.stages[0];
  std::vector<double> x = r.states[0];
  for (int k = 0; k < 50; ++k) {
    IntervalSpec spec{&f, nullptr, true, 4, 1, 0, k, 50};
    std::vector<double> x1(4);
    double q;
    ASSERT_TRUE(integrate_interval<double>(spec, tight, x.data(), r.controls[k].data(), r.controls[k + 1].data(),
                                           nullptr, 2.0, x1.data(), q));
    x = x1;
  }
  EXPECT_NEAR(x[0], 1.0, 1e-3);
  EXPECT_NEAR(x[1], M_PI, 1e-3);
  EXPECT_NEAR(x[2], 0.0, 1e-2);
  EXPECT_NEAR(x[3], 0.0, 1e-2);
  for (const auto& u : r.controls) EXPECT_LE(std::abs(u[0]), 20.0 + 1e-6);
  // The same optimum with the adaptive integrator in the NLP.
  SolverOptions o = quiet();
  o.integrator.method = IntegratorMethod::RKF45;
  o.integrator.rtol = 1e-9;
  const Solution sol45 = solve(pb, o);
  ASSERT_TRUE(sol45.summary.converged()) << sol45.summary.brief();
  EXPECT_NEAR(sol45.objective, sol.objective, 1e-3 * sol.objective);
}

/// J*(a, b, T) of min ∫u² for ẍ = u, a = Δx - v0 T, b = Δv (closed form).
double energy_cost(double x0, double v0, double x1, double v1, double T) {
  const double a = x1 - x0 - v0 * T, b = v1 - v0;
  return 12 * a * a / (T * T * T) - 12 * a * b / (T * T) + 4 * b * b / T;
}

TEST(OcpKnownSolutions, TwoStagesWithVelocityJump) {
  // Stage 1 from rest, an impact map v+ = -e v- (e = 0.5) at the boundary,
  // stage 2 to rest at x = 1; min ∫u² over both. The optimum over the free
  // boundary state (xm, vm) of J1 + J2 is a 2-D quadratic, solved here exactly.
  const double e = 0.5;
  Problem pb = double_integrator(20, 1.0);
  pb.stages.push_back(pb.stages[0]);
  pb.stages[0].name = "before";
  pb.stages[1].name = "after";
  for (auto& st : pb.stages) st.lagrange = energy(1.0);
  pb.stages[0].transition = NodeFunction(2, [e](const auto&, const auto* x, const auto*, const auto*, auto* o) {
    o[0] = x[0];
    o[1] = -e * x[1];
  });
  pb.stages[1].continue_controls = false;  // the force may jump at impact
  pb.fix_state(0, 0, {0, 0});
  pb.fix_state(1, -1, {1, 0});
  const Solution sol = solve(pb, quiet());
  ASSERT_TRUE(sol.summary.converged()) << sol.summary.brief();

  auto J = [&](double xm, double vm) { return energy_cost(0, 0, xm, vm, 1) + energy_cost(xm, -e * vm, 1, 0, 1); };
  // Quadratic: gradient and Hessian from exact central differences.
  Eigen::Matrix2d H;
  Eigen::Vector2d g;
  const double h = 1.0;
  g << (J(h, 0) - J(-h, 0)) / (2 * h), (J(0, h) - J(0, -h)) / (2 * h);
  H(0, 0) = (J(h, 0) - 2 * J(0, 0) + J(-h, 0)) / (h * h);
  H(1, 1) = (J(0, h) - 2 * J(0, 0) + J(0, -h)) / (h * h);
  H(0, 1) = H(1, 0) = (J(h, h) - J(h, -h) - J(-h, h) + J(-h, -h)) / (4 * h * h);
  const Eigen::Vector2d y = -H.ldlt().solve(g);
  EXPECT_NEAR(sol.objective, J(y[0], y[1]), 1e-6);
  const auto& end1 = sol.stages[0].states.back();
  const auto& start2 = sol.stages[1].states.front();
  EXPECT_NEAR(end1[0], y[0], 1e-6);
  EXPECT_NEAR(end1[1], y[1], 1e-6);
  EXPECT_NEAR(start2[0], end1[0], 1e-9);
  EXPECT_NEAR(start2[1], -e * end1[1], 1e-9);
  EXPECT_NEAR(sol.stages[1].start_time, 1.0, 1e-12);

  // Controls continuous across the boundary (the default) can only cost more.
  pb.stages[1].continue_controls = true;
  const Solution cont = solve(pb, quiet());
  ASSERT_TRUE(cont.summary.converged()) << cont.summary.brief();
  EXPECT_GE(cont.objective, sol.objective - 1e-8);
  EXPECT_NEAR(cont.stages[0].controls.back()[0], cont.stages[1].controls.front()[0], 1e-12);
}

TEST(OcpKnownSolutions, SpringStiffnessMakesEffortVanish) {
  // Horizontal pendulum I θ'' = τ - k θ with a parallel spring k (a global
  // parameter), forced to oscillate with period P: θ(0) = A, θ'(0) = 0,
  // θ(P/2) = -A, periodic. With k = I ω², ω = 2π/P, the free oscillation does
  // it with τ ≡ 0: the minimum of ∫τ² is 0 there.
  const double k_star = 0.5 * std::pow(2 * M_PI / 1.0, 2);
  InitialGuess guess;
  const Problem pb = examples::spring_pendulum(40, &guess, 0.5, 1.0, 0.5);
  EXPECT_NEAR(guess.parameters.at(0), 0.25 * k_star, 1e-12);
  const Solution sol = solve(pb, quiet(), guess);
  ASSERT_TRUE(sol.summary.converged()) << sol.summary.brief();
  EXPECT_NEAR(sol.parameters[0], k_star, 1e-4 * k_star);
  EXPECT_LT(sol.objective, 1e-8);
  EXPECT_NE(results_json(pb, sol).find("\"stiffness\""), std::string::npos);
}

TEST(OcpKnownSolutions, InfeasibleProblemIsReportedAsSuch) {
  // 1 m rest to rest in 1 s needs |u| up to 4 m/s² at best; |u| <= 1 cannot.
  Problem pb = double_integrator(20, 1.0);
  pb.stages[0].lagrange = energy(1.0);
  pb.stages[0].u_lower = {-1};
  pb.stages[0].u_upper = {1};
  pb.fix_state(0, 0, {0, 0});
  pb.fix_state(0, -1, {1, 0});
  const Solution sol = solve(pb, quiet());
  EXPECT_EQ(sol.summary.status, Status::Infeasible) << sol.summary.brief();
  EXPECT_EQ(sol.summary.ipopt_status, "Infeasible_Problem_Detected");
  EXPECT_FALSE(sol.summary.usable());
  EXPECT_NE(sol.summary.message.find("infeasib"), std::string::npos);
  EXPECT_GT(sol.summary.constraint_violation, 1e-3);
  ASSERT_GT(sol.diagnosis.violation_count, 0);
  EXPECT_NE(sol.diagnosis.violations[0].name.find("stage 'move'"), std::string::npos) << sol.diagnosis.report();
  EXPECT_NE(sol.diagnosis.report().find("violated constraints"), std::string::npos);
  EXPECT_NE(results_json(pb, sol).find("\"infeasible\""), std::string::npos);
}

}  // namespace
}  // namespace bodytwin::ocp
