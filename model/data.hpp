#pragma once
/// \file
/// Per-call workspace of the algorithms (Pinocchio's Model/Data split): sized
/// once from a model, reused across calls, so the algorithms never allocate.
/// Every field states its frame.

#include <vector>

#include "model/model.hpp"

namespace bodytwin {

template <typename S>
struct DataTpl {
  explicit DataTpl(const ModelTpl<S>& model);

  // --- kinematics (forward_kinematics) ---
  std::vector<Transform<S>> X_J;   ///< joint transform X_J(q_i)
  std::vector<Transform<S>> X_up;  ///< λX_i = X_J X_T: parent frame -> body i
  std::vector<Transform<S>> X_0;   ///< world -> body i (body pose; see Transform)
  std::vector<Vec6<S>> S_;         ///< joint motion subspace S_i in body i's frame
  std::vector<Vec6<S>> v;          ///< body spatial velocity in body frame
  std::vector<Vec6<S>> a;          ///< body spatial acceleration in body frame (without gravity)

  // --- dynamics workspace (RNEA, CRBA, ABA, constraints) ---
  std::vector<Vec6<S>> f;          ///< body force in body frame
  std::vector<Vec6<S>> c;          ///< velocity-product acceleration c_i = v_i ×m S_i q̇_i
  std::vector<Mat6<S>> IA;         ///< articulated-body inertia, body frame
  std::vector<Vec6<S>> pA;         ///< articulated bias force, body frame
  std::vector<Vec6<S>> U;          ///< IA S
  std::vector<S> d;                ///< S^T U
  std::vector<S> u;                ///< τ - S^T pA
  std::vector<SpatialInertia<S>> Ic;  ///< composite inertia (CRBA)
  VecX<S> tau;                     ///< generalized forces [N·m or N], size nv
  VecX<S> qdd;                     ///< generalized accelerations, size nv
  MatX<S> M;                       ///< joint-space mass matrix, nv × nv

  // --- centre of mass ---
  std::vector<S> subtree_mass;     ///< mass of the subtree rooted at body i
  std::vector<Vec3<S>> subtree_com;  ///< its centre of mass, world frame
  Vec3<S> com = Vec3<S>::Zero();   ///< whole-body centre of mass, world [m]
};

using Data = DataTpl<double>;

template <typename S>
DataTpl<S>::DataTpl(const ModelTpl<S>& model) {
  const int n = model.nv();
  X_J.resize(n);
  X_up.resize(n);
  X_0.resize(n);
  S_.resize(n);
  v.assign(n, Vec6<S>::Zero());
  a.assign(n, Vec6<S>::Zero());
  f.assign(n, Vec6<S>::Zero());
  c.assign(n, Vec6<S>::Zero());
  IA.assign(n, Mat6<S>::Zero());
  pA.assign(n, Vec6<S>::Zero());
  U.assign(n, Vec6<S>::Zero());
  d.assign(n, S(0));
  u.assign(n, S(0));
  Ic.resize(n);
  tau = VecX<S>::Zero(n);
  qdd = VecX<S>::Zero(n);
  M = MatX<S>::Zero(n, n);
  subtree_mass.assign(n, S(0));
  subtree_com.assign(n, Vec3<S>::Zero());
  for (int i = 0; i < n; ++i) {
    S_[i].setZero();
    if (model.joint_type[i] == JointType::Revolute)
      S_[i].template head<3>() = model.axis[i];
    else
      S_[i].template tail<3>() = model.axis[i];
  }
}

}  // namespace bodytwin
