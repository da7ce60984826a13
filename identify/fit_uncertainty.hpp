#pragma once
/// \file
/// Internal: identifiability and standard errors of parameters fitted with
/// Ceres, shared by the dynamometer fit and the inverse-dynamics fit.
///
/// 1. Identifiability from the data alone: the data residuals' Jacobian at the
///    solution (one column per free parameter, scaled by its `scale`) is
///    decomposed by SVD. Directions with singular value ≤ rank_tolerance × the
///    largest are not determined by the data; a parameter with weight > 0.1 in
///    such a direction is undetermined (data_se = ∞). Otherwise
///    data_se = sqrt(Σ_k V_ck²/σ_k²)·scale·residual_sd·se_factor.
///    A parameter is also undetermined when data_se > scale. Its source is
///    "prior" when undetermined or when data_se > its prior SD, else "fit";
///    `test` names the test that decided it, with its numbers.
/// 3. Once the posterior covariance exists, a parameter with a prior that is
///    not rank-deficient is relabelled by its posterior SE: "fit" when it is
///    at most half the prior SD (the data carry >= 3x the prior's precision),
///    else "prior" — its marginal data-only SE overstates the uncertainty
///    when the priors on the parameters it trades off with break the trade-off.
/// 2. Posterior covariance: Ceres' covariance (dense SVD) of the whole problem
///    (data + priors) for every non-constant block of a free parameter, times
///    se_factor², in the blocks' ambient coordinates.

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace bodytwin::identify::detail {

/// One free parameter: entry `index` of parameter block `block`.
struct FreeParameter {
  const double* block = nullptr;
  int index = 0;
  double scale = 1;     ///< typical size of a change (prior SD or a fraction of the value), in its unit
  double prior_sd = 0;  ///< effective prior SD (after the prior weight); 0 = no prior
  std::string label;    ///< e.g. "knee_flexion_r.extensor.tau_iso"
};

struct FitUncertaintyOptions {
  double residual_sd = 1;  ///< the data residuals' unit (e.g. torque SD [N·m] when residuals are τ/σ)
  double se_factor = 1;    ///< multiplies every standard error (e.g. residual spread, sample correlation)
  double rank_tolerance = 1e-6;
  std::string context;  ///< prefix of error messages, e.g. "dynamometer fit"
};

struct FitUncertainty {
  std::vector<double> se;            ///< posterior standard error per free parameter
  std::vector<double> data_se;       ///< data-only; infinity when undetermined
  std::vector<bool> rank_deficient;  ///< in the null space of the data Jacobian
  std::vector<bool> undetermined;    ///< rank-deficient, or data_se > scale
  std::vector<std::string> source;   ///< "fit" or "prior"
  /// Per parameter, the identifiability test that decided `source`, e.g.
  /// "prior-dominated: data SE 0.81 > prior SD 0.35" or "rank-deficient: ..."
  std::vector<std::string> test;
  std::string undetermined_without_prior;  ///< comma-separated labels
  std::string from_prior;                  ///< comma-separated labels of source "prior"
  /// Posterior covariance (ambient, kN × kN) of every non-constant block.
  std::map<const double*, Eigen::MatrixXd> covariance;
};

/// `data` are the problem's data residual blocks (evaluated without their loss
/// function). Throws NumericalError (prefixed by options.context) when Ceres
/// cannot compute the covariance.
FitUncertainty fit_uncertainty(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& data,
                               const std::vector<FreeParameter>& free, const FitUncertaintyOptions& options);

}  // namespace bodytwin::identify::detail
