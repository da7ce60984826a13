#pragma once
/// \file
/// Nonlinear effects h(q, q̇) = C(q, q̇) q̇ + g(q): the RNEA with q̈ = 0
/// (RBDA §6.1, "C = ID(q, q̇, 0)"), and the gravity torques g(q) with q̇ = 0 too.

#include "model/rnea.hpp"

namespace bodytwin {

namespace detail {
/// A zero vector view of length n that needs no storage (q̈ = 0 for the RNEA).
template <typename S>
struct ZeroVector {
  int n;
  S operator[](int) const { return S(0); }
  int size() const { return n; }
};
}  // namespace detail

/// Coriolis, centrifugal and gravity torques [N·m | N] minus the joint-space
/// effect of external forces; q (dim nv) [rad | m], q̇ (dim nv) [rad/s | m/s].
/// \return data.nle (data.tau holds the same values).
template <typename S, typename VecQ, typename VecV>
const VecX<S>& nonlinear_effects(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q, const VecV& qd,
                                 const std::vector<Vec6<S>>& f_ext = {}) {
  rnea(model, data, q, qd, detail::ZeroVector<S>{model.nv()}, f_ext);
  data.nle = data.tau;
  return data.nle;
}

/// Gravity torques g(q) [N·m | N] (q̇ = q̈ = 0). \return data.nle
template <typename S, typename VecQ>
const VecX<S>& gravity_torques(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q) {
  return nonlinear_effects(model, data, q, detail::ZeroVector<S>{model.nv()});
}

}  // namespace bodytwin
