#pragma once
/// \file
/// Fitting an agonist/antagonist torque-muscle pair (e.g. knee extensor and
/// flexor) to dynamometer sessions with Ceres.
///
/// Model of a measured sample (N·m on q, see dynamometer_session.hpp):
///   τ = τ_ext(p_e, q, q̇, a_e) + τ_flex(p_f, q, q̇, a_f) + A·cos q + B·sin q
/// where the last two terms are the limb's gravity torque. In isokinetic and
/// isometric sessions the subject pushes maximally: in each repetition the
/// muscle whose torque sign matches the repetition's median torque (gravity
/// removed) has a = 1 and the other a = 0; in a passive (relaxed) session both
/// have a = 0. Acceleration phases are excluded by segment_repetitions.
/// Parameters without effect on a muscle (ΔP, β, λP of a muscle without a
/// passive curve) are held fixed.
/// Gravity (A, B) comes from the limb model (fixed) or is fitted together
/// with the muscles, which needs a passive session to separate it from muscle
/// torque (reported as not identifiable otherwise).
///
/// Fitted per muscle (any subset, TorqueMuscle::Param indices): τiso, ωmax,
/// q0 (moves the whole muscle along q; reported as the peak angle θpeak),
/// sA (active width), ΔP (passive offset), β (damping), λA, λV, λP (passive
/// scale = 1 − λP). Data residuals are (τ_model − τ)/torque_sd under a Huber
/// loss; priors add sqrt(prior_weight)·(p − mean)/sd for every fitted value
/// with sd > 0 (population mean ± SD, e.g. Anderson 2007 scaled to the
/// subject). Values are kept inside bounds (ParameterBounds).
///
/// Identifiability: the data-only Jacobian at the solution is decomposed
/// (SVD, columns scaled by the prior SD or the value's magnitude); directions
/// with singular value below rank_tolerance × the largest are not determined by
/// the data. Their parameters are reported with source "prior"; if such a
/// parameter has no prior, fit_dynamometer throws NumericalError naming it
/// instead of returning an arbitrary number. Standard errors are from Ceres'
/// covariance of the whole problem (data + priors), scaled by the residual
/// RMS when it exceeds torque_sd and by sqrt(rate/(2·filter cut-off)) for
/// the correlation of filtered samples.

#include <array>
#include <string>
#include <vector>

#include "identify/dynamometer_session.hpp"
#include "model/torque_muscle.hpp"

