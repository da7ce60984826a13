#pragma once
/// \file
/// Constrained forward dynamics: the equations of motion with the constraint
/// set of constraints.hpp solved together,
///   M q̈ + h = τ + G^T λ,     G q̈ = γ,     γ = −k − K_v (G q̇) − K_p c,
/// returning the accelerations q̈ and the constraint forces λ.
///
/// Method: range space (Schur complement of the KKT system; Featherstone
/// RBDA §8.1 eq. 8.9–8.11). With M = L L^T (Cholesky), Y = L^{-1} G^T,
/// A = G M^{-1} G^T = Y^T Y (the operational-space inverse inertia),
///   q̈₀ = M^{-1}(τ − h),   A λ = γ − G q̈₀,   q̈ = q̈₀ + M^{-1} G^T λ.
/// A is factorised by a pivoted LDL^T. Redundant constraints (rows that are
/// combinations of others, e.g. two fixed points of one foot in three
/// directions: the distance along the heel–toe line is constrained twice) make
/// A singular; pivots below `Options::rank_tolerance` × the largest pivot
/// then get zero force. The accelerations are still the unique constrained
/// ones, but the split of the forces among redundant rows is not unique (the
/// returned λ is one valid split, with zeros on the dropped rows); the net
/// generalized force G^T λ is unique. Summary::rank reports the rows kept.
///
/// Baumgarte stabilisation (Baumgarte 1972): K_v [1/s] and K_p [1/s²] pull
/// the drift of a simulated constraint back to zero; both default to 0 (off),
/// a usual critically damped choice is K_v = 2ω, K_p = ω² with ω ~ 1/(10 h).

#include <Eigen/Cholesky>

#include "model/constraints.hpp"
#include "model/crba.hpp"
#include "model/nle.hpp"

