// Passive simulations of the floating 39-DoF template: energy conservation
// and free fall.
#include <gtest/gtest.h>

#include "model/aba.hpp"
#include "model/crba.hpp"
#include "model/fullbody_template.hpp"
#include "tests/model/dynamics_test_util.hpp"

namespace bodytwin {
namespace {

/// Kinetic + potential energy [J]: ½ q̇^T M q̇ − m g·c.
double energy(const Model& m, Data& d, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const Eigen::MatrixXd& M = crba(m, d, q);
  const double kinetic = 0.5 * qd.dot(M * qd);
  const Eigen::Vector3d c = center_of_mass(m, d);
  return kinetic - m.total_mass() * m.gravity.dot(c);
}

TEST(DynamicsSimulation, PassiveEnergyDriftBelowOnePpm) {
  const Model model = fullbody_template();
  Data data(model);
  std::mt19937 rng(11);
  Eigen::VectorXd q = test::random_q(model, rng), qd = test::random_vector(39, rng, 0.5);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(39);
  const double e0 = energy(model, data, q, qd);
  ASSERT_GT(std::abs(e0), 100.0);
  const double h = 1e-4;
  auto f = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return aba(model, data, x, v, tau);
  };
  double worst = 0;
  for (int step = 0; step < 20000; ++step) {  // 2 s of classical RK4
    const Eigen::VectorXd k1q = qd, k1v = f(q, qd);
    const Eigen::VectorXd k2q = qd + 0.5 * h * k1v, k2v = f(q + 0.5 * h * k1q, k2q);
    const Eigen::VectorXd k3q = qd + 0.5 * h * k2v, k3v = f(q + 0.5 * h * k2q, k3q);
    const Eigen::VectorXd k4q = qd + h * k3v, k4v = f(q + h * k3q, k4q);
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (step % 1000 == 999) worst = std::max(worst, std::abs(energy(model, data, q, qd) - e0) / std::abs(e0));
  }
  EXPECT_LT(worst, 1e-6);
  // The motion was not trivial: joints moved and the body fell.
  EXPECT_GT(qd.norm(), 1.0);
}

TEST(DynamicsSimulation, FreeFallAcceleratesEveryBodyWithGravity) {
  const Model model = fullbody_template();
  Data data(model);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = test::random_q(model, rng);
    const Eigen::VectorXd qdd = aba(model, data, q, Eigen::VectorXd::Zero(39), Eigen::VectorXd::Zero(39));
    EXPECT_NEAR(qdd[0], 0.0, 1e-10);
    EXPECT_NEAR(qdd[1], 0.0, 1e-10);
    EXPECT_NEAR(qdd[2], -9.81, 1e-10);
    EXPECT_LT(qdd.tail(36).norm(), 1e-10) << "joints accelerate in free fall at rest";
  }
}

TEST(DynamicsSimulation, CentreOfMassFollowsAParabolaWhileTheBodyTumbles) {
  // With joint and root velocities, the centre of mass still moves on
  // c(t) = c0 + ċ0 t + ½ g t²; ċ0 from the centre-of-mass Jacobian.
  const Model model = fullbody_template();
  Data data(model);
  std::mt19937 rng(13);
  Eigen::VectorXd q = test::random_q(model, rng), qd = test::random_vector(39, rng, 0.5);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(39);
  forward_kinematics(model, data, q);
  Eigen::MatrixXd Jc;
  center_of_mass_jacobian(model, data, Jc);
  const Eigen::Vector3d c0 = data.com, cd0 = Jc * qd;
  const double h = 1e-3;
  for (int step = 0; step < 500; ++step) {
    const Eigen::VectorXd k1q = qd, k1v = aba(model, data, q, qd, tau);
    const Eigen::VectorXd k2q = qd + 0.5 * h * k1v,
                          k2v = aba(model, data, Eigen::VectorXd(q + 0.5 * h * k1q), k2q, tau);
    const Eigen::VectorXd k3q = qd + 0.5 * h * k2v,
                          k3v = aba(model, data, Eigen::VectorXd(q + 0.5 * h * k2q), k3q, tau);
    const Eigen::VectorXd k4q = qd + h * k3v, k4v = aba(model, data, Eigen::VectorXd(q + h * k3q), k4q, tau);
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  const double t = 0.5;
  forward_kinematics(model, data, q);
  const Eigen::Vector3d c = center_of_mass(model, data);
  EXPECT_LT((c - (c0 + cd0 * t + 0.5 * t * t * model.gravity)).norm(), 1e-8);
}

}  // namespace
}  // namespace bodytwin
