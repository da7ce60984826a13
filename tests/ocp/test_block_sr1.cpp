// The block SR1 Hessian (ocp/block_sr1.hpp): the update's algebra, the
// convexification, and solves of problems with known optima.
#include "ocp/block_sr1.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "ocp/examples.hpp"
#include "ocp/solver.hpp"

namespace bodytwin::ocp {
namespace {

// SR1's hereditary property (Fiacco & McCormick; Nocedal & Wright 2006,
// Theorem 6.1): on a quadratic with Hessian A, n linearly independent steps
// (and no skipped update) give B = A exactly — here an indefinite A, which
// BFGS could not represent.
TEST(BlockSr1, RecoversAnIndefiniteQuadraticsHessianInNSteps) {
  const int n = 6;
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = N(rng);
  A = (A + A.transpose()).eval();
  ASSERT_LT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().minCoeff(), 0.0);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd s(n);
    for (int i = 0; i < n; ++i) s[i] = N(rng);
    ASSERT_TRUE(BlockSr1::update_block(B, s, A * s)) << k;
    EXPECT_LE((B * s - A * s).norm(), 1e-10 * (A * s).norm()) << "secant condition, step " << k;
  }
  EXPECT_LE((B - A).norm(), 1e-8 * A.norm());
  // A step along which B already agrees is skipped, not divided by zero.
  EXPECT_FALSE(BlockSr1::update_block(B, Eigen::VectorXd::Unit(n, 0), A.col(0)));
}

TEST(BlockSr1, PositivePartDropsOnlyTheNegativeCurvature) {
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3);
  Q = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixXd B = Q * Eigen::Vector3d(2.0, -1.0, 0.5).asDiagonal() * Q.transpose();
  const Eigen::MatrixXd P = BlockSr1::positive_part(B);
  const Eigen::MatrixXd expected = Q * Eigen::Vector3d(2.0, 0.0, 0.5).asDiagonal() * Q.transpose();
  EXPECT_LE((P - expected).norm(), 1e-12);
  const Eigen::MatrixXd pd = Q * Eigen::Vector3d(2.0, 1.0, 0.5).asDiagonal() * Q.transpose();
  EXPECT_LE((BlockSr1::positive_part(pd) - pd).norm(), 1e-12);
}

SolverOptions block_sr1() {
  SolverOptions o;
  o.hessian = HessianApproximation::BlockSr1;
  return o;
}

// Linear dynamics and a quadratic objective: the blocks become the exact
// Hessian after a few steps, so IPOPT needs far fewer iterations than with
// L-BFGS (14) — 3 measured, 6 allowed for IPOPT's barrier updates. J* = 12.
TEST(BlockSr1, SolvesTheDoubleIntegratorInAFewIterations) {
  const Solution sol = solve(examples::min_energy_double_integrator(20), block_sr1());
  ASSERT_TRUE(sol.summary.converged()) << sol.summary.message;
  EXPECT_NEAR(sol.objective, 12.0, 1e-5);
  EXPECT_LE(sol.summary.iterations, 6);
  EXPECT_EQ(sol.summary.hessian, "block-sr1");
  EXPECT_EQ(sol.summary.hessian_evaluations, sol.summary.iterations);
}

// A state constraint (active on an arc) and a parameter: Bryson-Denham,
// J* = 4, and the spring pendulum, whose optimal stiffness makes J = 0.
TEST(BlockSr1, SolvesStateConstrainedAndParameterProblems) {
  const Solution bd = solve(examples::bryson_denham(90), block_sr1());
  ASSERT_TRUE(bd.summary.converged()) << bd.summary.message;
  EXPECT_NEAR(bd.objective, 4.0, 2e-3);  // the 90-interval grid's own optimum is within 0.05 % of 4
  InitialGuess g;
  const Problem pendulum = examples::spring_pendulum(40, &g);
  const Solution ps = solve(pendulum, block_sr1(), g);
  ASSERT_TRUE(ps.summary.converged()) << ps.summary.message;
  EXPECT_LT(ps.objective, 1e-10);
}

// Where the time went adds up to the wall time, and every part was counted.
TEST(BlockSr1, SummaryBreaksTheWallTimeDown) {
  const Solution sol = solve(examples::min_energy_double_integrator(20), block_sr1());
  const Summary& s = sol.summary;
  EXPECT_NEAR(s.values_time + s.sensitivities_time + s.hessian_time + s.ipopt_time, s.wall_time, 1e-9);
  EXPECT_GT(s.value_evaluations, 0);
  EXPECT_GT(s.sensitivity_evaluations, 0);
  EXPECT_NE(s.time_breakdown().find("IPOPT+MUMPS"), std::string::npos);
}

}  // namespace
}  // namespace bodytwin::ocp
