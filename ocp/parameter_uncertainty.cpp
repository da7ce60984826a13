#include "ocp/parameter_uncertainty.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "ocp/transcription.hpp"

namespace bodytwin::ocp {
namespace {

/// Dense symmetric Gauss–Newton Hessian of `tr` at z (unscaled variables).
Eigen::MatrixXd gauss_newton(Transcription& tr, const std::vector<double>& z) {
  const int nnz = tr.nnz_hessian();
  std::vector<int> rows(nnz), cols(nnz);
  std::vector<double> values(nnz);
  tr.hessian_structure(rows.data(), cols.data());
  if (!tr.eval_gauss_newton(z.data(), 1.0, values.data()))
    throw NumericalError("parameter uncertainty: the residuals could not be evaluated at the solution");
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(tr.n(), tr.n());
  for (int e = 0; e < nnz; ++e) {
    H(rows[e], cols[e]) += values[e];
    if (rows[e] != cols[e]) H(cols[e], rows[e]) += values[e];
  }
  return H;
}

}  // namespace

ParameterUncertainty parameter_uncertainty(const Problem& pb, const Problem& data, const Solution& sol,
                                           int data_residuals, const std::vector<double>& relevance,
                                           const IntegratorOptions& integrator, const UncertaintyOptions& o) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int np = pb.np();
  if (static_cast<int>(relevance.size()) != np || data.np() != np)
    throw InputError(
        "parameter uncertainty: need one relevance per parameter and the same parameters in both problems");
  Transcription tr(pb, integrator), td(data, integrator);
  const int n = tr.n(), m = tr.m();
  if (td.n() != n || td.m() != m || static_cast<int>(sol.z.size()) != n)
    throw InputError("parameter uncertainty: the data problem or the solution has another layout than the problem");
  ParameterUncertainty u;
  u.se.assign(np, nan);
  u.determined.assign(np, false);
  u.reason.assign(np, "");
  u.covariance = Eigen::MatrixXd::Constant(np, np, nan);
  if (np == 0) return u;

  const std::vector<double>& z = sol.z;
  std::vector<double> zl, zu, gl, gu, zf, gf, g(m);
  tr.bounds(zl, zu, gl, gu);
  tr.scaling(zf, gf);
  double f = 0, fd = 0;
  std::vector<double> grad(n), jac(tr.nnz_jacobian());
  if (!tr.eval(z.data(), f, g.data()) || !tr.eval_derivatives(z.data(), grad.data(), jac.data()) ||
      !td.eval(z.data(), fd, g.data()))
    throw NumericalError("parameter uncertainty: the problem could not be evaluated at the solution");
  tr.eval(z.data(), f, g.data());  // g of the problem itself (td.eval overwrote it)

  auto at = [&](double v, double bound) {
    return std::abs(v - bound) <= o.active_tolerance * std::max(1.0, std::abs(bound));
  };
  std::vector<int> free_cols, rows_used, col_of(n, -1);
  for (int i = 0; i < n; ++i)
    if (!(zl[i] == zu[i] || at(z[i], zl[i]) || at(z[i], zu[i]))) {
      col_of[i] = static_cast<int>(free_cols.size());
      free_cols.push_back(i);
    }
  for (int r = 0; r < m; ++r)
    if (gl[r] == gu[r] || at(g[r], gl[r]) || at(g[r], gu[r])) rows_used.push_back(r);
  std::vector<int> row_of(m, -1);
  for (size_t k = 0; k < rows_used.size(); ++k) row_of[rows_used[k]] = static_cast<int>(k);

  // Scaled variables ζ = zf·z (IPOPT's): ∂/∂ζ = ∂/∂z / zf.
  const int nf = static_cast<int>(free_cols.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<long>(rows_used.size()), nf);
  {
    std::vector<int> jr(tr.nnz_jacobian()), jc(tr.nnz_jacobian());
    tr.jacobian_structure(jr.data(), jc.data());
    for (size_t e = 0; e < jr.size(); ++e)
      if (row_of[jr[e]] >= 0 && col_of[jc[e]] >= 0) A(row_of[jr[e]], col_of[jc[e]]) += jac[e] * gf[jr[e]] / zf[jc[e]];
  }
  const Eigen::MatrixXd Hfull = gauss_newton(tr, z), Hdfull = gauss_newton(td, z);
  Eigen::MatrixXd H(nf, nf), Hd(nf, nf);
  for (int a = 0; a < nf; ++a)
    for (int b = 0; b < nf; ++b) {
      const double s = 1.0 / (zf[free_cols[a]] * zf[free_cols[b]]);
      H(a, b) = Hfull(free_cols[a], free_cols[b]) * s;
      Hd(a, b) = Hdfull(free_cols[a], free_cols[b]) * s;
    }

  // Null space of the active constraints: the last nf − rank columns of Q in Aᵀ = QR.
  Eigen::MatrixXd Z;
  if (A.rows() == 0) {
    Z = Eigen::MatrixXd::Identity(nf, nf);
  } else {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A.transpose());
    const int rank = static_cast<int>(qr.rank());
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(nf, nf);
    Z = Q.rightCols(nf - rank);
  }
  const Eigen::MatrixXd Hr = Z.transpose() * H * Z;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Hr);
  const Eigen::VectorXd& lam = eig.eigenvalues();
  const Eigen::MatrixXd& V = eig.eigenvectors();
  const double lmax = lam.size() ? lam.maxCoeff() : 0.0;
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(lam.size());
  std::vector<bool> no_effect(np, false);
  const int p0 = tr.p_index();
  for (int k = 0; k < lam.size(); ++k) {
    if (lam[k] > o.rank_tolerance * lmax) {
      inv[k] = 1.0 / lam[k];
      continue;
    }
    const Eigen::VectorXd dir = Z * V.col(k);
    for (int c = 0; c < np; ++c)
      if (col_of[p0 + c] >= 0 && std::abs(dir[col_of[p0 + c]]) > 0.1) no_effect[c] = true;
  }
  const Eigen::MatrixXd Hr_pinv = V * inv.asDiagonal() * V.transpose();

  // Variance of the data residuals (½Σr² = fd).
  const int dof = std::max(1, data_residuals - np);
  u.estimated_variance = 2 * fd / dof;
  u.residual_variance = o.residual_variance > 0 ? o.residual_variance : u.estimated_variance;
  const Eigen::MatrixXd Cz = u.residual_variance * Z * Hr_pinv * (Z.transpose() * Hd * Z) * Hr_pinv * Z.transpose();
  for (int c = 0; c < np; ++c) {
    const int fc = col_of[p0 + c];
    if (fc < 0) {
      u.reason[c] = "at bound";
      continue;
    }
    if (no_effect[c]) {
      u.reason[c] = "no effect";
      continue;
    }
    const double se = std::sqrt(std::max(0.0, Cz(fc, fc))) / zf[p0 + c];
    if (!(se <= relevance[c])) {
      u.reason[c] = "standard error > relevance";
      continue;
    }
    u.se[c] = se;
    u.determined[c] = true;
  }
  for (int a = 0; a < np; ++a)
    for (int b = 0; b < np; ++b)
      if (u.determined[a] && u.determined[b])
        u.covariance(a, b) = Cz(col_of[p0 + a], col_of[p0 + b]) / (zf[p0 + a] * zf[p0 + b]);
  return u;
}

}  // namespace bodytwin::ocp
