#pragma once
/// \file
/// Jacobian of forward dynamics q̈ = FD(q, q̇, τ) with respect to q, q̇ and τ,
/// two ways with the same results:
/// - `AbaDerivatives` (analytical, templated on the scalar; the fast one):
///   ∂ID/∂q, ∂ID/∂q̇ and M from rnea_derivatives.hpp, then M^{-1} once;
/// - `ForwardDynamicsDerivatives` (Jet AD through the RNEA; the reference the
///   analytical one is tested against, about 10× slower).
///
/// FD is the inverse of inverse dynamics, so at q̈ = FD(q, q̇, τ)
/// (Carpentier & Mansard, RSS 2018, eq. 7):
///   ∂q̈/∂q = −M^{-1} ∂ID/∂q,   ∂q̈/∂q̇ = −M^{-1} ∂ID/∂q̇,   ∂q̈/∂τ = M^{-1},
/// where ID is the RNEA (rnea.hpp) evaluated at that q̈. ∂ID/∂q and ∂ID/∂q̇
/// come from the same templated RNEA code run with forward-mode automatic
/// differentiation (ceres::Jet), `N` directions per pass; M from the CRBA and
/// its Cholesky factor. Everything is preallocated in the workspace.
///
/// For derivatives with respect to model parameters (segment masses,
/// lengths), run any algorithm on `model.cast<ceres::Jet<double, K>>()` with
/// the parameters' derivative parts seeded (see the tests).

#include <ceres/jet.h>

#include <Eigen/Cholesky>

#include "model/aba.hpp"
#include "model/crba.hpp"
#include "model/rnea.hpp"
#include "model/rnea_derivatives.hpp"
#include "model/tree_ltl.hpp"

namespace bodytwin {

/// Workspace and results of forward_dynamics_derivatives; N = AD directions per pass.
template <int N = 13>
struct ForwardDynamicsDerivativesTpl {
  using Jet = ceres::Jet<double, N>;
  explicit ForwardDynamicsDerivativesTpl(const Model& model)
      : model_ad(model.template cast<Jet>()),
        data_ad(model_ad),
        data(model),
        n(model.nv()),
        q_ad(n),
        qd_ad(n),
        qdd_ad(n),
        llt(n),
        dtau_dq(n, n),
        dtau_dqd(n, n),
        dqdd_dq(n, n),
        dqdd_dqd(n, n),
        dqdd_dtau(n, n) {}

