// Solver behaviour: true statuses, warm start, Gauss–Newton, scaling, initial
// guesses, progress output, results files and input validation.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "ocp/examples.hpp"
#include "ocp/solver.hpp"
#include "ocp/transcription.hpp"
#include "test_problems.hpp"

namespace bodytwin::ocp {
namespace {

using testing::double_integrator;
using testing::energy;
using testing::quiet;

Problem min_energy(int intervals = 20) {
  Problem pb = double_integrator(intervals, 1.0);
  pb.stages[0].lagrange = energy(1.0);
  pb.fix_state(0, 0, {0, 0});
  pb.fix_state(0, -1, {1, 0});
  return pb;
}

TEST(OcpSolver, StoppedEarlyIsNeverReportedOptimal) {
  SolverOptions o = quiet();
  o.max_iterations = 3;
  const Solution sol = solve(examples::cart_pole_swing_up(20), o);
  EXPECT_EQ(sol.summary.status, Status::MaxIterations);
  EXPECT_EQ(sol.summary.ipopt_status, "Maximum_Iterations_Exceeded");
  EXPECT_FALSE(sol.summary.converged());
  EXPECT_FALSE(sol.summary.usable());
  EXPECT_NE(sol.summary.message.find("max_iterations"), std::string::npos);
  EXPECT_EQ(sol.summary.brief().find("optimal"), std::string::npos) << sol.summary.brief();
}

TEST(OcpSolver, WallTimeLimit) {
  SolverOptions o = quiet();
  o.max_wall_time = 1e-9;
  const Solution sol = solve(examples::cart_pole_swing_up(20), o);
  EXPECT_EQ(sol.summary.status, Status::WallTimeLimit);
  EXPECT_EQ(sol.summary.ipopt_status, "User_Requested_Stop");
  EXPECT_NE(sol.summary.message.find("not converged"), std::string::npos);
}

TEST(OcpSolver, WarmStartFromPreviousSolution) {
  const Problem pb = examples::cart_pole_swing_up(30);
  const Solution cold = solve(pb, quiet());
  ASSERT_TRUE(cold.summary.converged()) << cold.summary.brief();
  const Solution warm = solve(pb, quiet(), {}, &cold);
  ASSERT_TRUE(warm.summary.converged()) << warm.summary.brief();
  EXPECT_LT(warm.summary.iterations, cold.summary.iterations / 2);
  EXPECT_NEAR(warm.objective, cold.objective, 1e-6 * cold.objective);
  // A different layout is refused with a message.
  EXPECT_THROW(solve(examples::cart_pole_swing_up(20), quiet(), {}, &cold), InputError);
}

Problem tracking(int intervals) {
  // Track x_ref(t) = sin(2t) with small control effort, all as node residuals.
  Problem pb = double_integrator(intervals, 2.0);
  pb.stages[0].residual = NodeFunction(2, [](const auto& t, const auto* x, const auto* u, const auto*, auto* r) {
    using std::sin;
    r[0] = 3.0 * (x[0] - sin(2.0 * t));
    r[1] = 0.1 * u[0];
  });
  pb.fix_state(0, 0, {0, 0});
  return pb;
}

TEST(OcpSolver, GaussNewtonMatchesLimitedMemory) {
  const Problem pb = tracking(30);
  SolverOptions gn = quiet();
  gn.hessian = HessianApproximation::GaussNewton;
  const Solution a = solve(pb, gn);
  const Solution b = solve(pb, quiet());
  ASSERT_TRUE(a.summary.converged()) << a.summary.brief();
  ASSERT_TRUE(b.summary.converged()) << b.summary.brief();
  EXPECT_NEAR(a.objective, b.objective, 1e-7 * std::max(1.0, b.objective));
  EXPECT_LT(a.summary.iterations, b.summary.iterations);
  // Gauss–Newton needs a least-squares objective.
  EXPECT_THROW(solve(min_energy(), gn), InputError);
}

TEST(OcpSolver, ExactHessianMatchesLimitedMemoryInFewerIterations) {
  const Problem pb = examples::cart_pole_swing_up(20);
  SolverOptions exact = quiet();
  exact.hessian = HessianApproximation::Exact;
  const Solution a = solve(pb, exact);
  const Solution b = solve(pb, quiet());
  ASSERT_TRUE(a.summary.converged()) << a.summary.brief();
  ASSERT_TRUE(b.summary.converged()) << b.summary.brief();
  EXPECT_NEAR(a.objective, b.objective, 1e-6 * b.objective);
  EXPECT_LT(a.summary.iterations, b.summary.iterations);
  // Functions without second derivatives are named in the refusal (the
  // double integrator's dynamics have them, its test energy() integrand not).
  try {
    solve(min_energy(), exact);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stage 0 'move' lagrange was built without SecondOrder"), std::string::npos)
        << e.what();
  }
}

TEST(OcpSolver, ScalingDoesNotChangeTheOptimum) {
  Problem pb = min_energy();
  pb.state_scale = {10, 5};
  pb.control_scale = {20};
  pb.objective_scale = 7;
  const Solution sol = solve(pb, quiet());
  ASSERT_TRUE(sol.summary.converged()) << sol.summary.brief();
  EXPECT_NEAR(sol.objective, 12.0, 1e-6);
  SolverOptions o = quiet();
  o.use_scaling = false;
  const Solution raw = solve(pb, o);
  ASSERT_TRUE(raw.summary.converged());
  EXPECT_NEAR(raw.objective, 12.0, 1e-6);
}

TEST(OcpSolver, ConstraintScalingDoesNotChangeTheOptimum) {
  // An active path constraint v <= 1.2 (the free optimum peaks at 1.5 m/s).
  Problem pb = min_energy();
  pb.stages[0].path.push_back(
      {"speed_limit",
       NodeFunction(1, [](const auto&, const auto* x, const auto*, const auto*, auto* g) { g[0] = x[1]; }),
       {-kInf},
       {1.2}});
  const Solution plain = solve(pb, quiet());
  pb.stages[0].path[0].scale = {1e-3};  // IPOPT sees 1000 · v
  Transcription tr(pb, IntegratorOptions{});
  std::vector<double> zf, gf;
  tr.scaling(zf, gf);
  EXPECT_EQ(gf.back(), 1e3);
  const Solution scaled = solve(pb, quiet());
  ASSERT_TRUE(plain.summary.converged()) << plain.summary.brief();
  ASSERT_TRUE(scaled.summary.converged()) << scaled.summary.brief();
  EXPECT_GT(plain.objective, 12.5);  // the limit is active
  EXPECT_NEAR(scaled.objective, plain.objective, 1e-6 * plain.objective);
  pb.stages[0].path[0].scale = {0.0};
  EXPECT_THROW(solve(pb, quiet()), InputError);
}

TEST(OcpSolver, InterpolatesSamples) {
  const std::vector<double> t = {0, 1, 3};
  const std::vector<std::vector<double>> v = {{0, 10}, {1, NAN}, {3, 40}};
  EXPECT_EQ(interpolate_samples(t, v, -1)[0], 0);
  EXPECT_DOUBLE_EQ(interpolate_samples(t, v, 0.25)[0], 0.25);
  EXPECT_DOUBLE_EQ(interpolate_samples(t, v, 2)[0], 2);
  EXPECT_TRUE(std::isnan(interpolate_samples(t, v, 2)[1]));
  EXPECT_EQ(interpolate_samples(t, v, 5)[1], 40);
}

TEST(OcpSolver, InitialGuessFromMeasuredSamples) {
  // Only positions "measured" (velocities NaN); zero iterations return the guess.
  Problem pb = double_integrator(10, 1.0);
  pb.stages[0].lagrange = energy(1.0);
  InitialGuess g;
  g.state = {0, 0.5};
  for (int i = 0; i <= 4; ++i) {
    g.sample_time.push_back(0.25 * i);
    g.sample_states.push_back({std::pow(0.25 * i, 2), NAN});
  }
  SolverOptions o = quiet();
  o.max_iterations = 0;
  const Solution sol = solve(pb, o, g);
  EXPECT_EQ(sol.summary.status, Status::MaxIterations);
  const StageResult& r = sol.stages[0];
  for (size_t k = 0; k < r.time.size(); ++k) {
    const double t = r.time[k], i = std::floor(t / 0.25 + 1e-12), t0 = 0.25 * i, t1 = std::min(1.0, t0 + 0.25);
    const double lin = t1 > t0 ? t0 * t0 + (t - t0) * (t1 * t1 - t0 * t0) / (t1 - t0) : t0 * t0;
    EXPECT_NEAR(r.states[k][0], lin, 1e-12) << "t = " << t;
    EXPECT_EQ(r.states[k][1], 0.5);
  }
  InitialGuess bad = g;
  bad.sample_time[2] = bad.sample_time[1];
  EXPECT_THROW(solve(pb, o, bad), InputError);
}

TEST(OcpSolver, OneProgressLinePerIterationAndNothingPrinted) {
  SolverOptions o;
  std::vector<std::string> lines;
  o.progress = [&](const std::string& line) { lines.push_back(line); };
  ::testing::internal::CaptureStderr();
  const Solution sol = solve(min_energy(), o);
  ::testing::internal::CaptureStdout();
  SolverOptions silent;
  solve(min_energy(), silent);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  // header + iterations 0..n + where the time went
  EXPECT_EQ(static_cast<int>(lines.size()), sol.summary.iterations + 3);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.front().find("inf_pr"), std::string::npos) << lines.front();
  EXPECT_EQ(lines.back(), "ocp: time: " + sol.summary.time_breakdown());
  for (const auto& l : lines) EXPECT_EQ(l.rfind("ocp: ", 0), 0u) << l;
  EXPECT_EQ(err, "") << "the solver reports through SolverOptions::progress, never on stderr";
  EXPECT_EQ(out, "");
}

TEST(OcpSolver, ResultsCsvAndJson) {
  Problem pb = examples::cart_pole_swing_up(10);
  pb.stages[0].outputs = NodeFunction(1, [](const auto&, const auto* x, const auto*, const auto*, auto* y) {
    using std::cos;
    y[0] = -0.5 * cos(x[1]);
  });
  pb.stages[0].output_names = {"pole_tip_height"};
  pb.parameter_names = {};
  const Solution sol = solve(pb, quiet());
  ASSERT_TRUE(sol.summary.converged());
  const std::string dir = BODYTWIN_TEST_TMP;
  write_results_csv(pb, sol, dir + "/ocp_cartpole.csv");
  write_results_json(pb, sol, dir + "/ocp_cartpole.json");
  std::istringstream csv(read_file(dir + "/ocp_cartpole.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "stage,time,cart_position,pole_angle,cart_velocity,pole_angular_velocity,force,pole_tip_height");
  int rows = 0;
  std::string last;
  while (std::getline(csv, line)) ++rows, last = line;
  EXPECT_EQ(rows, 11);
  EXPECT_EQ(last.rfind("swing_up,2,1,3.14159265", 0), 0u) << last;
  EXPECT_NE(last.find(",0.5"), std::string::npos) << last;  // tip up at the end
  const auto j = nlohmann::json::parse(read_file(dir + "/ocp_cartpole.json"));
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["ipopt_status"], "Solve_Succeeded");
  EXPECT_NEAR(j["objective"].get<double>(), sol.objective, 1e-9);
  EXPECT_EQ(j["stages"][0]["name"], "swing_up");
  EXPECT_EQ(j["iterations"], sol.summary.iterations);
}

TEST(OcpSolver, InvalidInputIsRejectedWithNames) {
  Problem pb = min_energy();
  pb.stages[0].dynamics =
      NodeFunction(3, [](const auto&, const auto* x, const auto*, const auto*, auto* o) { o[0] = o[1] = o[2] = x[0]; });
  try {
    solve(pb, quiet());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stage 0 'move' dynamics has dimension 3, expected 2"), std::string::npos)
        << e.what();
  }
  Problem bad_node = min_energy();
  bad_node.fix_state(0, 21, {0, 0});
  EXPECT_THROW(solve(bad_node, quiet()), InputError);
  SolverOptions o = quiet();
  o.integrator.substeps = 0;
  EXPECT_NE(o.validate().find("substeps"), std::string::npos);
  EXPECT_THROW(solve(min_energy(), o), InputError);
}

}  // namespace
}  // namespace bodytwin::ocp
