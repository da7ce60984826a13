#pragma once
/// \file
/// Forward dynamics by the articulated-body algorithm (ABA, Featherstone
/// RBDA §7.3, Table 7.1), in world coordinates (see data.hpp): solves
/// M(q) q̈ = τ − C(q, q̇) q̇ − g(q) + Σ_i J_i^T f_ext,i in O(n).
///
/// With every quantity in the world frame the parent/child transforms of
/// Table 7.1 disappear (λX_i = 1):
///   pass 1:  v_i = v_λ + S_i q̇_i,  c_i = v_i ×m S_i q̇_i,
///            IA_i = I_i,  pA_i = v_i ×* I_i v_i − f_ext,i
///   pass 2 (leaves to root):
///            U_i = IA_i S_i,  D_i = S_i^T U_i,  u_i = τ_i − S_i^T pA_i,
///            IA_λ += IA_i − U_i U_i^T / D_i,
///            pA_λ += pA_i + IA_i c_i + U_i (u_i − U_i^T c_i) / D_i
///   pass 3:  a_i = a_λ + c_i (a_0 = −g),  q̈_i = (u_i − U_i^T a_i) / D_i,
///            a_i += S_i q̈_i.
/// D_i > 0 for every model whose mass matrix is positive definite (a DoF
/// that moves no mass gives D_i = 0 and a NumericalError).

#include "model/dynamics_common.hpp"

namespace bodytwin {

/// Joint accelerations [rad/s² | m/s²] for torques τ [N·m | N].
/// \param q   joint coordinates (dim nv) [rad | m]
/// \param qd  joint velocities (dim nv) [rad/s | m/s]
/// \param tau joint torques (dim nv) [N·m | N]
/// \param f_ext empty or one spatial force per body (world; dynamics_common.hpp)
/// \return data.qdd. Also fills data.X_0, oS, ov, oa, oc, oI, oIA, opA, oU, D, u.
template <typename S, typename VecQ, typename VecV, typename VecT>
const VecX<S>& aba(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q, const VecV& qd, const VecT& tau,
                   const std::vector<Vec6<S>>& f_ext) {
  const int n = model.nv();
  detail::check_size(q, n, "aba: q");
  detail::check_size(qd, n, "aba: qdot");
  detail::check_size(tau, n, "aba: tau");
  detail::check_external_forces(f_ext, n);
  for (int i = 0; i < n; ++i) {
    detail::update_body_pose(model, data, i, S(q[i]));
    detail::update_world_subspace(model, data, i);
    const int p = model.parent[i];
    const Vec6<S> vJ = data.oS[i] * S(qd[i]);
    data.ov[i] = p < 0 ? vJ : Vec6<S>(data.ov[p] + vJ);
    data.oc[i] = cross_motion<S>(data.ov[i], vJ);
    if (detail::update_world_inertia(model, data, i)) {
      const SpatialInertia<S>& I = data.oI[i];
      data.oIA[i] = I.matrix();
      data.opA[i] = cross_force<S>(data.ov[i], I * data.ov[i]);
    } else {
      data.oIA[i].setZero();
      data.opA[i].setZero();
    }
    if (!f_ext.empty()) data.opA[i] -= f_ext[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    const Vec6<S>& s = data.oS[i];
    Vec6<S>& U = data.oU[i];
    U.noalias() = data.oIA[i] * s;
    data.D[i] = s.dot(U);
    data.u[i] = S(tau[i]) - s.dot(data.opA[i]);
    if (!(data.D[i] > S(0)))
      throw NumericalError("aba: joint '" + model.dof_name[i] +
                           "' moves no mass (articulated inertia D = 0); the mass matrix is singular");
    const int p = model.parent[i];
    if (p < 0) continue;
    const S Dinv = S(1) / data.D[i];
    const Vec6<S> Ub = U * Dinv;
    data.oIA[p].noalias() += data.oIA[i];
    data.oIA[p].noalias() -= Ub * U.transpose();
    data.opA[p] += data.opA[i];
    data.opA[p].noalias() += data.oIA[i] * data.oc[i];
    data.opA[p] += Ub * (data.u[i] - U.dot(data.oc[i]));
  }
  Vec6<S> a_base;
  a_base << S(0), S(0), S(0), -model.gravity;
  for (int i = 0; i < n; ++i) {
    const int p = model.parent[i];
    data.oa[i] = (p < 0 ? a_base : data.oa[p]) + data.oc[i];
    data.qdd[i] = (data.u[i] - data.oU[i].dot(data.oa[i])) / data.D[i];
    data.oa[i] += data.oS[i] * data.qdd[i];
  }
  return data.qdd;
}

/// ABA without external forces.
template <typename S, typename VecQ, typename VecV, typename VecT>
const VecX<S>& aba(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q, const VecV& qd, const VecT& tau) {
  static const std::vector<Vec6<S>> none;
  return aba(model, data, q, qd, tau, none);
}

}  // namespace bodytwin
