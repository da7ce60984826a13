// Constrained forward dynamics and impacts on the 39-DoF template.
#include <gtest/gtest.h>

#include "model/constrained_dynamics.hpp"
#include "model/fullbody_template.hpp"
#include "model/impact.hpp"
#include "model/rnea.hpp"
#include "tests/model/dynamics_test_util.hpp"

namespace bodytwin {
namespace {

const std::vector<Eigen::Vector3d> kXYZ = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                           Eigen::Vector3d::UnitZ()};

/// Heel and toe contact points of both feet held in x, y, z at their current place.
std::vector<Constraint> feet_fixed(const Model& m, Data& d, const Eigen::VectorXd& q) {
  forward_kinematics(m, d, q);
  std::vector<Constraint> set;
  for (const char* name : {"LHEEL_CONTACT", "LTOE_CONTACT", "RHEEL_CONTACT", "RTOE_CONTACT"}) {
    const auto& mk = m.markers[m.marker_index(name)];
    set.push_back(point_constraint<double>(name, mk.body, mk.position, point_position(d, mk.body, mk.position), kXYZ));
  }
  return set;
}

/// Hands holding a box: right hand frame fixed to the left hand's in all 6 directions.
Constraint hands_on_box(const Model& m, Data& d, const Eigen::VectorXd& q) {
  forward_kinematics(m, d, q);
  Constraint c;
  c.name = "box";
  c.body_a = m.segments[m.segment_index("hand_l")].body;
  c.body_b = m.segments[m.segment_index("hand_r")].body;
  // Frame B placed where frame A is, so the constraint starts satisfied.
  c.frame_a = Transform<double>::translation(Eigen::Vector3d(0, 0, -0.08));
  const Transform<double> Xa = c.frame_a * d.X_0[c.body_a];
  c.frame_b = Xa * d.X_0[c.body_b].inverse();
  for (int k = 0; k < 6; ++k) c.axes.push_back(Vec6<double>::Unit(k));
  return c;
}

/// Velocity residual G(q) q̇ of a constraint set.
Eigen::VectorXd velocity_residual(const Model& m, Data& d, ConstraintData& cd, const std::vector<Constraint>& set,
                                  const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  nonlinear_effects(m, d, q, qd);
  constraint_rows_eval(m, d, set, cd.G, cd.velocity, cd.position, cd.bias);
  return cd.velocity;
}

TEST(ConstrainedDynamics, ConstraintAccelerationsAreZero) {
  const Model m = fullbody_template();
  Data d(m);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = test::random_q(m, rng), tau = test::random_vector(39, rng, 20);
    std::vector<Constraint> set = feet_fixed(m, d, q);
    set.push_back(hands_on_box(m, d, q));
    ConstraintData cd(m, set);
    // Velocities that satisfy the constraints (G q̇ = 0): with redundant rows,
    // any other q̇ makes the acceleration rows contradict each other.
    velocity_residual(m, d, cd, set, q, Eigen::VectorXd::Zero(39));
    const Eigen::MatrixXd G = cd.G;
    Eigen::VectorXd qd = test::random_vector(39, rng);
    qd -= G.completeOrthogonalDecomposition().solve(G * qd);
    ASSERT_LT((G * qd).norm(), 1e-12);
    const auto summary = constrained_forward_dynamics(m, d, cd, set, q, qd, tau);
    EXPECT_EQ(summary.rows, 18);
    EXPECT_EQ(summary.rank, 16);  // each foot: the heel–toe distance is fixed twice
    EXPECT_TRUE(summary.consistent);
    const Eigen::VectorXd qdd = d.qdd;
    // Independent check 1: world accelerations of the contact points from
    // kinematics.hpp (body-frame code) vanish.
    forward_kinematics(m, d, q, qd, qdd);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d a = point_acceleration(d, set[k].body_b, set[k].frame_b.r);
      EXPECT_LT(a.norm(), 1e-8) << set[k].name;
    }
    // Independent check 2: d/dt (G q̇) along the motion by central differences.
    const double h = 1e-6;
    const Eigen::VectorXd rp = velocity_residual(m, d, cd, set, q + h * qd, qd + h * qdd);
    const Eigen::VectorXd rm = velocity_residual(m, d, cd, set, q - h * qd, qd - h * qdd);
    EXPECT_LT(((rp - rm) / (2 * h)).cwiseAbs().maxCoeff(), 1e-5);
    // Equations of motion: M q̈ + h = τ + G^T λ.
    velocity_residual(m, d, cd, set, q, qd);
    const Eigen::VectorXd lhs = rnea(m, d, q, qd, qdd);
    EXPECT_LT(test::relative_error(lhs, tau + cd.G.transpose() * cd.lambda), 1e-9);
  }
}

