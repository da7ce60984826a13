// Analytical derivatives of inverse and forward dynamics against central
// finite differences and against Jet AD through the RNEA.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "model/aba_derivatives.hpp"
#include "model/fullbody_template.hpp"
#include "model/rnea_derivatives.hpp"
#include "model/urdf.hpp"
#include "tests/model/dynamics_test_util.hpp"

namespace bodytwin {
namespace {

using test::random_q;
using test::random_vector;
using test::relative_error;

/// A small tree with what the template lacks: joint axes off the coordinate
/// axes, rotated tree transforms, prismatic joints off the root and a
/// massless intermediate body.
Model general_tree(std::mt19937& rng) {
  Model m;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  const int parents[] = {-1, 0, 1, 1, 3, 4, 0, 6};
  for (int i = 0; i < 8; ++i) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(u(rng) * 3, vec().normalized()).toRotationMatrix();
    const JointType type = (i == 2 || i == 7) ? JointType::Prismatic : JointType::Revolute;
    const Eigen::Vector3d axis = i == 1 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(vec().normalized());
    const Eigen::Vector3d c = 0.2 * vec(), d = (0.5 + u(rng) * 0.2) * Eigen::Vector3d::Ones() * 0.05;
    const SpatialInertia<double> I =
        i == 4 ? SpatialInertia<double>()
               : SpatialInertia<double>::from_com(1.0 + u(rng) * 0.5, c, Eigen::Matrix3d(d.asDiagonal()));
    m.add_body(parents[i], Transform<double>::from_pose(R, 0.3 * vec()), type, axis, I, "b" + std::to_string(i),
               "j" + std::to_string(i));
  }
  return m;
}

/// Central differences of the RNEA along every coordinate of q (which = 0) or q̇ (1).
Eigen::MatrixXd rnea_fd(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                        const std::vector<Vec6<double>>& f, int which) {
  Data d(m);
  const double h = 1e-6;
  Eigen::MatrixXd J(m.nv(), m.nv());
  for (int j = 0; j < m.nv(); ++j) {
    Eigen::VectorXd qp = q, qm = q, vp = qd, vm = qd;
    (which == 0 ? qp : vp)[j] += h;
    (which == 0 ? qm : vm)[j] -= h;
    const Eigen::VectorXd up = rnea(m, d, qp, vp, qdd, f);
    J.col(j) = (up - rnea(m, d, qm, vm, qdd, f)) / (2 * h);
  }
  return J;
}

void expect_rnea_derivatives_match(const Model& m, std::mt19937& rng, bool with_forces) {
  Data d(m), dc(m);
  RneaDerivatives dd(m);
  const int n = m.nv();
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd q = random_vector(n, rng);
    if (n == 39) q = random_q(m, rng);
    const Eigen::VectorXd qd = random_vector(n, rng), qdd = random_vector(n, rng);
    std::vector<Vec6<double>> f;
    if (with_forces)
      for (int i = 0; i < n; ++i) f.push_back(Vec6<double>(random_vector(6, rng, 20)));
    rnea_derivatives(m, d, dd, q, qd, qdd, f);
    EXPECT_LT(relative_error(d.tau, rnea(m, dc, q, qd, qdd, f)), 1e-14);
    EXPECT_LT(relative_error(d.M, crba(m, dc, q)), 1e-12) << "dtau/dqdd = M";
    EXPECT_LT(relative_error(dd.dtau_dq, rnea_fd(m, q, qd, qdd, f, 0)), 1e-6) << "dtau/dq, trial " << trial;
    EXPECT_LT(relative_error(dd.dtau_dqd, rnea_fd(m, q, qd, qdd, f, 1)), 1e-6) << "dtau/dqdot, trial " << trial;
  }
}

TEST(RneaDerivatives, TemplateMatchesCentralDifferences) {
  const Model m = fullbody_template();
  std::mt19937 rng(41);
  expect_rnea_derivatives_match(m, rng, false);
}

TEST(RneaDerivatives, ExternalForcesAndGeneralJointsMatchCentralDifferences) {
  std::mt19937 rng(42);
  const Model tree = general_tree(rng);
  expect_rnea_derivatives_match(tree, rng, false);
  expect_rnea_derivatives_match(tree, rng, true);
  const Model m = fullbody_template();
  expect_rnea_derivatives_match(m, rng, true);
}

