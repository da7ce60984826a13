// Independent oracle: inverse dynamics of the template exported to URDF and
// loaded with orocos KDL (kdl_parser + TreeIdSolver_RNE). The URDF root link is
// the massless "world" and the template's root DoFs are ordinary prismatic and
// revolute joints, so KDL sees the same 39-joint tree with a fixed base.
#include <gtest/gtest.h>

#include "model/fullbody_template.hpp"
#include "model/rnea.hpp"
#include "model/urdf.hpp"
#include "tests/model/dynamics_test_util.hpp"
#include "tests/support/kdl_oracle.hpp"

namespace bodytwin {
namespace {

using test::KdlOracle;

TEST(DynamicsKdl, InverseDynamicsAgreesWithKdlOnTheUrdfExport) {
  const Model model = fullbody_template();
  Data data(model);
  const KdlOracle kdl(model, to_urdf(model));
  ASSERT_EQ(kdl.tree.getNrOfJoints(), 39u);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = test::random_q(model, rng), qd = test::random_vector(39, rng),
                          qdd = test::random_vector(39, rng);
    const Eigen::VectorXd tau = rnea(model, data, q, qd, qdd);
    const Eigen::VectorXd tau_kdl = kdl.inverse_dynamics(model, q, qd, qdd);
    EXPECT_LT(test::relative_error(tau, tau_kdl), 1e-9) << "trial " << trial;
  }
}

TEST(DynamicsKdl, StaticGravityTorquesAgreeWithKdl) {
  // q̇ = q̈ = 0 isolates the gravity terms, the part a sign error would flip.
  const Model model = fullbody_template();
  Data data(model);
  const KdlOracle kdl(model, to_urdf(model));
  std::mt19937 rng(5);
  const Eigen::VectorXd q = test::random_q(model, rng), z = Eigen::VectorXd::Zero(39);
  EXPECT_LT(test::relative_error(rnea(model, data, q, z, z), kdl.inverse_dynamics(model, q, z, z)), 1e-9);
}

}  // namespace
}  // namespace bodytwin
