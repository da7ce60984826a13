#pragma once
/// \file
/// Inverse dynamics by the recursive Newton–Euler algorithm (RNEA,
/// Featherstone RBDA §5.3, Table 5.1), written in world coordinates (see
/// data.hpp): τ = M(q) q̈ + C(q, q̇) q̇ + g(q) − Σ_i J_i^T f_ext,i.
///
/// Forward pass (eq. 5.7 with all vectors in world coordinates, where
/// S_i, v_i and a_i need no transform between parent and child):
///   v_i = v_λ(i) + S_i q̇_i
///   a_i = a_λ(i) + S_i q̈_i + v_i ×m S_i q̇_i,     a_0 = −g (gravity as a
///         fictitious base acceleration, RBDA §5.3)
///   f_i = I_i a_i + v_i ×* I_i v_i − f_ext,i       (eq. 5.9)
/// Backward pass: τ_i = S_i^T f_i,  f_λ(i) += f_i    (eq. 5.10–5.11).

#include "model/dynamics_common.hpp"

namespace bodytwin {

/// Joint torques [N·m | N] for the motion (q, q̇, q̈) with external body forces.
/// \param q   joint coordinates (dim nv) [rad | m]
/// \param qd  joint velocities (dim nv) [rad/s | m/s]
/// \param qdd joint accelerations (dim nv) [rad/s² | m/s²]
/// \param f_ext empty, or one spatial force per body (world, about the origin;
///        see dynamics_common.hpp)
/// \return data.tau. Also fills data.X_0, oS, ov, oa, oI and of (world).
template <typename S, typename VecQ, typename VecV, typename VecA>
const VecX<S>& rnea(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q, const VecV& qd, const VecA& qdd,
                    const std::vector<Vec6<S>>& f_ext) {
  const int n = model.nv();
  detail::check_size(q, n, "rnea: q");
  detail::check_size(qd, n, "rnea: qdot");
  detail::check_size(qdd, n, "rnea: qddot");
  detail::check_external_forces(f_ext, n);
  Vec6<S> a_base;
  a_base << S(0), S(0), S(0), -model.gravity;
  for (int i = 0; i < n; ++i) {
    detail::update_body_pose(model, data, i, S(q[i]));
    detail::update_world_subspace(model, data, i);
    const int p = model.parent[i];
    const Vec6<S>& s = data.oS[i];
    const Vec6<S> vJ = s * S(qd[i]);
    if (p < 0) {
      data.ov[i] = vJ;
      data.oa[i] = a_base;
    } else {
      data.ov[i] = data.ov[p] + vJ;
      data.oa[i] = data.oa[p];
    }
    data.oa[i] += s * S(qdd[i]) + cross_motion<S>(data.ov[i], vJ);
    if (detail::update_world_inertia(model, data, i)) {
      const SpatialInertia<S>& I = data.oI[i];
      data.of[i] = I * data.oa[i] + cross_force<S>(data.ov[i], I * data.ov[i]);
    } else {
      data.of[i].setZero();
    }
    if (!f_ext.empty()) data.of[i] -= f_ext[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    data.tau[i] = data.oS[i].dot(data.of[i]);
    const int p = model.parent[i];
    if (p >= 0) data.of[p] += data.of[i];
  }
  return data.tau;
}

/// RNEA without external forces.
template <typename S, typename VecQ, typename VecV, typename VecA>
const VecX<S>& rnea(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q, const VecV& qd, const VecA& qdd) {
  static const std::vector<Vec6<S>> none;
  return rnea(model, data, q, qd, qdd, none);
}

}  // namespace bodytwin