TEST(ConstrainedDynamics, ContradictoryRedundantRowsAreReported) {
  // A spinning foot with both of its points held: the redundant row along the
  // heel–toe line asks for zero relative acceleration while the rigid foot
  // has a centripetal one.
  const Model m = fullbody_template();
  Data d(m);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(39);
  std::vector<Constraint> set = feet_fixed(m, d, q);
  set.resize(2);
  ConstraintData cd(m, set);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(39);
  qd[m.dof_index("ankle_flexion_l")] = 3.0;
  const auto summary = constrained_forward_dynamics(m, d, cd, set, q, qd, Eigen::VectorXd::Zero(39));
  EXPECT_EQ(summary.rank, 5);
  EXPECT_FALSE(summary.consistent);
  EXPECT_GT(summary.residual, 1e-3);
}

TEST(ConstrainedDynamics, StaticStandingGroundForcesCarryTheBodyWeight) {
  const Model m = fullbody_template();
  Data d(m);
  std::mt19937 rng(22);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(39);
  q.tail(33) = 0.2 * test::random_vector(33, rng);  // any posture; the feet are fixed where they are
  const std::vector<Constraint> set = feet_fixed(m, d, q);
  ConstraintData cd(m, set);
  // Joint torques that hold the posture: the root rows of g(q) = G^T λ give λ
  // (least squares), the joint rows then give τ; the root is unactuated.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(39);
  const Eigen::VectorXd g = nonlinear_effects(m, d, q, zero);
  constraint_rows_eval(m, d, set, cd.G, cd.velocity, cd.position, cd.bias);
  const Eigen::MatrixXd Gt = cd.G.transpose();
  const Eigen::VectorXd lam = Gt.topRows(6).completeOrthogonalDecomposition().solve(g.head(6));
  Eigen::VectorXd tau = g - Gt * lam;
  tau.head(6).setZero();
  const auto summary = constrained_forward_dynamics(m, d, cd, set, q, zero, tau);
  EXPECT_EQ(summary.rank, 10);
  EXPECT_LT(d.qdd.norm(), 1e-9) << "the body does not stay still";
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) total += cd.lambda.segment<3>(3 * k);
  const double weight = m.total_mass() * 9.81;
  EXPECT_NEAR(total.z(), weight, 1e-9 * weight);
  EXPECT_NEAR(total.x(), 0.0, 1e-9 * weight);
  EXPECT_NEAR(total.y(), 0.0, 1e-9 * weight);
}