namespace bodytwin {

struct ConstrainedDynamicsOptions {
  /// Baumgarte velocity gain K_v [1/s]; 0 = off.
  double baumgarte_velocity_gain = 0.0;
  /// Baumgarte position gain K_p [1/s²]; 0 = off.
  double baumgarte_position_gain = 0.0;
  /// Pivots of A below this fraction of its largest pivot are treated as
  /// redundant rows (zero force).
  double rank_tolerance = 1e-10;
  /// Empty when the options are usable, else what is wrong.
  std::string validate() const {
    if (!(baumgarte_velocity_gain >= 0) || !(baumgarte_position_gain >= 0))
      return "Baumgarte gains must be non-negative";
    if (!(rank_tolerance > 0 && rank_tolerance < 1)) return "rank_tolerance must be in (0, 1)";
    return "";
  }
};

struct ConstrainedDynamicsSummary {
  int rows = 0;            ///< constraint rows
  int rank = 0;            ///< rows kept by the pivoted factorisation
  double residual = 0;     ///< max |G q̈ − γ| of the result [m/s² | rad/s²]
  bool consistent = true;  ///< residual ≤ 1e-8 (1 + |γ|); false: redundant rows contradict each other
};

/// Workspace for one constraint set on one model (sized once; no allocation
/// in the solve).
template <typename S>
struct ConstraintDataTpl {
  ConstraintDataTpl(const ModelTpl<S>& model, const std::vector<ConstraintTpl<S>>& set)
      : m(constraint_rows(model, set)),
        n(model.nv()),
        G(MatX<S>::Zero(m, n)),
        Y(n, m),
        A(m, m),
        velocity(m),
        position(m),
        bias(m),
        gamma(m),
        lambda(m),
        qdd0(n),
        rhs(m),
        llt(n),
        ldlt(m) {}
  int m, n;
  MatX<S> G;         ///< constraint Jacobian (m × nv)
  MatX<S> Y;         ///< L^{-1} G^T
  MatX<S> A;         ///< G M^{-1} G^T
  VecX<S> velocity;  ///< G q̇ [m/s | rad/s]
  VecX<S> position;  ///< position errors c [m | rad]
  VecX<S> bias;      ///< k, the acceleration of the constraint with q̈ = 0
  VecX<S> gamma;     ///< right-hand side γ
  VecX<S> lambda;    ///< constraint forces [N | N·m] (or impulses [N·s | N·m·s] after impact)
  VecX<S> qdd0, rhs;
  Eigen::LLT<MatX<S>> llt;
  Eigen::LDLT<MatX<S>> ldlt;
};
using ConstraintData = ConstraintDataTpl<double>;

namespace detail {

/// λ from A λ = b with A's pivoted LDL^T in cd.ldlt, dropping small pivots.
/// Returns the rank. b is cd.rhs, the result goes to cd.lambda.
template <typename S>
int solve_redundant(ConstraintDataTpl<S>& cd, double rank_tolerance) {
  cd.lambda = cd.ldlt.transpositionsP() * cd.rhs;
  cd.ldlt.matrixL().solveInPlace(cd.lambda);
  const auto& Dv = cd.ldlt.vectorD();
  S dmax(0);
  for (int k = 0; k < cd.m; ++k)
    if (Dv[k] > dmax) dmax = Dv[k];
  int rank = 0;
  for (int k = 0; k < cd.m; ++k) {
    if (Dv[k] > S(rank_tolerance) * dmax) {
      cd.lambda[k] /= Dv[k];
      ++rank;
    } else {
      cd.lambda[k] = S(0);
    }
  }
  cd.ldlt.matrixU().solveInPlace(cd.lambda);
  cd.lambda = cd.ldlt.transpositionsP().transpose() * cd.lambda;
  return rank;
}

/// Factorises M (data.M from crba) and A = G M^{-1} G^T.
template <typename S>
void factor_constrained(const DataTpl<S>& data, ConstraintDataTpl<S>& cd) {
  cd.llt.compute(data.M);
  if (cd.llt.info() != Eigen::Success)
    throw NumericalError("constrained dynamics: mass matrix is not positive definite");
  cd.Y = cd.G.transpose();
  cd.llt.matrixL().solveInPlace(cd.Y);
  cd.A.noalias() = cd.Y.transpose() * cd.Y;
  cd.ldlt.compute(cd.A);
}

}  // namespace detail

/// Accelerations (in data.qdd) and constraint forces (in cd.lambda) of the
/// constrained system. q, q̇, τ (dim nv, SI); f_ext as for the RNEA.
template <typename S, typename VecQ, typename VecV, typename VecT>
ConstrainedDynamicsSummary constrained_forward_dynamics(const ModelTpl<S>& model, DataTpl<S>& data,
                                                        ConstraintDataTpl<S>& cd,
                                                        const std::vector<ConstraintTpl<S>>& set, const VecQ& q,
                                                        const VecV& qd, const VecT& tau,
                                                        const ConstrainedDynamicsOptions& options = {},
                                                        const std::vector<Vec6<S>>& f_ext = {}) {
  const std::string bad = options.validate();
  if (!bad.empty()) throw InputError("constrained dynamics options: " + bad);
  detail::check_size(tau, model.nv(), "constrained dynamics: tau");
  if (cd.n != model.nv() || cd.m != constraint_rows(model, set))
    throw InputError("constrained dynamics: the ConstraintData was built for another model or constraint set");
  crba(model, data, q);
  nonlinear_effects(model, data, q, qd, f_ext);  // also leaves ov and the velocity-product accelerations
  constraint_rows_eval(model, data, set, cd.G, cd.velocity, cd.position, cd.bias);
  cd.gamma =
      -cd.bias - S(options.baumgarte_velocity_gain) * cd.velocity - S(options.baumgarte_position_gain) * cd.position;
  detail::factor_constrained(data, cd);
  for (int i = 0; i < model.nv(); ++i) cd.qdd0[i] = S(tau[i]) - data.nle[i];
  cd.llt.solveInPlace(cd.qdd0);
  cd.rhs = cd.gamma;
  cd.rhs.noalias() -= cd.G * cd.qdd0;
  ConstrainedDynamicsSummary summary;
  summary.rows = cd.m;
  summary.rank = detail::solve_redundant(cd, options.rank_tolerance);
  data.qdd.noalias() = cd.G.transpose() * cd.lambda;
  cd.llt.solveInPlace(data.qdd);
  data.qdd += cd.qdd0;
  cd.rhs = cd.gamma;
  cd.rhs.noalias() -= cd.G * data.qdd;
  summary.residual = cd.m ? scalar_value(cd.rhs.cwiseAbs().maxCoeff()) : 0.0;
  const double scale = cd.m ? scalar_value(cd.gamma.cwiseAbs().maxCoeff()) : 0.0;
  summary.consistent = summary.residual <= 1e-8 * (1 + scale);
  return summary;
}

}  // namespace bodytwin
