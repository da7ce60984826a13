#pragma once
/// \file
/// Contact impacts: the velocity jump when a constraint set closes (heel
/// strike). Impulse–momentum form of the constrained equations (RBDA ch. 11;
/// the same range-space solve as constrained_dynamics.hpp):
///   M (q̇⁺ − q̇⁻) = G^T Λ,     G q̇⁺ = −e G q̇⁻,
///   A Λ = −(1 + e) G q̇⁻ with A = G M^{-1} G^T,
/// e the coefficient of restitution (0: plastic impact, the constrained
/// points stop). Λ are the impulses [N·s | N·m·s] along the constraint axes.
/// Redundant rows are handled as in constrained_dynamics.hpp.

#include "model/constrained_dynamics.hpp"

namespace bodytwin {

struct ImpactSummary {
  int rows = 0;
  int rank = 0;
  double residual = 0;  ///< max |G q̇⁺ + e G q̇⁻| [m/s | rad/s]
};

/// Post-impact velocities into `qd_plus` (dim nv) and impulses into cd.lambda.
/// \param restitution e in [0, 1]
template <typename S, typename VecQ, typename VecV>
ImpactSummary impact(const ModelTpl<S>& model, DataTpl<S>& data, ConstraintDataTpl<S>& cd,
                     const std::vector<ConstraintTpl<S>>& set, const VecQ& q, const VecV& qd_minus, VecX<S>& qd_plus,
                     double restitution = 0.0, double rank_tolerance = 1e-10) {
  if (!(restitution >= 0 && restitution <= 1)) throw InputError("impact: restitution must be in [0, 1]");
  if (cd.n != model.nv() || cd.m != constraint_rows(model, set))
    throw InputError("impact: the ConstraintData was built for another model or constraint set");
  detail::check_size(qd_minus, model.nv(), "impact: qdot");
  crba(model, data, q);
  nonlinear_effects(model, data, q, qd_minus);
  constraint_rows_eval(model, data, set, cd.G, cd.velocity, cd.position, cd.bias);
  detail::factor_constrained(data, cd);
  cd.rhs = -S(1 + restitution) * cd.velocity;
  ImpactSummary summary;
  summary.rows = cd.m;
  summary.rank = detail::solve_redundant(cd, rank_tolerance);
  qd_plus.noalias() = cd.G.transpose() * cd.lambda;
  cd.llt.solveInPlace(qd_plus);
  for (int i = 0; i < model.nv(); ++i) qd_plus[i] += S(qd_minus[i]);
  cd.rhs.noalias() = cd.G * qd_plus;
  cd.rhs += S(restitution) * cd.velocity;
  summary.residual = cd.m ? scalar_value(cd.rhs.cwiseAbs().maxCoeff()) : 0.0;
  return summary;
}

}  // namespace bodytwin
