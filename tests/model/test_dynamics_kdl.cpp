// Independent oracle: inverse dynamics of the template exported to URDF and
// loaded with orocos KDL (kdl_parser + TreeIdSolver_RNE). The URDF root link is
// the massless "world" and the template's root DoFs are ordinary prismatic and
// revolute joints, so KDL sees the same 39-joint tree with a fixed base.
#include <gtest/gtest.h>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <map>

#include "model/fullbody_template.hpp"
#include "model/rnea.hpp"
#include "model/urdf.hpp"
#include "tests/model/dynamics_test_util.hpp"

namespace bodytwin {
namespace {

struct KdlOracle {
  KDL::Tree tree;
  std::vector<int> qnr;  ///< KDL joint index of each bodytwin DoF

  explicit KdlOracle(const Model& model) {
    if (!kdl_parser::treeFromString(to_urdf(model), tree)) throw std::runtime_error("kdl_parser rejected the URDF");
    std::map<std::string, int> by_joint;
    for (const auto& [name, element] : tree.getSegments()) {
      const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
      if (j.getType() != KDL::Joint::None) by_joint[j.getName()] = static_cast<int>(GetTreeElementQNr(element));
    }
    for (const auto& dof : model.dof_name) qnr.push_back(by_joint.at(dof));
  }

  Eigen::VectorXd inverse_dynamics(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                   const Eigen::VectorXd& qdd) const {
    const unsigned n = tree.getNrOfJoints();
    KDL::JntArray kq(n), kqd(n), kqdd(n), ktau(n);
    for (int i = 0; i < model.nv(); ++i) {
      kq(qnr[i]) = q[i];
      kqd(qnr[i]) = qd[i];
      kqdd(qnr[i]) = qdd[i];
    }
    const Eigen::Vector3d g = model.gravity;
    KDL::TreeIdSolver_RNE solver(tree, KDL::Vector(g.x(), g.y(), g.z()));
    if (solver.CartToJnt(kq, kqd, kqdd, KDL::WrenchMap(), ktau) < 0) throw std::runtime_error("KDL solver failed");
    Eigen::VectorXd tau(model.nv());
    for (int i = 0; i < model.nv(); ++i) tau[i] = ktau(qnr[i]);
    return tau;
  }
};

TEST(DynamicsKdl, InverseDynamicsAgreesWithKdlOnTheUrdfExport) {
  const Model model = fullbody_template();
  Data data(model);
  const KdlOracle kdl(model);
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
  const KdlOracle kdl(model);
  std::mt19937 rng(5);
  const Eigen::VectorXd q = test::random_q(model, rng), z = Eigen::VectorXd::Zero(39);
  EXPECT_LT(test::relative_error(rnea(model, data, q, z, z), kdl.inverse_dynamics(model, q, z, z)), 1e-9);
}

}  // namespace
}  // namespace bodytwin