  ModelTpl<Jet> model_ad;  ///< copy of the model in Jets (rebuild the workspace after editing the model)
  DataTpl<Jet> data_ad;
  Data data;
  int n;
  VecX<Jet> q_ad, qd_ad, qdd_ad;
  std::vector<Vec6<Jet>> f_ext_ad;
  Eigen::LLT<MatX<double>> llt;
  MatX<double> dtau_dq, dtau_dqd;  ///< ∂ID/∂q, ∂ID/∂q̇ at q̈ = FD
  MatX<double> dqdd_dq;            ///< ∂q̈/∂q [1/s² | ...] (nv × nv)
  MatX<double> dqdd_dqd;           ///< ∂q̈/∂q̇ [1/s]
  MatX<double> dqdd_dtau;          ///< ∂q̈/∂τ = M^{-1}
  VecX<double> qdd;                ///< FD(q, q̇, τ)
};
using ForwardDynamicsDerivatives = ForwardDynamicsDerivativesTpl<>;

/// Fills w.qdd and the three Jacobians (see the file comment).
/// q, q̇, τ (dim nv, SI); f_ext as for the RNEA (held fixed in the world).
template <int N, typename VecQ, typename VecV, typename VecT>
void forward_dynamics_derivatives(const Model& model, ForwardDynamicsDerivativesTpl<N>& w, const VecQ& q,
                                  const VecV& qd, const VecT& tau, const std::vector<Vec6<double>>& f_ext = {}) {
  using Jet = typename ForwardDynamicsDerivativesTpl<N>::Jet;
  const int n = model.nv();
  if (w.n != n) throw InputError("forward dynamics derivatives: the workspace was built for another model");
  w.qdd = aba(model, w.data, q, qd, tau, f_ext);
  w.llt.compute(crba(model, w.data, q));
  if (w.llt.info() != Eigen::Success)
    throw NumericalError("forward dynamics derivatives: mass matrix is not positive definite");
  w.f_ext_ad.resize(f_ext.size());  // no allocation after the first call with the same size
  for (size_t b = 0; b < f_ext.size(); ++b)
    for (int k = 0; k < 6; ++k) w.f_ext_ad[b][k] = Jet(f_ext[b][k]);
  // Directions 0..n-1 are q, n..2n-1 are q̇, N at a time.
  for (int start = 0; start < 2 * n; start += N) {
    for (int i = 0; i < n; ++i) {
      w.q_ad[i] = Jet(q[i]);
      w.qd_ad[i] = Jet(qd[i]);
      w.qdd_ad[i] = Jet(w.qdd[i]);
    }
    for (int k = 0; k < N && start + k < 2 * n; ++k) {
      const int dir = start + k;
      if (dir < n)
        w.q_ad[dir].v[k] = 1.0;
      else
        w.qd_ad[dir - n].v[k] = 1.0;
    }
    const VecX<Jet>& tau_ad = rnea(w.model_ad, w.data_ad, w.q_ad, w.qd_ad, w.qdd_ad, w.f_ext_ad);
    for (int k = 0; k < N && start + k < 2 * n; ++k) {
      const int dir = start + k;
      MatX<double>& J = dir < n ? w.dtau_dq : w.dtau_dqd;
      const int col = dir < n ? dir : dir - n;
      for (int i = 0; i < n; ++i) J(i, col) = tau_ad[i].v[k];
    }
  }
  w.dqdd_dq = -w.dtau_dq;
  w.llt.solveInPlace(w.dqdd_dq);
  w.dqdd_dqd = -w.dtau_dqd;
  w.llt.solveInPlace(w.dqdd_dqd);
  w.dqdd_dtau.setIdentity();
  w.llt.solveInPlace(w.dqdd_dtau);
}

/// Workspace and results of the analytical forward_dynamics_derivatives.
template <typename S>
struct AbaDerivativesTpl {
  explicit AbaDerivativesTpl(const ModelTpl<S>& model)
      : data(model),
        rnea(model),
        n(model.nv()),
        ltl(model.parent),
        rhs(n, 3 * n),
        qdd(n),
        dqdd_dq(rhs.data() + n, n, n, Eigen::OuterStride<>(3 * n)),
        dqdd_dqd(rhs.data() + 2 * n, n, n, Eigen::OuterStride<>(3 * n)),
        dqdd_dtau(rhs.data(), n, n, Eigen::OuterStride<>(3 * n)) {}
  // The results are views into rhs: a copy would still look at the original.
  AbaDerivativesTpl(const AbaDerivativesTpl&) = delete;
  AbaDerivativesTpl& operator=(const AbaDerivativesTpl&) = delete;
  using View = Eigen::Map<const RowMatX<S>, Eigen::Unaligned, Eigen::OuterStride<>>;
  DataTpl<S> data;
  RneaDerivativesTpl<S> rnea;  ///< ∂ID/∂q, ∂ID/∂q̇ at q̈ = FD
  int n;
  TreeLtlTpl<S> ltl;  ///< M(q) = LᵀL (tree_ltl.hpp)
  RowMatX<S> rhs;     ///< [1 | −∂ID/∂q | −∂ID/∂q̇], then M⁻¹ times it
  VecX<S> qdd;        ///< FD(q, q̇, τ) [rad/s² | m/s²]
  View dqdd_dq;       ///< ∂q̈/∂q [1/s² | ...] (nv × nv)
  View dqdd_dqd;      ///< ∂q̈/∂q̇ [1/s]
  View dqdd_dtau;     ///< ∂q̈/∂τ = M^{-1}
};
using AbaDerivatives = AbaDerivativesTpl<double>;

/// Fills w.qdd and the three Jacobians analytically:
///   q̈ = ABA(q, q̇, τ),  ∂q̈/∂τ = M^{-1},  ∂q̈/∂(q, q̇) = −M^{-1} ∂ID/∂(q, q̇) at that q̈,
/// the three M⁻¹ products in one tree-sparse solve (tree_ltl.hpp) instead of
/// a dense Cholesky factor and two n³ matrix products.
/// q, q̇, τ (dim nv, SI); f_ext as for the RNEA (held fixed in the world).
template <typename S, typename VecQ, typename VecV, typename VecT>
void forward_dynamics_derivatives(const ModelTpl<S>& model, AbaDerivativesTpl<S>& w, const VecQ& q, const VecV& qd,
                                  const VecT& tau, const std::vector<Vec6<S>>& f_ext = {}) {
  if (w.n != model.nv()) throw InputError("forward dynamics derivatives: the workspace was built for another model");
  w.qdd = aba(model, w.data, q, qd, tau, f_ext);
  // ABA leaves the poses, velocities and accelerations at q̈ in w.data, which
  // is all the RNEA derivatives need (no second RNEA); M lands in w.data.M.
  detail::rnea_derivatives_at_motion(model, w.data, w.rnea, f_ext);
  if (!tree_ltl_factor(w.data.M, w.ltl))
    throw NumericalError("forward dynamics derivatives: mass matrix is not positive definite");
  const int n = w.n;
  w.rhs.leftCols(n).setIdentity();
  w.rhs.middleCols(n, n) = -w.rnea.dtau_dq;
  w.rhs.rightCols(n) = -w.rnea.dtau_dqd;
  static const std::vector<TreeBlock> blocks = {TreeBlock::Identity, TreeBlock::TreePattern, TreeBlock::TreePattern};
  tree_ltl_solve_in_place(w.ltl, w.rhs, blocks);  // the three results are views into w.rhs
}

}  // namespace bodytwin