namespace bodytwin::identify {

/// What the subject did in a session, and so which samples are used.
enum class SessionKind {
  Isokinetic,  ///< maximal effort while the arm moves: the isokinetic runs, one muscle at a = 1
  Isometric,   ///< maximal effort holds at fixed angles: the hold plateaus, one muscle at a = 1
  Passive,     ///< relaxed while the arm moves: the runs, both muscles at a = 0
};

struct SessionInput {
  DynamometerSession session;
  SessionKind kind = SessionKind::Isokinetic;
};

enum class GravitySource {
  Fixed,  ///< use DynamometerFitOptions::gravity_cos/sin as given (e.g. from limb_gravity, or 0 if corrected already)
  Fit,    ///< fit A and B with the muscles (needs a passive session)
};

/// Gravity torque coefficients of a limb: mass [kg] with its centre of mass
/// `com_distance` [m] from the joint; the limb is horizontal at joint angle
/// `q_horizontal` [rad] and gravity then turns it towards `sign` (±1) q.
/// Returns {A, B} with τ_g = A·cos q + B·sin q = sign·m·g·d·cos(q − q_horizontal).
std::array<double, 2> limb_gravity(double mass_kg, double com_distance_m, double q_horizontal_rad, int sign);

/// The fitted parameters' names, index = TorqueMuscle::Param.
const std::array<const char*, TorqueMuscle::kNumParams>& muscle_param_names();

struct ParameterBounds {
  double tau_iso_min = 1.0, tau_iso_max = 5000.0;    ///< [N·m]
  double omega_max_min = 0.5, omega_max_max = 60.0;  ///< [rad/s]
  double angle_offset_range = 1.0;                   ///< q0 within ± this of its start [rad]
  double active_angle_scale_min = 0.3, active_angle_scale_max = 3.0;
  double passive_shift_range = 1.0;  ///< ΔP within ± this of its start [rad]
  double damping_max = 2.0;
};

struct DynamometerFitOptions {
  /// Which of the TorqueMuscle::Params each muscle fits. Default: τiso, ωmax,
  /// q0, sA, ΔP, β; blends fixed.
  std::array<bool, TorqueMuscle::kNumParams> fit = {true, true, true, true, true, true, false, false, false};
  /// Prior SD of each parameter; τiso and ωmax relative to their start (0.3 =
  /// 30 %), the others absolute (rad, or unitless). 0 = no prior. Defaults:
  /// 0.3, 0.3, 0.2 rad, 0.2, 0.2 rad, 0.1, 0.2, 0.2, 0.2.
  std::array<double, TorqueMuscle::kNumParams> prior_sd = {0.3, 0.3, 0.2, 0.2, 0.2, 0.1, 0.2, 0.2, 0.2};
  double prior_weight = 1.0;  ///< ≥ 0; multiplies every prior's squared residual. Default 1.
  double torque_sd = 3.0;     ///< [N·m] expected data noise; weighs data against priors. Default 3.
  double huber = 2.0;         ///< Huber threshold in units of torque_sd (0 = plain least squares). Default 2.
  GravitySource gravity = GravitySource::Fixed;
  double gravity_cos = 0.0, gravity_sin = 0.0;  ///< A, B [N·m]: fixed values or the start of the fit
  ParameterBounds bounds;
  SegmentOptions segments;
  int max_iterations = 200;
  double function_tolerance = 1e-8;  ///< Ceres: stop when |Δcost|/cost falls below this. Default 1e-8.
  double rank_tolerance = 1e-6;      ///< relative singular value below which a direction is not identified
  std::string validate() const;
};

/// One fitted value.
struct FittedValue {
  std::string muscle, name;  ///< e.g. "knee_r.extensor", "tau_iso"
  double value = 0, start = 0;
  double se = 0;             ///< standard error (posterior, data + prior); 0 when fixed
  double data_se = 0;        ///< from the data alone; infinity when not identifiable
  std::string source;        ///< "fit", "prior" (data do not determine it) or "fixed"
  bool identifiable = true;  ///< false: in the null space of the data Jacobian (rank deficiency)
  std::string test;          ///< the identifiability test that decided `source`, with its numbers ("" when fixed)
};

/// Ceres' report, as Ceres gave it.
struct FitSummary {
  std::string status;      ///< Ceres termination type: CONVERGENCE, NO_CONVERGENCE, FAILURE, USER_SUCCESS…
  std::string message;     ///< Ceres' message
  bool converged = false;  ///< true only when Ceres reported CONVERGENCE
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;  ///< Ceres cost ½Σρ(r²)
  double solve_seconds = 0;
  std::string brief;  ///< Ceres BriefReport()
};

struct RepetitionFit {
  int session = 0;  ///< index into the inputs
  Repetition rep;
  int active_muscle = -1;  ///< 0 extensor/first, 1 second, -1 passive
};

struct DynamometerFitSummary {
  std::array<TorqueMuscleParams, 2> muscles;  ///< fitted (q0 restored; θpeak and ΔP moved instead)
  std::vector<FittedValue> values;            ///< every parameter of both muscles, then gravity A, B
  FitSummary summary;
  std::vector<RepetitionFit> repetitions;
  double gravity_cos = 0, gravity_sin = 0;                  ///< [N·m]
  long samples = 0;                                         ///< data residuals
  double rms_Nm = 0;                                        ///< RMS of τ_model − τ over all used samples [N·m]
  double peak_torque_Nm = 0;                                ///< max |τ| over used samples [N·m]
  std::array<double, 2> rms_by_muscle{}, peak_by_muscle{};  ///< over the repetitions where each is active
  std::vector<std::string> warnings;                        ///< identifiability and data remarks, one line each

  double rms_relative() const { return peak_torque_Nm > 0 ? rms_Nm / peak_torque_Nm : 0; }
};

/// Fits the pair {first, second} (their start values are also the prior means).
/// The two must have opposite torque signs. Throws InputError for bad options
/// or sessions without repetitions, NumericalError for non-identifiable
/// parameters without a prior or a failed covariance.
DynamometerFitSummary fit_dynamometer(const std::array<TorqueMuscleParams, 2>& start,
                                      const std::vector<SessionInput>& sessions,
                                      const DynamometerFitOptions& options = {});

/// The model torque for one sample (as fitted), for plots and tests.
double pair_torque(const std::array<TorqueMuscleParams, 2>& muscles, double q, double qdot,
                   const std::array<double, 2>& activation, double gravity_cos, double gravity_sin);

}  // namespace bodytwin::identify
