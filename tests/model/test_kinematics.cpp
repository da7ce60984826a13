// Kinematics: hand-computed chains, Jacobians against central finite
// differences, and the same results with double and with ceres::Jet.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"

using namespace bodytwin;
using Eigen::Vector3d;

namespace {

// Planar 2-link arm in the x-y plane: revolute z joints, links of length l1, l2.
Model planar_arm(double l1, double l2) {
  Model m;
  const auto I = SpatialInertia<double>::from_com(1.0, Vector3d(0.5 * l1, 0, 0), Eigen::Matrix3d::Identity() * 0.01);
  m.add_body(-1, Transform<double>::identity(), JointType::Revolute, Vector3d::UnitZ(), I, "link1", "q1");
  m.add_body(0, Transform<double>::translation(Vector3d(l1, 0, 0)), JointType::Revolute, Vector3d::UnitZ(), I, "link2",
             "q2");
  m.validate();
  return m;
}

Eigen::VectorXd random_q(const Model& m, std::mt19937& rng, double scale = 0.6) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd q(m.nv());
  for (int i = 0; i < m.nv(); ++i) q[i] = u(rng);
  return q;
}

double rel_err(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

}  // namespace

TEST(Kinematics, PlanarArmMatchesHandComputedPose) {
  const double l1 = 0.4, l2 = 0.3;
  const Model m = planar_arm(l1, l2);
  Data d(m);
  const Eigen::Vector2d q(0.7, -1.1), qd(0.3, 0.9), qdd(-0.5, 1.2);
  forward_kinematics(m, d, q, qd, qdd);
  const Vector3d tip_local(l2, 0, 0);
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c12 = std::cos(q[0] + q[1]), s12 = std::sin(q[0] + q[1]);
  const Vector3d p_expected(l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, 0);
  EXPECT_NEAR((point_position(d, 1, tip_local) - p_expected).norm(), 0, 1e-14);
  // Body 2's rotation is a rotation about z by q1 + q2.
  const Pose<double> P = body_pose(d, 1);
  EXPECT_NEAR(P.R(0, 0), c12, 1e-14);
  EXPECT_NEAR(P.R(1, 0), s12, 1e-14);
  EXPECT_NEAR((P.p - Vector3d(l1 * c1, l1 * s1, 0)).norm(), 0, 1e-14);
  // Velocity and acceleration of the tip, differentiated by hand.
  const double w1 = qd[0], w12 = qd[0] + qd[1], a1 = qdd[0], a12 = qdd[0] + qdd[1];
  const Vector3d v_expected(-l1 * s1 * w1 - l2 * s12 * w12, l1 * c1 * w1 + l2 * c12 * w12, 0);
  const Vector3d a_expected(-l1 * (c1 * w1 * w1 + s1 * a1) - l2 * (c12 * w12 * w12 + s12 * a12),
                            l1 * (-s1 * w1 * w1 + c1 * a1) + l2 * (-s12 * w12 * w12 + c12 * a12), 0);
  EXPECT_NEAR((point_velocity(d, 1, tip_local) - v_expected).norm(), 0, 1e-13);
  EXPECT_NEAR((point_acceleration(d, 1, tip_local) - a_expected).norm(), 0, 1e-13);
}

TEST(Kinematics, PrismaticThenRevoluteChain) {
  Model m;
  m.add_body(-1, Transform<double>::identity(), JointType::Prismatic, Vector3d::UnitX(), SpatialInertia<double>(),
             "slider", "x");
  // A joint frame rotated 90 deg about x: the revolute axis (local z) is world -y.
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX()).toRotationMatrix();
  m.add_body(0, Transform<double>::from_pose(Rx, Vector3d(0, 0, 1)), JointType::Revolute, Vector3d::UnitZ(),
             SpatialInertia<double>::from_com(2.0, Vector3d::Zero(), Eigen::Matrix3d::Identity()), "pendulum", "theta");
  Data d(m);
  const Eigen::Vector2d q(0.25, 0.5);
  forward_kinematics(m, d, q);
  // Point (1, 0, 0) of the pendulum: rotated by 0.5 about world -y, starting at x = 0.25, z = 1.
  const Vector3d p = point_position(d, 1, Vector3d(1, 0, 0));
  EXPECT_NEAR((p - Vector3d(0.25 + std::cos(0.5), 0, 1 + std::sin(0.5))).norm(), 0, 1e-14);
}

TEST(Kinematics, TemplateJacobiansMatchCentralDifferences) {
  const Model m = fullbody_template();
  Data d(m);
  std::mt19937 rng(42);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = random_q(m, rng);
    forward_kinematics(m, d, q);
    for (const char* seg : {"hand_r", "foot_l", "head"}) {
      const int b = m.segments[m.segment_index(seg)].body;
      const Vector3d p_local(0.03, -0.02, -0.05);
      Eigen::MatrixXd J;
      point_jacobian6(m, d, b, p_local, J);
      Eigen::MatrixXd Jfd(6, m.nv());
      const double h = 1e-6;
      Data dp(m), dm(m);
      for (int j = 0; j < m.nv(); ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        forward_kinematics(m, dp, qp);
        forward_kinematics(m, dm, qm);
        Jfd.block<3, 1>(3, j) = (point_position(dp, b, p_local) - point_position(dm, b, p_local)) / (2 * h);
        // Angular velocity from dR/dq R^T (skew-symmetric).
        const Eigen::Matrix3d W = (body_pose(dp, b).R - body_pose(dm, b).R) / (2 * h) * body_pose(d, b).R.transpose();
        Jfd.block<3, 1>(0, j) = Vector3d(W(2, 1), W(0, 2), W(1, 0));
      }
      EXPECT_LE(rel_err(J, Jfd), 1e-6) << seg;
    }
    Eigen::MatrixXd Jc, Jcfd(3, m.nv());
    center_of_mass_jacobian(m, d, Jc);
    const double h = 1e-6;
    for (int j = 0; j < m.nv(); ++j) {
      Data dp(m), dm(m);
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      forward_kinematics(m, dp, qp);
      forward_kinematics(m, dm, qm);
      Jcfd.col(j) = (center_of_mass(m, dp) - center_of_mass(m, dm)) / (2 * h);
    }
    EXPECT_LE(rel_err(Jc, Jcfd), 1e-6);
  }
}