TEST(RneaDerivatives, AgreesWithJetAdAndRunsOnJets) {
  // The derivative of dτ/dq along a direction of q, by running the analytical
  // code itself on Jets, against central differences of the double version.
  const Model m = fullbody_template();
  std::mt19937 rng(43);
  const Eigen::VectorXd q = random_q(m, rng), qd = random_vector(39, rng), qdd = random_vector(39, rng),
                        dir = random_vector(39, rng);
  using Jet = ceres::Jet<double, 1>;
  const ModelTpl<Jet> mj = m.cast<Jet>();
  DataTpl<Jet> dj(mj);
  RneaDerivativesTpl<Jet> ddj(mj);
  VecX<Jet> qj(39);
  for (int i = 0; i < 39; ++i) qj[i] = Jet(q[i], 0), qj[i].v[0] = dir[i];
  rnea_derivatives(mj, dj, ddj, qj, qd, qdd);
  Eigen::MatrixXd value(39, 39), along(39, 39);
  for (int i = 0; i < 39; ++i)
    for (int j = 0; j < 39; ++j) value(i, j) = ddj.dtau_dq(i, j).a, along(i, j) = ddj.dtau_dq(i, j).v[0];
  Data d(m);
  RneaDerivatives dd(m);
  rnea_derivatives(m, d, dd, q, qd, qdd);
  EXPECT_LT(relative_error(value, dd.dtau_dq), 1e-14);
  const double h = 1e-6;
  rnea_derivatives(m, d, dd, Eigen::VectorXd(q + h * dir), qd, qdd);
  const Eigen::MatrixXd up = dd.dtau_dq;
  rnea_derivatives(m, d, dd, Eigen::VectorXd(q - h * dir), qd, qdd);
  EXPECT_LT(relative_error(along, (up - dd.dtau_dq) / (2 * h)), 1e-6);
  // First derivatives: analytical against Jet AD of the RNEA, to rounding.
  ForwardDynamicsDerivatives ad(m);
  AbaDerivatives an(m);
  const Eigen::VectorXd tau = random_vector(39, rng, 10);
  forward_dynamics_derivatives(m, ad, q, qd, tau);
  forward_dynamics_derivatives(m, an, q, qd, tau);
  EXPECT_LT(relative_error(an.rnea.dtau_dq, ad.dtau_dq), 1e-12);
  EXPECT_LT(relative_error(an.rnea.dtau_dqd, ad.dtau_dqd), 1e-12);
}

TEST(AbaDerivatives, AnalyticalJacobianMatchesJetAdAndCentralDifferences) {
  const Model m = fullbody_template();
  Data d(m);
  ForwardDynamicsDerivatives ad(m);
  AbaDerivatives an(m);
  std::mt19937 rng(44);
  for (int trial = 0; trial < 2; ++trial) {
    const Eigen::VectorXd q = random_q(m, rng), qd = random_vector(39, rng), tau = random_vector(39, rng, 10);
    std::vector<Vec6<double>> f(39, Vec6<double>::Zero());
    if (trial == 1) f[38] << 1, 2, 3, 40, -50, 600;
    forward_dynamics_derivatives(m, ad, q, qd, tau, f);
    forward_dynamics_derivatives(m, an, q, qd, tau, f);
    EXPECT_LT(relative_error(an.qdd, aba(m, d, q, qd, tau, f)), 1e-14);
    EXPECT_LT(relative_error(an.dqdd_dq, ad.dqdd_dq), 1e-10);
    EXPECT_LT(relative_error(an.dqdd_dqd, ad.dqdd_dqd), 1e-10);
    EXPECT_LT(relative_error(an.dqdd_dtau, ad.dqdd_dtau), 1e-10);
    // Central differences of ABA itself along q.
    const double h = 1e-5;
    Eigen::MatrixXd J(39, 39);
    for (int j = 0; j < 39; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Eigen::VectorXd up = aba(m, d, qp, qd, tau, f);
      J.col(j) = (up - aba(m, d, qm, qd, tau, f)) / (2 * h);
    }
    EXPECT_LT(relative_error(an.dqdd_dq, J), 1e-6);
  }
}

/// The peer benchmark model (data/urdf/simple_humanoid.urdf, Pinocchio's):
/// its arms and legs hang from a 6-DoF root chain of mostly massless bodies,
/// which the template lacks; the tree-sparse solve must agree with Jet AD.
TEST(AbaDerivatives, PeerBenchmarkHumanoidMatchesJetAd) {
  const Model m = load_urdf(std::string(BODYTWIN_DATA_DIR) + "/urdf/simple_humanoid.urdf");
  ASSERT_EQ(m.nv(), 35);
  EXPECT_NEAR(m.total_mass(), 130.8, 0.05);  // SOURCES.md of the shared data
  ForwardDynamicsDerivatives ad(m);
  AbaDerivatives an(m);
  std::mt19937 rng(45);
  const Eigen::VectorXd q = random_q(m, rng), qd = random_vector(35, rng), tau = random_vector(35, rng, 10);
  forward_dynamics_derivatives(m, ad, q, qd, tau);
  forward_dynamics_derivatives(m, an, q, qd, tau);
  EXPECT_LT(relative_error(an.dqdd_dq, ad.dqdd_dq), 1e-10);
  EXPECT_LT(relative_error(an.dqdd_dqd, ad.dqdd_dqd), 1e-10);
  EXPECT_LT(relative_error(an.dqdd_dtau, ad.dqdd_dtau), 1e-10);
}

}  // namespace
}  // namespace bodytwin
