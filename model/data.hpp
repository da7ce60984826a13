#pragma once
/// \file
/// Per-call workspace of the algorithms (Pinocchio's Model/Data split): sized
/// once from a model, reused across calls, so the algorithms never allocate.
/// Every field states its frame.
///
/// The dynamics algorithms (rnea.hpp, crba.hpp, nle.hpp, aba.hpp, ...) work in
/// world coordinates, as Pinocchio does: motion and force vectors are
/// expressed in the world frame and referred to the world origin (prefix `o`).
/// Then S_i, v_i, a_i of a subtree never need a coordinate transform between
/// parent and child — v_i = v_λ(i) + S_i q̇_i — and only the bodies' poses X_0
/// are propagated. They update X_J, X_up and X_0 but not the body-frame
/// velocities `v`/`a` (call forward_kinematics for point velocities).
///
/// Like S_, the structural caches below are taken from the model when the
/// Data is built: build a new Data after changing a model's joint axes or
/// the rotations of its X_tree (translations and inertias may change freely).

#include <vector>

#include "model/model.hpp"
#include "model/structure.hpp"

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

  // --- structure caches (see the file comment) ---
  std::vector<int> axis_index;     ///< k when the joint axis is exactly ±e_k, else -1
  std::vector<S> axis_sign;        ///< that sign (±1)
  std::vector<char> tree_rotates;  ///< whether X_T(i) has a rotation (E ≠ 1)
  /// One past the last body of i's subtree when every subtree is a contiguous
  /// index range [i, subtree_end[i]) (depth-first numbering, as the template
  /// and URDF import produce); empty otherwise.
  std::vector<int> subtree_end;

  // --- dynamics workspace, world frame at the world origin ---
  std::vector<Vec6<S>> oS;                   ///< joint motion subspace S_i (world)
  std::vector<Vec6<S>> ov;                   ///< body spatial velocity (world)
  std::vector<Vec6<S>> oa;                   ///< body spatial acceleration, gravity included as a_0 = -g (world)
  std::vector<Vec6<S>> oc;                   ///< velocity-product term c_i = v_i ×m S_i q̇_i (world)
  std::vector<SpatialInertia<S>> oI;         ///< body inertia (with merged frames) in world
  std::vector<SpatialInertia<S>> oIc;        ///< composite inertia of the subtree of i (CRBA), world
  Eigen::Matrix<S, 6, Eigen::Dynamic> oIcS;  ///< CRBA: column i = Ic_i S_i (world)
  std::vector<Vec6<S>> of;                   ///< RNEA: force transmitted by joint i onto its subtree (world)
  std::vector<Mat6<S>> oIA;                  ///< ABA: articulated-body inertia (world)
  std::vector<Vec6<S>> opA;                  ///< ABA: articulated bias force (world)
  std::vector<Vec6<S>> oU;                   ///< ABA: U_i = IA_i S_i
  std::vector<S> D;                          ///< ABA: D_i = S_i^T U_i
  std::vector<S> u;                          ///< ABA: u_i = τ_i − S_i^T pA_i
  VecX<S> tau;                               ///< generalized forces [N·m or N], size nv
  VecX<S> qdd;                               ///< generalized accelerations, size nv
  VecX<S> nle;                               ///< nonlinear effects C(q,q̇)q̇ + g(q), size nv
  MatX<S> M;                                 ///< joint-space mass matrix, nv × nv

  // --- centre of mass ---
  std::vector<S> subtree_mass;       ///< mass of the subtree rooted at body i
  std::vector<Vec3<S>> subtree_com;  ///< its centre of mass, world frame
  Vec3<S> com = Vec3<S>::Zero();     ///< whole-body centre of mass, world [m]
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
  oS.assign(n, Vec6<S>::Zero());
  ov.assign(n, Vec6<S>::Zero());
  oa.assign(n, Vec6<S>::Zero());
  oc.assign(n, Vec6<S>::Zero());
  oI.resize(n);
  oIc.resize(n);
  oIcS = Eigen::Matrix<S, 6, Eigen::Dynamic>::Zero(6, n);
  of.assign(n, Vec6<S>::Zero());
  oIA.assign(n, Mat6<S>::Zero());
  opA.assign(n, Vec6<S>::Zero());
  oU.assign(n, Vec6<S>::Zero());
  D.assign(n, S(0));
  u.assign(n, S(0));
  tau = VecX<S>::Zero(n);
  qdd = VecX<S>::Zero(n);
  nle = VecX<S>::Zero(n);
  M = MatX<S>::Zero(n, n);
  subtree_mass.assign(n, S(0));
  subtree_com.assign(n, Vec3<S>::Zero());
  axis_index.assign(n, -1);
  axis_sign.assign(n, S(1));
  tree_rotates.assign(n, 1);
  for (int i = 0; i < n; ++i) {
    axis_index[i] = detail::coordinate_axis(model.axis[i], axis_sign[i]);
    tree_rotates[i] = !detail::is_identity(model.X_tree[i].E);
    S_[i].setZero();
    if (model.joint_type[i] == JointType::Revolute)
      S_[i].template head<3>() = model.axis[i];
    else
      S_[i].template tail<3>() = model.axis[i];
  }
  subtree_end = detail::contiguous_subtree_ends(model.parent);
}

}  // namespace bodytwin
