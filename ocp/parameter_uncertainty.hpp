#pragma once
/// \file
/// Standard errors of the global parameters of a least-squares optimal-control
/// problem (objective = ½ Σ |r|² of Stage::residual terms) at its solution,
/// with the trajectory re-optimised: how well a tracking problem
/// (predict/lifting_tracking.hpp) determines what it identifies.
///
/// Linearisation at the solution z* of the NLP (ocp/transcription.hpp), in
/// IPOPT's scaled variables: variables at an active bound (and fixed ones) are
/// held, the others move in the null space Z of the equality and active
/// inequality constraints' Jacobian. With H the Gauss–Newton Hessian of the
/// whole objective and H_d that of the data residuals alone (the `data`
/// problem: same layout, data residuals only), the optimum moves with the
/// data as dz = Z (ZᵀHZ)⁻¹ Zᵀ J_dᵀ dr, so (sandwich covariance)
///     Cov(z) = s² · Z (ZᵀHZ)⁺ (ZᵀH_dZ) (ZᵀHZ)⁺ Zᵀ,
///     s² = the data residuals' variance (known, or Σ r_d² / (n_d − n_p)),
/// which is the usual s²(JᵀJ)⁻¹ when the data residuals are the whole
/// objective, and stays right when another term (an effort term acting as a
/// prior) is what pins a parameter down.
///
/// Flags, the rule of identify/fit_uncertainty.hpp (the Ceres fits):
/// an eigen-direction of ZᵀHZ with eigenvalue ≤ rank_tolerance × the largest
/// is not determined, and a parameter with weight > 0.1 in it is undetermined
/// ("no effect"); so is a parameter whose standard error exceeds its
/// `relevance` (the size of change that matters), and a parameter at a bound
/// (its optimum lies outside the bounds; no standard error). An undetermined
/// parameter's standard error is NaN (null in JSON), never a number.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ocp/solver.hpp"

namespace bodytwin::ocp {

struct UncertaintyOptions {
  double rank_tolerance = 1e-9;  ///< relative eigenvalue below which a direction is undetermined
  /// Relative distance to a bound that counts as active (IPOPT's interior point
  /// leaves an active bound's variable 1e-8..1e-5 away from it).
  double active_tolerance = 1e-4;
  /// s² > 0: the data residuals' variance is known (1 when each residual is
  /// divided by the data's SD, as a tracking problem's are); 0: estimate it
  /// as Σ r_d² / (n_d − n_p) — too small when the trajectory can follow the
  /// noise (many controls per measured sample).
  double residual_variance = 1.0;
};

struct ParameterUncertainty {
  std::vector<double> se;  ///< standard error per parameter (its unit), NaN if undetermined
  std::vector<bool> determined;
  std::vector<std::string> reason;  ///< "" if determined, else "at bound", "no effect" or "standard error > relevance"
  double residual_variance = 0;     ///< s² used (UncertaintyOptions::residual_variance or the estimate)
  double estimated_variance = 0;    ///< Σ r_d² / (n_d − n_p) at the solution, for comparison
  Eigen::MatrixXd covariance;       ///< np × np (rows/columns of undetermined parameters NaN)
};

/// `problem` and `data` must have the same layout (variables, constraints);
/// `data_residuals` is n_d, `relevance` one value per parameter. Throws
/// InputError for inconsistent sizes, NumericalError if the functions cannot
/// be evaluated at the solution.
ParameterUncertainty parameter_uncertainty(const Problem& problem, const Problem& data, const Solution& solution,
                                           int data_residuals, const std::vector<double>& relevance,
                                           const IntegratorOptions& integrator = {},
                                           const UncertaintyOptions& options = {});

}  // namespace bodytwin::ocp
