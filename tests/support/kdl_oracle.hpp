#pragma once
// Independent oracle for the dynamics tests: orocos KDL's tree inverse
// dynamics (kdl_parser + TreeIdSolver_RNE) on a URDF. The URDF's root link is
// the massless "world" of bodytwin's export and the root DoFs are ordinary
// prismatic and revolute joints, so KDL sees the same tree with a fixed base.
// Used by test_model (the template) and test_calib (scaled subjects).
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/model.hpp"

namespace bodytwin::test {

struct KdlOracle {
  KDL::Tree tree;
  std::vector<int> qnr;  ///< KDL joint index of each bodytwin DoF

  /// `urdf` is URDF text describing `model` (same joint names).
  KdlOracle(const Model& model, const std::string& urdf) {
    if (!kdl_parser::treeFromString(urdf, tree)) throw std::runtime_error("kdl_parser rejected the URDF");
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

}  // namespace bodytwin::test
