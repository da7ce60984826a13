#pragma once
/// \file
/// Joint-space mass matrix M(q) by the composite-rigid-body algorithm (CRBA,
/// Featherstone RBDA §6.2, Table 6.2), in world coordinates: the composite
/// inertia of a subtree is the plain sum of its bodies' world inertias,
///   Ic_i = I_i + Σ_{children c} Ic_c,
/// and, for j an ancestor of i (or i itself),
///   M_ij = M_ji = S_j^T (Ic_i S_i)                 (eq. 6.15 in world terms).
/// All other entries are zero (DoFs on different branches do not couple).

#include "model/dynamics_common.hpp"

namespace bodytwin {

/// The symmetric positive-definite mass matrix (nv × nv) [kg, kg·m, kg·m²].
/// \param q joint coordinates (dim nv) [rad | m]
/// \return data.M (full: both triangles). Also fills data.X_0, oS, oI, oIc.
/// Copy it before factorising in place.
template <typename S, typename VecQ>
const MatX<S>& crba(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q) {
  const int n = model.nv();
  detail::check_size(q, n, "crba: q");
  for (int i = 0; i < n; ++i) {
    detail::update_body_pose(model, data, i, S(q[i]));
    detail::update_world_subspace(model, data, i);
    detail::update_world_inertia(model, data, i);
    data.oIc[i] = data.oI[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent[i];
    if (p >= 0) data.oIc[p] += data.oIc[i];
  }
  // Entries of DoF pairs on different branches are never written: they are
  // zero from the Data's construction (do not write into data.M).
  for (int i = 0; i < n; ++i) data.oIcS.col(i) = data.oIc[i] * data.oS[i];
  if (!data.subtree_end.empty()) {
    // Depth-first numbering: row j's non-zeros right of the diagonal are the
    // subtree [j, end_j), so M_j,i = S_j^T (Ic_i S_i) runs over contiguous
    // columns of oIcS (no walk up the parent chain), mirrored into row j.
    for (int j = 0; j < n; ++j) {
      const Vec6<S> Sj = data.oS[j];
      S* Mj = &data.M(0, j);
      for (int i = j, end = data.subtree_end[j]; i < end; ++i) {
        const S Mij = Sj.dot(data.oIcS.col(i));
        Mj[i] = Mij;
        data.M(j, i) = Mij;
      }
    }
    return data.M;
  }
  for (int i = 0; i < n; ++i) {
    const Vec6<S> F = data.oIcS.col(i);
    // Column i from row i up to the root, mirrored into row i.
    S* Mi = &data.M(0, i);
    for (int j = i; j >= 0; j = model.parent[j]) {
      Mi[j] = data.oS[j].dot(F);
      data.M(i, j) = Mi[j];
    }
  }
  return data.M;
}

}  // namespace bodytwin