TEST(Kinematics, VelocityAndAccelerationAgreeWithJacobian) {
  const Model m = fullbody_template();
  std::mt19937 rng(7);
  const Eigen::VectorXd q = random_q(m, rng), qd = random_q(m, rng, 1.0), qdd = random_q(m, rng, 2.0);
  Data d(m);
  forward_kinematics(m, d, q, qd, qdd);
  const int b = m.segments[m.segment_index("hand_l")].body;
  const Vector3d pl(0.01, 0.02, -0.04);
  Eigen::MatrixXd J;
  point_jacobian6(m, d, b, pl, J);
  EXPECT_LE((J.bottomRows<3>() * qd - point_velocity(d, b, pl)).norm(), 1e-12);
  // a = J q̈ + J̇ q̇: check by differentiating the velocity along q(t) = q + t q̇ + ½ t² q̈.
  const double h = 1e-5;
  Data dp(m), dm(m);
  forward_kinematics(m, dp, Eigen::VectorXd(q + h * qd + 0.5 * h * h * qdd), Eigen::VectorXd(qd + h * qdd));
  forward_kinematics(m, dm, Eigen::VectorXd(q - h * qd + 0.5 * h * h * qdd), Eigen::VectorXd(qd - h * qdd));
  const Vector3d a_fd = (point_velocity(dp, b, pl) - point_velocity(dm, b, pl)) / (2 * h);
  EXPECT_LE((a_fd - point_acceleration(d, b, pl)).norm() / std::max(1.0, a_fd.norm()), 1e-6);
}

TEST(Kinematics, JetScalarGivesSameValuesAndExactDerivatives) {
  using Jet = ceres::Jet<double, 39>;
  const Model m = fullbody_template();
  const ModelTpl<Jet> mj = m.cast<Jet>();
  DataTpl<Jet> dj(mj);
  Data d(m);
  std::mt19937 rng(3);
  const Eigen::VectorXd q = random_q(m, rng);
  VecX<Jet> qj(m.nv());
  for (int i = 0; i < m.nv(); ++i) qj[i] = Jet(q[i], i);
  forward_kinematics(mj, dj, qj);
  forward_kinematics(m, d, q);
  const int b = m.segments[m.segment_index("foot_r")].body;
  const Vector3d pl(0.1, 0.0, -0.05);
  const Vec3<Jet> pj = point_position(dj, b, Vec3<Jet>(pl.cast<Jet>()));
  const Vector3d p = point_position(d, b, pl);
  Eigen::MatrixXd J;
  point_jacobian(m, d, b, pl, J);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(pj[k].a, p[k], 1e-15);
    for (int j = 0; j < m.nv(); ++j) EXPECT_NEAR(pj[k].v[j], J(k, j), 1e-12);
  }
  const Vec3<Jet> cj = center_of_mass(mj, dj);
  Eigen::MatrixXd Jc;
  center_of_mass_jacobian(m, d, Jc);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < m.nv(); ++j) EXPECT_NEAR(cj[k].v[j], Jc(k, j), 1e-12);
}

TEST(Kinematics, SpatialTransformAlgebraIsConsistent) {
  // Composition, inverse and the 6x6 matrices agree (Featherstone eqs. 2.24-2.32).
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Transform<double> X = Transform<double>::from_pose(R, Vector3d(0.1, -0.2, 0.3));
  const Transform<double> Y = Transform<double>::from_pose(R.transpose(), Vector3d(-0.4, 0.5, 0.05));
  Vec6<double> m, f;
  m << 0.1, 0.2, -0.3, 0.4, -0.5, 0.6;
  f << -1, 2, 0.5, 3, -2, 1;
  EXPECT_LE((X.apply(m) - X.matrix() * m).norm(), 1e-14);
  EXPECT_LE((X.apply_inverse(X.apply(m)) - m).norm(), 1e-14);
  EXPECT_LE(((Y * X).matrix() - Y.matrix() * X.matrix()).norm(), 1e-14);
  EXPECT_LE((X.inverse().matrix() - X.matrix().inverse()).norm(), 1e-13);
  EXPECT_LE((X.apply_transpose_force(f) - X.matrix().transpose() * f).norm(), 1e-14);
  EXPECT_LE((X.apply_force(f) - X.matrix().inverse().transpose() * f).norm(), 1e-13);
  const auto I = SpatialInertia<double>::from_com(2.5, Vector3d(0.1, 0.2, -0.1),
                                                  Eigen::Vector3d(0.3, 0.2, 0.25).asDiagonal().toDenseMatrix());
  EXPECT_LE((I.expressed_in_parent(X).matrix() - X.matrix().transpose() * I.matrix() * X.matrix()).norm(), 1e-13);
  // v x* = -(v x)^T (eq. 2.32): build v x column by column.
  Mat6<double> crm;
  for (int k = 0; k < 6; ++k) crm.col(k) = cross_motion<double>(m, Vec6<double>::Unit(k));
  EXPECT_LE((cross_force(m, f) - (-crm.transpose() * f)).norm(), 1e-14);
}
