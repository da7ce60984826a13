// Forward-dynamics Jacobians by automatic differentiation against central
// finite differences.
#include <gtest/gtest.h>

#include "model/aba_derivatives.hpp"
#include "model/fullbody_template.hpp"
#include "tests/model/dynamics_test_util.hpp"

namespace bodytwin {
namespace {

/// Central differences of ABA along every coordinate of one argument
/// (0: q, 1: q̇, 2: τ).
Eigen::MatrixXd fd_jacobian(const Model& m, Data& d, Eigen::VectorXd q, Eigen::VectorXd qd, Eigen::VectorXd tau,
                            int which, double h) {
  Eigen::MatrixXd J(m.nv(), m.nv());
  Eigen::VectorXd* x = which == 0 ? &q : which == 1 ? &qd : &tau;
  for (int j = 0; j < m.nv(); ++j) {
    const double x0 = (*x)[j];
    (*x)[j] = x0 + h;
    const Eigen::VectorXd up = aba(m, d, q, qd, tau);
    (*x)[j] = x0 - h;
    const Eigen::VectorXd dn = aba(m, d, q, qd, tau);
    (*x)[j] = x0;
    J.col(j) = (up - dn) / (2 * h);
  }
  return J;
}

TEST(DynamicsDerivatives, AbaJacobianMatchesCentralDifferences) {
  const Model m = fullbody_template();
  Data d(m);
  ForwardDynamicsDerivatives w(m);
  std::mt19937 rng(31);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = test::random_q(m, rng), qd = test::random_vector(39, rng),
                          tau = test::random_vector(39, rng, 10);
    forward_dynamics_derivatives(m, w, q, qd, tau);
    EXPECT_LT(test::relative_error(w.qdd, aba(m, d, q, qd, tau)), 1e-14);
    EXPECT_LT(test::relative_error(w.dqdd_dq, fd_jacobian(m, d, q, qd, tau, 0, 1e-5)), 1e-6) << "d/dq";
    EXPECT_LT(test::relative_error(w.dqdd_dqd, fd_jacobian(m, d, q, qd, tau, 1, 1e-5)), 1e-6) << "d/dqdot";
    EXPECT_LT(test::relative_error(w.dqdd_dtau, fd_jacobian(m, d, q, qd, tau, 2, 1e-3)), 1e-6) << "d/dtau";
  }
}

TEST(DynamicsDerivatives, ExternalForcesAreIncluded) {
  const Model m = fullbody_template();
  Data d(m);
  ForwardDynamicsDerivativesTpl<39> w(m);  // another chunk size, same answer
  std::mt19937 rng(32);
  const Eigen::VectorXd q = test::random_q(m, rng), qd = test::random_vector(39, rng),
                        tau = test::random_vector(39, rng);
  std::vector<Vec6<double>> f(39, Vec6<double>::Zero());
  f[38] << 1, 2, 3, 40, -50, 600;
  forward_dynamics_derivatives(m, w, q, qd, tau, f);
  Eigen::MatrixXd J(39, 39);
  Eigen::VectorXd qq = q;
  for (int j = 0; j < 39; ++j) {
    qq[j] = q[j] + 1e-5;
    const Eigen::VectorXd up = aba(m, d, qq, qd, tau, f);
    qq[j] = q[j] - 1e-5;
    J.col(j) = (up - aba(m, d, qq, qd, tau, f)) / 2e-5;
    qq[j] = q[j];
  }
  EXPECT_LT(test::relative_error(w.dqdd_dq, J), 1e-6);
}

TEST(DynamicsDerivatives, ModelParameterDerivativeThroughCast) {
  // ∂q̈/∂p for the right thigh's inertia scaled by p (mass, first moment and
  // rotational inertia together, at p = 1), by running ABA itself on Jets.
  const Model m = fullbody_template();
  using Jet = ceres::Jet<double, 1>;
  std::mt19937 rng(33);
  const Eigen::VectorXd q = test::random_q(m, rng), qd = test::random_vector(39, rng),
                        tau = test::random_vector(39, rng);
  const int thigh = m.segments[m.segment_index("thigh_r")].body;
  ModelTpl<Jet> mj = m.cast<Jet>();
  const SpatialInertia<double>& I = m.I[thigh];
  mj.I[thigh].m.v[0] = I.m;
  for (int k = 0; k < 3; ++k) mj.I[thigh].h[k].v[0] = I.h[k];
  for (int k = 0; k < 9; ++k) mj.I[thigh].I(k).v[0] = I.I(k);
  DataTpl<Jet> dj(mj);
  const VecX<Jet> qdd = aba(mj, dj, q, qd, tau);
  Eigen::VectorXd ad(39);
  for (int i = 0; i < 39; ++i) ad[i] = qdd[i].v[0];
  auto scaled = [&](double p) {
    Model ms = m;
    ms.I[thigh] = SpatialInertia<double>(p * I.m, p * I.h, p * I.I);
    Data ds(ms);
    return Eigen::VectorXd(aba(ms, ds, q, qd, tau));
  };
  const double h = 1e-5;
  const Eigen::VectorXd fd = (scaled(1 + h) - scaled(1 - h)) / (2 * h);
  ASSERT_GT(fd.norm(), 1e-3);
  EXPECT_LT(test::relative_error(ad, fd), 1e-6);
}

}  // namespace
}  // namespace bodytwin
