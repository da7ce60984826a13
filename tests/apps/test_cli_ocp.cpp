// Black-box tests of `bodytwin ocp example`: the solver run from the command
// line on the worked examples, with its files, status and errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/cli_run.hpp"

namespace bodytwin {
namespace {

using testing::run_bodytwin;
using testing::scratch_dir;
using testing::slurp;

TEST(CliOcp, DoubleIntegratorWritesResultsAndTheAnalyticOptimum) {
  const std::string dir = scratch_dir("ocp_double_integrator");
  const auto r = run_bodytwin("ocp example double-integrator -o '" + dir + "' --intervals 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("status: optimal (IPOPT Solve_Succeeded)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("iterations: "), std::string::npos);
  EXPECT_NE(r.err.find("ocp: iter"), std::string::npos);  // progress lines on stderr
  const auto j = nlohmann::json::parse(slurp(dir + "/results.json"));
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["ipopt_status"], "Solve_Succeeded");
  EXPECT_GT(j["iterations"].get<int>(), 0);
  EXPECT_NEAR(j["objective"].get<double>(), 12.0, 1e-6);  // u = 6 - 12 t
  // CSV: header then the 11 nodes; the middle node (t = 0.5) has x = 0.5, u = 0.
  std::istringstream csv(slurp(dir + "/results.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "stage,time,position,velocity,acceleration");
  int rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty()) continue;
    if (rows++ != 5) continue;
    std::istringstream fields(line);
    std::string stage, t, x, v, u;
    std::getline(fields, stage, ',');
    std::getline(fields, t, ',');
    std::getline(fields, x, ',');
    std::getline(fields, v, ',');
    std::getline(fields, u, ',');
    EXPECT_NEAR(std::stod(t), 0.5, 1e-12);
    EXPECT_NEAR(std::stod(x), 0.5, 1e-7);
    EXPECT_NEAR(std::stod(u), 0.0, 1e-5);
  }
  EXPECT_EQ(rows, 11);
  const std::string svg = slurp(dir + "/results.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("acceleration"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

TEST(CliOcp, PendulumSpringWithExactHessianFindsTheStiffness) {
  const std::string dir = scratch_dir("ocp_pendulum_spring");
  const auto r = run_bodytwin("ocp example pendulum-spring -o '" + dir + "' --intervals 20 --hessian exact --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // --quiet: no progress
  const auto j = nlohmann::json::parse(slurp(dir + "/results.json"));
  EXPECT_EQ(j["status"], "optimal");
  const double k_star = 0.5 * 4 * M_PI * M_PI;  // I ω² with I = 0.5, ω = 2π
  EXPECT_NEAR(j["parameters"]["stiffness"].get<double>(), k_star, 1e-4 * k_star);
  EXPECT_NE(r.out.find("parameter stiffness: "), std::string::npos);
}

TEST(CliOcp, IterationLimitExitsNonZeroNamingTheStatus) {
  const std::string dir = scratch_dir("ocp_cartpole_limit");
  const auto r = run_bodytwin("ocp example cartpole -o '" + dir + "' --intervals 10 --max-iterations 2 --quiet");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("bodytwin: error: "), std::string::npos);
  EXPECT_NE(r.err.find("max_iterations (Maximum_Iterations_Exceeded)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("status: max_iterations"), std::string::npos) << r.out;
  // The last iterate is still written, marked as not optimal.
  const auto j = nlohmann::json::parse(slurp(dir + "/results.json"));
  EXPECT_EQ(j["status"], "max_iterations");
}

TEST(CliOcp, BadOptionsAreOneLineErrors) {
  const std::string dir = scratch_dir("ocp_bad");
  auto expect_error = [&](const std::string& args, const std::string& text) {
    const auto r = run_bodytwin("ocp example " + args + " -o '" + dir + "'");
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
  };
  expect_error("cartpole --hessian newton", "--hessian: 'newton' is not one of auto, lbfgs, exact, gauss-newton");
  expect_error("cartpole --hessian gauss-newton", "GaussNewton needs an objective made only of Stage::residual");
  expect_error("rocket", "unknown example 'rocket'; choose one of");
  expect_error("pendulum-spring --intervals 7", "intervals must be even");
  EXPECT_FALSE(std::ifstream(dir + "/results.json").good());  // nothing solved, nothing written
}

}  // namespace
}  // namespace bodytwin
