#pragma once
/// \file
/// Fitting a torque-muscle pair to the joint torques of a motion (inverse
/// dynamics), in the manner of RBDL's torque-muscle fitting tool: the muscles
/// must be able to produce every required torque with activation a ≤ 1, and
/// the passive torque must never exceed the required torque (a ≥ 0), with the
/// parameters kept close to the population values.
///
/// For each sample (q, q̇, τ) the agonist is the muscle whose torque sign
/// matches τ; with the antagonist relaxed (a = 0) the agonist needs
///   a = (τ − τ_ant(0) − τ_ago(0)) / (τ_ago(1) − τ_ago(0)).
/// Ceres minimises Σ prior² + penalty²·Σ [max(0, a − a_max)² + max(0, −a)²]
/// over τiso, the active width sA and the passive shift ΔP of both muscles
/// (priors: population value ± prior SD, weighted by prior_weight), raising the
/// penalty until the bounds hold. A final step raises τiso to the smallest
/// value with a ≤ a_max at every sample if the penalty left a residual excess
/// (reported). Samples where the agonist cannot act (tA·tV ≈ 0) are reported.
///
/// Uncertainty: motion data bound the strength from below only; the samples
/// where the fitted agonist works within capacity_band of a_max bind it. They
/// are taken as equalities (capacity = required torque ± torque_sd) in a second
/// Ceres problem with the same priors, whose covariance and data-only
/// Jacobian rank (identify/fit_uncertainty.hpp, shared with the
/// dynamometer fit) give each value's SE. A value the binding samples do not
/// determine is reported as not identifiable (FittedValue::identifiable false,
/// se NaN) and keeps its prior's value; it is not a number from the data.

#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "identify/dynamometer_fit.hpp"

namespace bodytwin::identify {

/// One motion trial: rows = samples, columns = the model's DoFs.
struct MotionTrial {
  std::string source;
  Eigen::VectorXd time;          ///< [s]
  Eigen::MatrixXd q, qdot, tau;  ///< [rad], [rad/s], [N·m]
};

/// Reads a headerless numeric CSV (comma-separated rows of equal length).
/// Throws InputError naming the file and line.
Eigen::MatrixXd read_numeric_csv(const std::string& path);

/// The lifting2017 layout (MillardSreenivasaMombaur2017 id/): DIR/q_NAME.csv,
/// qDot_NAME.csv, tau_NAME.csv, time_NAME.csv. Throws InputError on mismatched sizes.
MotionTrial read_lifting2017_trial(const std::string& dir, const std::string& name);

/// How a DoF's columns of an inverse-dynamics CSV map onto q (flexion positive).
struct MotionColumns {
  int angle_sign = 1;   ///< +1/−1: the file's angle (and velocity) direction relative to q
  int torque_sign = 1;  ///< +1/−1: the file's torque direction relative to q
  /// [rad] subtracted after the sign, as for a dynamometer channel
  /// (identify/dynamometer_session.hpp): q = angle_sign·angle − angle_offset.
  double angle_offset = 0.0;
  int min_samples = 20;         ///< fewer rows are rejected. Default 20.
  double min_range_rad = 0.05;  ///< a smaller range of q is "constant angle" and rejected. Default 0.05 rad.
};

/// Reads DoF `dof` of an inverse-dynamics CSV with a header row:
///   time, q_<dof>, qdot_<dof>, tau_<dof>[, other DoFs' columns ...]
/// in s, rad, rad/s and N·m (separator ',', ';' or tab). Returns a one-column
/// MotionTrial. Throws InputError naming the file and column for a missing
/// column, a blank, NaN or infinite value, time not increasing, fewer than
/// min_samples rows, or an angle range below min_range_rad.
MotionTrial read_inverse_dynamics_csv(const std::string& path, const std::string& dof,
                                      const MotionColumns& columns = {});
/// The same for CSV text; `source` names it in messages.
MotionTrial parse_inverse_dynamics_csv(std::string_view text, const std::string& source, const std::string& dof,
                                       const MotionColumns& columns = {});

struct InverseDynamicsFitOptions {
  double max_activation = 1.0;          ///< a_max. Default 1.
  double prior_weight = 1.0;            ///< ≥ 0. Default 1.
  double tau_iso_prior_sd = 0.3;        ///< relative to the population τiso. Default 0.3.
  double active_scale_prior_sd = 0.2;   ///< sA. Default 0.2.
  double passive_shift_prior_sd = 0.2;  ///< ΔP [rad]. Default 0.2.
  bool fit_active_scale = true, fit_passive_shift = true;
  double penalty = 100.0;  ///< initial weight of a bound violation (per unit activation). Default 100.
  int rounds = 5;          ///< penalty ×10 per round while a bound is violated. Default 5.
  double min_gain = 1e-3;  ///< samples with τ_ago(1) − τ_ago(0) below this × τiso cannot be helped. Default 1e-3.
  /// Standard errors: samples with a ≥ max_activation − capacity_band are
  /// taken as at capacity, with inverse-dynamics torque error torque_sd [N·m].
  /// Defaults 0.05 and 5 N·m.
  double capacity_band = 0.05;
  double torque_sd = 5.0;
  double rank_tolerance = 1e-6;  ///< as DynamometerFitOptions::rank_tolerance. Default 1e-6.
  std::string validate() const;
};

struct InverseDynamicsFitSummary {
  std::array<TorqueMuscleParams, 2> muscles;
  std::vector<FittedValue> values;  ///< τiso, sA, ΔP of both muscles
  FitSummary summary;               ///< the last Ceres round
  int rounds = 0;
  long samples = 0;
  double max_activation = 0;    ///< largest required a over all samples after the fit
  double min_activation = 0;    ///< smallest (negative = passive exceeds the required torque)
  long unreachable = 0;         ///< samples where the agonist cannot act
  bool tau_iso_raised = false;  ///< the final step had to raise τiso
  long binding_samples = 0;     ///< samples within capacity_band of a_max (they carry the standard errors)
  std::vector<std::string> warnings;
};

/// Fits the pair to column `dof` of every trial. The muscles must have opposite torque signs.
InverseDynamicsFitSummary fit_inverse_dynamics(const std::array<TorqueMuscleParams, 2>& start,
                                               const std::vector<MotionTrial>& trials, int dof,
                                               const InverseDynamicsFitOptions& options = {});

/// Required activation of the agonist for one sample (NaN if it cannot act).
double required_activation(const std::array<TorqueMuscle, 2>& muscles, double q, double qdot, double tau);

}  // namespace bodytwin::identify
