// Identities between RNEA, CRBA, nonlinear effects and ABA on the 39-DoF template.
#include <gtest/gtest.h>

#include "model/aba.hpp"
#include "model/crba.hpp"
#include "model/fullbody_template.hpp"
#include "model/nle.hpp"
#include "model/rnea.hpp"
#include "tests/model/dynamics_test_util.hpp"

namespace bodytwin {
namespace {

using test::random_q;
using test::random_vector;
using test::relative_error;

class DynamicsTest : public ::testing::Test {
 protected:
  Model model = fullbody_template();
  Data data{model};
  std::mt19937 rng{42};
};

TEST_F(DynamicsTest, AbaInvertsRnea) {
  ASSERT_EQ(model.nv(), 39);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(model, rng), qd = random_vector(39, rng), qdd = random_vector(39, rng);
    const Eigen::VectorXd tau = rnea(model, data, q, qd, qdd);
    const Eigen::VectorXd qdd2 = aba(model, data, q, qd, tau);
    EXPECT_LT(relative_error(qdd2, qdd), 1e-10) << "trial " << trial;
  }
}

TEST_F(DynamicsTest, CrbaTimesQddPlusNleIsRnea) {
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(model, rng), qd = random_vector(39, rng), qdd = random_vector(39, rng);
    const Eigen::VectorXd tau = rnea(model, data, q, qd, qdd);
    const Eigen::MatrixXd M = crba(model, data, q);
    const Eigen::VectorXd h = nonlinear_effects(model, data, q, qd);
    EXPECT_LT(relative_error(M * qdd + h, tau), 1e-10) << "trial " << trial;
  }
}

TEST_F(DynamicsTest, MassMatrixIsSymmetricPositiveDefinite) {
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd M = crba(model, data, random_q(model, rng));
    EXPECT_LT((M - M.transpose()).norm(), 1e-14 * M.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "trial " << trial;
    // The root translation block is the total mass times the identity.
    EXPECT_NEAR(M(0, 0), model.total_mass(), 1e-12 * model.total_mass());
    EXPECT_NEAR(M(2, 2), model.total_mass(), 1e-12 * model.total_mass());
    EXPECT_NEAR(M(0, 1), 0.0, 1e-12);
  }
}

TEST_F(DynamicsTest, MassMatrixIsTheSameForAnyBodyNumbering) {
  // CRBA fills rows over contiguous subtrees when the numbering is depth
  // first (the template) and walks parent chains otherwise; both must give
  // M e_k = RNEA(q, 0, e_k) − RNEA(q, 0, 0).
  EXPECT_FALSE(data.subtree_end.empty());
  Model tree;
  const auto body = [](double m, double x) {
    return SpatialInertia<double>::from_com(m, Eigen::Vector3d(x, 0.1, 0.05),
                                            Eigen::Matrix3d(Eigen::Vector3d(0.02, 0.03, 0.04).asDiagonal()));
  };
  const auto at = [](double x, double z) { return Transform<double>::translation(Eigen::Vector3d(x, 0, z)); };
  // Bodies 1 and 2 are siblings; 3 is 1's child, so 1's subtree {1, 3} is not contiguous.
  tree.add_body(-1, at(0, 0), JointType::Revolute, Eigen::Vector3d::UnitY(), body(5, 0.2), "b0", "q0");
  tree.add_body(0, at(0.4, 0), JointType::Revolute, Eigen::Vector3d::UnitX(), body(3, 0.1), "b1", "q1");
  tree.add_body(0, at(0, 0.3), JointType::Revolute, Eigen::Vector3d(0.6, 0, 0.8), body(2, 0.3), "b2", "q2");
  tree.add_body(1, at(0.2, 0.1), JointType::Prismatic, Eigen::Vector3d::UnitZ(), body(1, 0.05), "b3", "q3");
  tree.add_body(3, at(0.1, 0), JointType::Revolute, Eigen::Vector3d::UnitZ(), body(0.5, 0.1), "b4", "q4");
  Data d(tree);
  ASSERT_TRUE(d.subtree_end.empty());
  const Eigen::VectorXd q = random_vector(5, rng), zero = Eigen::VectorXd::Zero(5);
  const Eigen::MatrixXd M = crba(tree, d, q);
  const Eigen::VectorXd g = rnea(tree, d, q, zero, zero);
  for (int k = 0; k < 5; ++k) {
    const Eigen::VectorXd Mk = rnea(tree, d, q, zero, Eigen::VectorXd::Unit(5, k)) - g;
    EXPECT_LT((M.col(k) - Mk).norm(), 1e-12 * M.norm()) << "column " << k;
  }
}

TEST_F(DynamicsTest, ExternalForcesEnterAsJacobianTranspose) {
  // τ(f_ext) = τ(0) − J^T f for a force at a point of the right foot.
  const Eigen::VectorXd q = random_q(model, rng), qd = random_vector(39, rng), qdd = random_vector(39, rng);
  const int foot = model.segments[model.segment_index("foot_r")].body;
  forward_kinematics(model, data, q);
  const Eigen::Vector3d p_local(0.1, 0.02, -0.05);
  const Eigen::Vector3d p = point_position(data, foot, p_local), force(30, -20, 700);
  std::vector<Vec6<double>> f_ext(model.nv(), Vec6<double>::Zero());
  f_ext[foot] = spatial_force_at<double>(p, force);
  Eigen::MatrixXd J;
  point_jacobian(model, data, foot, p_local, J);
  const Eigen::VectorXd tau0 = rnea(model, data, q, qd, qdd);
  const Eigen::VectorXd tau1 = rnea(model, data, q, qd, qdd, f_ext);
  EXPECT_LT(relative_error(tau1, tau0 - J.transpose() * force), 1e-10);
  // ABA with the same forces returns the same accelerations.
  EXPECT_LT(relative_error(aba(model, data, q, qd, tau1, f_ext), qdd), 1e-10);
}

TEST_F(DynamicsTest, GravityTorquesOfTheRootAreTheWeight) {
  const Eigen::VectorXd q = random_q(model, rng);
  const Eigen::VectorXd g = gravity_torques(model, data, q);
  EXPECT_NEAR(g[2], model.total_mass() * 9.81, 1e-9);  // root_tz carries the weight
  EXPECT_NEAR(g[0], 0.0, 1e-9);
  EXPECT_NEAR(g[1], 0.0, 1e-9);
}

TEST_F(DynamicsTest, WrongSizesAreInputErrors) {
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(39), bad = Eigen::VectorXd::Zero(38);
  EXPECT_THROW(rnea(model, data, q, q, bad), InputError);
  EXPECT_THROW(aba(model, data, q, bad, q), InputError);
  EXPECT_THROW(crba(model, data, bad), InputError);
  std::vector<Vec6<double>> f_ext(3, Vec6<double>::Zero());
  EXPECT_THROW(rnea(model, data, q, q, q, f_ext), InputError);
}

}  // namespace
}  // namespace bodytwin
