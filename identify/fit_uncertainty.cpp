#include "identify/fit_uncertainty.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::identify::detail {

namespace {
/// Which test decides a parameter's source, in words with its numbers (the
/// order of the checks in fit_uncertainty).
std::string identifiability_test(bool rank_deficient, double data_se, const FreeParameter& f) {
  if (rank_deficient)
    return "rank-deficient: the data determine it only in combination with other parameters; the prior "
           "sets the rest";
  const auto num = [](double v) { return format_significant(v, 3); };
  if (!(data_se <= f.scale)) return "weak: data SE " + num(data_se) + " > typical change " + num(f.scale);
  if (f.prior_sd > 0 && data_se > f.prior_sd)
    return "prior-dominated: data SE " + num(data_se) + " > prior SD " + num(f.prior_sd);
  return "determined by the data: data SE " + num(data_se) +
         (f.prior_sd > 0 ? " <= prior SD " + num(f.prior_sd) : " <= typical change " + num(f.scale));
}
/// A value with a prior whose direction the data reach: labelled by how far
/// the data narrowed it. The data-only marginal SE would call a value weak
/// when it trades off with others although their priors break the trade-off,
/// so the posterior SE is compared with the prior SD instead: at or below half
/// of it (the data carry at least 3x the prior's precision) the value is
/// "fit", above it "prior".
void label_by_posterior(const std::vector<FreeParameter>& free, const std::vector<bool>& rank_deficient,
                        FitUncertainty& u) {
  constexpr double kDataShare = 0.5;
  u.from_prior.clear();
  for (std::size_t c = 0; c < free.size(); ++c) {
    const double sd = free[c].prior_sd;
    if (!rank_deficient[c] && sd > 0) {
      const double ratio = u.se[c] / sd;
      const bool fitted = ratio <= kDataShare;
      u.source[c] = fitted ? "fit" : "prior";
      u.test[c] = std::string(fitted ? "determined by the data" : "prior-dominated") + ": posterior SE " +
                  format_significant(u.se[c], 3) + " is " + format_significant(100 * ratio, 2) + " % of the prior SD " +
                  format_significant(sd, 3);
    }
    if (u.source[c] == "prior") u.from_prior += (u.from_prior.empty() ? "" : ", ") + free[c].label;
  }
}

}  // namespace

FitUncertainty fit_uncertainty(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& data,
                               const std::vector<FreeParameter>& free, const FitUncertaintyOptions& o) {
  const int nc = static_cast<int>(free.size());
  FitUncertainty u;
  u.se.assign(nc, 0.0);
  u.data_se.assign(nc, std::numeric_limits<double>::infinity());
  u.undetermined.assign(nc, false);
  u.source.assign(nc, "fit");
  u.test.assign(nc, "");
  if (nc == 0) return u;

  // --- data-only Jacobian, columns scaled (raw cost functions: no loss, ambient coordinates)
  long rows = 0;
  for (const auto id : data) rows += problem.GetCostFunctionForResidualBlock(id)->num_residuals();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, nc);
  long row = 0;
  std::vector<double*> blocks;
  for (const auto id : data) {
    const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(id);
    problem.GetParameterBlocksForResidualBlock(id, &blocks);
    const int nr = cost->num_residuals();
    std::vector<std::vector<double>> jac(blocks.size());
    std::vector<double*> jac_ptr(blocks.size());
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      jac[b].assign(static_cast<std::size_t>(nr) * problem.ParameterBlockSize(blocks[b]), 0.0);
      jac_ptr[b] = jac[b].data();
    }
    std::vector<double> r(nr);
    if (!cost->Evaluate(blocks.data(), r.data(), jac_ptr.data()))
      throw NumericalError(o.context + ": a data residual could not be evaluated at the solution");
    for (int c = 0; c < nc; ++c)
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        if (blocks[b] != free[c].block) continue;
        const int size = problem.ParameterBlockSize(blocks[b]);
        for (int k = 0; k < nr; ++k) J(row + k, c) += jac[b][k * size + free[c].index] * free[c].scale;
      }
    row += nr;
  }

  // --- identifiability from the data alone
  std::vector<bool> null(nc, rows == 0);  // no data residual: nothing is determined by the data
  if (rows > 0) {
    // Full V: with fewer residuals than parameters the missing directions have singular value 0.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    Eigen::VectorXd sv = Eigen::VectorXd::Zero(nc);
    sv.head(svd.singularValues().size()) = svd.singularValues();
    const Eigen::MatrixXd& V = svd.matrixV();
    const double smax = sv[0];
    for (int k = 0; k < nc; ++k)
      if (!(sv[k] > o.rank_tolerance * smax))
        for (int c = 0; c < nc; ++c)
          if (std::abs(V(c, k)) > 0.1) null[c] = true;
    for (int c = 0; c < nc; ++c) {
      if (null[c] || !(smax > 0)) continue;
      double v = 0;
      for (int k = 0; k < nc; ++k)
        if (sv[k] > o.rank_tolerance * smax) v += std::pow(V(c, k) / sv[k], 2);
      u.data_se[c] = std::sqrt(v) * free[c].scale * o.residual_sd * o.se_factor;
    }
  }
  auto append = [](std::string& list, const std::string& label) { list += (list.empty() ? "" : ", ") + label; };
  u.rank_deficient = null;
  for (int c = 0; c < nc; ++c) u.test[c] = identifiability_test(null[c], u.data_se[c], free[c]);
  for (int c = 0; c < nc; ++c) {
    u.undetermined[c] = null[c] || !(u.data_se[c] <= free[c].scale);
    if (u.undetermined[c] && free[c].prior_sd <= 0) append(u.undetermined_without_prior, free[c].label);
    if (u.undetermined[c] || (free[c].prior_sd > 0 && u.data_se[c] > free[c].prior_sd)) {
      u.source[c] = "prior";
      append(u.from_prior, free[c].label);
    }
  }
  if (!u.undetermined_without_prior.empty()) return u;  // the caller reports these; no covariance exists

  // --- posterior covariance (Ceres), data + priors
  std::vector<const double*> unique;
  for (const auto& f : free)
    if (std::find(unique.begin(), unique.end(), f.block) == unique.end()) unique.push_back(f.block);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (const double* b : unique) pairs.emplace_back(b, b);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = 0;
  ceres::Covariance cov(co);
  if (!cov.Compute(pairs, &problem))
    throw NumericalError(o.context +
                         ": Ceres could not compute the parameter covariance (singular); fix poorly determined "
                         "parameters or increase the prior weight");
  for (const double* b : unique) {
    const int size = problem.ParameterBlockSize(b);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> C(size, size);
    cov.GetCovarianceBlock(b, b, C.data());
    u.covariance[b] = C * (o.se_factor * o.se_factor);
  }
  for (int c = 0; c < nc; ++c)
    u.se[c] = std::sqrt(std::max(0.0, u.covariance[free[c].block](free[c].index, free[c].index)));
  label_by_posterior(free, null, u);
  return u;
}

}  // namespace bodytwin::identify::detail