TEST(ConstrainedDynamics, BaumgarteStabilisationRemovesAnInitialError) {
  // A planar three-link chain whose tip is held in x and z 1 cm away from
  // where it starts: a one-DoF closed loop swinging under gravity.
  Model m;
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const auto link =
      SpatialInertia<double>::from_com(1.0, Eigen::Vector3d(0, 0, -0.25), 0.02 * Eigen::Matrix3d::Identity());
  int b = -1;
  for (int k = 0; k < 3; ++k)
    b = m.add_body(b, Transform<double>::translation(Eigen::Vector3d(0, 0, k ? -0.5 : 0.0)), JointType::Revolute, y,
                   link, "link" + std::to_string(k), "j" + std::to_string(k));
  Data d(m);
  Eigen::VectorXd q(3), qd = Eigen::VectorXd::Zero(3);
  q << 0.4, -0.9, 0.7;
  forward_kinematics(m, d, q);
  const Eigen::Vector3d tip(0, 0, -0.5);
  std::vector<Constraint> set = {point_constraint<double>("tip", b, tip,
                                                          point_position(d, b, tip) + Eigen::Vector3d(0, 0, 0.01),
                                                          {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()})};
  ConstraintData cd(m, set);
  ConstrainedDynamicsOptions opt;
  opt.baumgarte_velocity_gain = 2 * 20.0;
  opt.baumgarte_position_gain = 20.0 * 20.0;
  ASSERT_EQ(opt.validate(), "");
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(3);
  const double h = 1e-4;
  for (int step = 0; step < 5000; ++step) {  // semi-implicit Euler, 0.5 s
    constrained_forward_dynamics(m, d, cd, set, q, qd, tau, opt);
    qd += h * d.qdd;
    q += h * qd;
  }
  velocity_residual(m, d, cd, set, q, qd);
  EXPECT_LT(cd.position.cwiseAbs().maxCoeff(), 1e-4) << "error left after 0.5 s (started at 1e-2)";
  EXPECT_GT(qd.norm(), 0.1) << "the loop did not swing";
  // Without stabilisation the error stays.
  opt.baumgarte_velocity_gain = opt.baumgarte_position_gain = 0;
  set[0].frame_a.r.z() += 0.01;
  for (int step = 0; step < 1000; ++step) {
    constrained_forward_dynamics(m, d, cd, set, q, qd, tau, opt);
    qd += h * d.qdd;
    q += h * qd;
  }
  EXPECT_GT(cd.position.cwiseAbs().maxCoeff(), 5e-3);
  opt.baumgarte_position_gain = -1;
  EXPECT_NE(opt.validate(), "");
  EXPECT_THROW(constrained_forward_dynamics(m, d, cd, set, q, qd, tau, opt), InputError);
}

TEST(Impact, HeelStrikeStopsTheFootAndLosesEnergy) {
  const Model m = fullbody_template();
  Data d(m);
  std::mt19937 rng(23);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = test::random_q(m, rng), qd = test::random_vector(39, rng);
    std::vector<Constraint> set = feet_fixed(m, d, q);
    set.resize(2);  // left heel and toe strike
    ConstraintData cd(m, set);
    Eigen::VectorXd qd_plus(39);
    const auto summary = impact(m, d, cd, set, q, qd, qd_plus);
    EXPECT_EQ(summary.rank, 5);
    EXPECT_LT(summary.residual, 1e-9);
    forward_kinematics(m, d, q, qd_plus);
    for (int k = 0; k < 2; ++k) EXPECT_LT(point_velocity(d, set[k].body_b, set[k].frame_b.r).norm(), 1e-9);
    const Eigen::MatrixXd M = crba(m, d, q);
    EXPECT_LT(qd_plus.dot(M * qd_plus), qd.dot(M * qd));
    // Impulse–momentum: M (q̇⁺ − q̇⁻) = G^T Λ.
    velocity_residual(m, d, cd, set, q, qd);
    EXPECT_LT(test::relative_error(M * (qd_plus - qd), cd.G.transpose() * cd.lambda), 1e-9);
    // A perfectly elastic impact keeps the kinetic energy.
    impact(m, d, cd, set, q, qd, qd_plus, 1.0);
    const Eigen::MatrixXd M2 = crba(m, d, q);
    EXPECT_NEAR(qd_plus.dot(M2 * qd_plus), qd.dot(M2 * qd), 1e-9 * qd.dot(M2 * qd));
  }
}

}  // namespace
}  // namespace bodytwin
