#include "identify/dynamometer_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"
#include "core/format.hpp"
#include "identify/fit_uncertainty.hpp"
#include "identify/prior_cost.hpp"

namespace bodytwin::identify {
namespace {

using P = TorqueMuscle::Param;
constexpr int kN = TorqueMuscle::kNumParams;

/// One sample: residual = (τ_model − τ)/sd.
struct SampleCost {
  const TorqueMuscle* m0;
  const TorqueMuscle* m1;
  double q, qdot, tau, a0, a1, inv_sd;
  template <typename T>
  bool operator()(const T* p0, const T* p1, const T* g, T* r) const {
    const T tq(q), tqd(qdot);
    T model = m0->joint_torque(p0, tq, tqd, T(a0)) + m1->joint_torque(p1, tq, tqd, T(a1));
    model += g[0] * std::cos(q) + g[1] * std::sin(q);
    r[0] = (model - T(tau)) * T(inv_sd);
    return true;
  }
};

using detail::PriorCost;

const char* termination_name(ceres::TerminationType t) { return ceres::TerminationTypeToString(t); }

}  // namespace

std::array<double, 2> limb_gravity(double mass_kg, double com_distance_m, double q_horizontal_rad, int sign) {
  const double g = sign * mass_kg * 9.81 * com_distance_m;
  return {g * std::cos(q_horizontal_rad), g * std::sin(q_horizontal_rad)};
}

const std::array<const char*, kN>& muscle_param_names() {
  static const std::array<const char*, kN> names = {
      "tau_iso", "omega_max",    "angle_offset",   "active_angle_scale", "passive_angle_shift",
      "damping", "active_blend", "velocity_blend", "passive_blend"};
  return names;
}

std::string DynamometerFitOptions::validate() const {
  for (int i = 0; i < kN; ++i)
    if (!(prior_sd[i] >= 0)) return std::string("prior SD of ") + muscle_param_names()[i] + " must be >= 0";
  if (!(prior_weight >= 0)) return "prior weight must be >= 0";
  if (!(torque_sd > 0)) return "torque SD must be > 0 N·m";
  if (!(huber >= 0)) return "Huber threshold must be >= 0";
  if (max_iterations < 1) return "max iterations must be >= 1";
  if (!(rank_tolerance > 0 && rank_tolerance < 1)) return "rank tolerance must lie in (0, 1)";
  const auto& b = bounds;
  if (!(b.tau_iso_min > 0 && b.tau_iso_max > b.tau_iso_min) ||
      !(b.omega_max_min > 0 && b.omega_max_max > b.omega_max_min) ||
      !(b.active_angle_scale_min > 0 && b.active_angle_scale_max > b.active_angle_scale_min) ||
      !(b.angle_offset_range > 0 && b.passive_shift_range > 0 && b.damping_max > 0))
    return "parameter bounds must be positive and ordered (min < max)";
  return segments.validate();
}

double pair_torque(const std::array<TorqueMuscleParams, 2>& muscles, double q, double qdot,
                   const std::array<double, 2>& a, double gc, double gs) {
  return TorqueMuscle(muscles[0]).joint_torque(q, qdot, a[0]) + TorqueMuscle(muscles[1]).joint_torque(q, qdot, a[1]) +
         gc * std::cos(q) + gs * std::sin(q);
}

namespace {

/// One torque sample of a repetition, with the activations of its active muscle.
struct Sample {
  double q, qdot, tau;
  std::array<double, 2> a;
  int active;
};

/// The estimate: the pair's parameter arrays (x, started at x0), the gravity
/// terms g, which parameters each muscle fits, and their prior SDs and
/// typical scales (for the priors and the rank check).
struct FitState {
  std::array<TorqueMuscle, 2> muscles;
  std::array<TorqueMuscle::Params, 2> x, x0;
  std::array<double, 2> g;
  std::array<std::array<bool, kN>, 2> fit{};
  std::array<std::array<double, kN>, 2> prior_abs{}, scale{};
};

FitState initial_state(const std::array<TorqueMuscleParams, 2>& start, const DynamometerFitOptions& o) {
  FitState f{{TorqueMuscle(start[0]), TorqueMuscle(start[1])}, {}, {}, {o.gravity_cos, o.gravity_sin}};
  f.x = {f.muscles[0].param_array(), f.muscles[1].param_array()};
  f.x0 = f.x;
  // Which parameters each muscle fits: ΔP, β and λP act only through a passive curve.
  for (int m = 0; m < 2; ++m) {
    f.fit[m] = o.fit;
    if (f.muscles[m].passive_curve().empty())
      for (int i : {P::kPassiveAngleShift, P::kDamping, P::kPassiveBlend}) f.fit[m][i] = false;
  }
  return f;
}

/// The samples of every repetition of each session's kind, each repetition
/// assigned to the muscle whose sign its median active torque has.
std::vector<Sample> collect_samples(const std::array<TorqueMuscleParams, 2>& start,
                                    const std::vector<SessionInput>& sessions, const DynamometerFitOptions& o,
                                    DynamometerFitSummary& res) {
  const std::array<double, 2> g = {o.gravity_cos, o.gravity_sin};
  std::vector<Sample> samples;
  for (std::size_t si = 0; si < sessions.size(); ++si) {
    const DynamometerSession& s = sessions[si].session;
    for (const Repetition& rep : segment_repetitions(s, o.segments)) {
      RepetitionFit rf;
      rf.session = static_cast<int>(si);
      rf.rep = rep;
      const SessionKind kind = sessions[si].kind;
      if ((kind == SessionKind::Isometric) != (rep.direction == 0)) continue;
      if (kind != SessionKind::Passive) {
        std::vector<double> t;
        for (long k = rep.begin; k < rep.end; ++k)
          t.push_back(s.tau[k] - g[0] * std::cos(s.q[k]) - g[1] * std::sin(s.q[k]));
        std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
        const int sign = t[t.size() / 2] >= 0 ? 1 : -1;
        rf.active_muscle = start[0].torque_sign == sign ? 0 : 1;
      }
      for (long k = rep.begin; k < rep.end; ++k) {
        Sample smp{s.q[k], s.qdot[k], s.tau[k], {0.0, 0.0}, rf.active_muscle};
        if (rf.active_muscle >= 0) smp.a[rf.active_muscle] = 1.0;
        samples.push_back(smp);
      }
      res.repetitions.push_back(rf);
    }
  }
  return samples;
}

/// One isokinetic speed cannot separate τiso from ωmax: say so.
void warn_single_speed(const DynamometerFitOptions& o, DynamometerFitSummary& res) {
  double lo = 1e300, hi = 0;
  for (const auto& r : res.repetitions)
    if (r.active_muscle >= 0 && r.rep.direction != 0) lo = std::min(lo, r.rep.speed), hi = std::max(hi, r.rep.speed);
  if (o.fit[P::kOmegaMax] && hi > 0 && hi < 1.2 * lo)
    res.warnings.push_back("all isokinetic repetitions are at one speed (" + std::to_string(lo) + " to " +
                           std::to_string(hi) +
                           " rad/s): omega_max cannot be separated from tau_iso; fix "
                           "omega_max or add sessions at other speeds");
  else if (!o.fit[P::kOmegaMax] && hi > 0 && hi < 1.2 * lo)
    res.warnings.push_back(
        "all isokinetic repetitions are at one speed: tau_iso is determined given the fixed "
        "omega_max");
}

/// Each muscle's prior residual, fixed parameters (a subset manifold) and bounds.
void add_priors_and_bounds(const DynamometerFitOptions& o, FitState& f, ceres::Problem& problem) {
  for (int m = 0; m < 2; ++m) {
    std::array<double, kN> w{};
    for (int i = 0; i < kN; ++i) {
      const bool relative = i == P::kTauIso || i == P::kOmegaMax;
      f.prior_abs[m][i] = o.prior_sd[i] * (relative ? std::abs(f.x0[m][i]) : 1.0);
      f.scale[m][i] = f.prior_abs[m][i] > 0 ? f.prior_abs[m][i] : (relative ? 0.3 * std::abs(f.x0[m][i]) : 0.2);
      if (f.fit[m][i] && f.prior_abs[m][i] > 0 && o.prior_weight > 0)
        w[i] = std::sqrt(o.prior_weight) / f.prior_abs[m][i];
    }
    problem.AddResidualBlock(new PriorCost(f.x0[m], w), nullptr, f.x[m].data());
    std::vector<int> fixed;
    for (int i = 0; i < kN; ++i)
      if (!f.fit[m][i]) fixed.push_back(i);
    if (static_cast<int>(fixed.size()) == kN)
      problem.SetParameterBlockConstant(f.x[m].data());
    else if (!fixed.empty())
      problem.SetManifold(f.x[m].data(), new ceres::SubsetManifold(kN, fixed));
    const auto& b = o.bounds;
    auto bound = [&](int i, double lo, double hi) {
      if (!f.fit[m][i]) return;
      problem.SetParameterLowerBound(f.x[m].data(), i, lo);
      problem.SetParameterUpperBound(f.x[m].data(), i, hi);
    };
    bound(P::kTauIso, b.tau_iso_min, b.tau_iso_max);
    bound(P::kOmegaMax, b.omega_max_min, b.omega_max_max);
    bound(P::kAngleOffset, f.x0[m][P::kAngleOffset] - b.angle_offset_range,
          f.x0[m][P::kAngleOffset] + b.angle_offset_range);
    bound(P::kActiveAngleScale, b.active_angle_scale_min, b.active_angle_scale_max);
    bound(P::kPassiveAngleShift, f.x0[m][P::kPassiveAngleShift] - b.passive_shift_range,
          f.x0[m][P::kPassiveAngleShift] + b.passive_shift_range);
    bound(P::kDamping, 0.0, b.damping_max);
    for (int i : {P::kActiveBlend, P::kVelocityBlend, P::kPassiveBlend}) bound(i, 0.0, 1.0);
  }
}

/// Runs Ceres and records its own account in res.summary; throws on FAILURE.
void solve(const std::array<TorqueMuscleParams, 2>& start, const DynamometerFitOptions& o, ceres::Problem& problem,
           DynamometerFitSummary& res) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.num_threads = 1;
  ceres::Solver::Summary cs;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(so, &problem, &cs);
  res.summary.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.summary.status = termination_name(cs.termination_type);
  res.summary.message = cs.message;
  res.summary.converged = cs.termination_type == ceres::CONVERGENCE;
  res.summary.iterations = static_cast<int>(cs.iterations.size()) - 1;
  res.summary.initial_cost = cs.initial_cost;
  res.summary.final_cost = cs.final_cost;
  res.summary.brief = cs.BriefReport();
  if (cs.termination_type == ceres::FAILURE)
    throw NumericalError("dynamometer fit of '" + start[0].name + "'/'" + start[1].name + "': Ceres failed (" +
                         cs.message + ")");
  if (!res.summary.converged)
    res.warnings.push_back("Ceres did not report convergence: " + res.summary.status + " (" + cs.message + ")");
}

/// RMS residuals [N·m] overall and per active muscle, and the peaks; returns Σ r².
double residual_statistics(const std::vector<Sample>& samples, const FitState& f, DynamometerFitSummary& res) {
  double ss = 0;
  std::array<double, 2> ss_m{}, n_m{};
  for (const Sample& smp : samples) {
    const double r = f.muscles[0].joint_torque(f.x[0].data(), smp.q, smp.qdot, smp.a[0]) +
                     f.muscles[1].joint_torque(f.x[1].data(), smp.q, smp.qdot, smp.a[1]) + f.g[0] * std::cos(smp.q) +
                     f.g[1] * std::sin(smp.q) - smp.tau;
    ss += r * r;
    res.peak_torque_Nm = std::max(res.peak_torque_Nm, std::abs(smp.tau));
    if (smp.active >= 0) {
      ss_m[smp.active] += r * r;
      n_m[smp.active] += 1;
      res.peak_by_muscle[smp.active] = std::max(res.peak_by_muscle[smp.active], std::abs(smp.tau));
    }
  }
  const long n_data = static_cast<long>(samples.size());
  res.samples = n_data;
  res.rms_Nm = std::sqrt(ss / static_cast<double>(std::max<long>(n_data, 1)));
  for (int m = 0; m < 2; ++m) res.rms_by_muscle[m] = n_m[m] > 0 ? std::sqrt(ss_m[m] / n_m[m]) : 0;
  return ss;
}

/// Identifiability and standard errors (identify/fit_uncertainty.hpp). The
/// residual spread is the data's own noise if larger than torque_sd, and
/// correlated (filtered) samples inflate it further. Throws NumericalError for
/// a parameter the data do not determine.
detail::FitUncertainty uncertainty(const std::array<TorqueMuscleParams, 2>& start,
                                   const std::vector<SessionInput>& sessions, const DynamometerFitOptions& o,
                                   FitState& f, ceres::Problem& problem,
                                   const std::vector<ceres::ResidualBlockId>& data_ids, double ss,
                                   DynamometerFitSummary& res) {
  const bool fit_gravity = o.gravity == GravitySource::Fit;
  std::vector<detail::FreeParameter> cols;
  for (int m = 0; m < 2; ++m)
    for (int i = 0; i < kN; ++i)
      if (f.fit[m][i])
        cols.push_back({f.x[m].data(), i, f.scale[m][i],
                        o.prior_weight > 0 ? f.prior_abs[m][i] / std::sqrt(o.prior_weight) : 0.0,
                        start[m].name + "." + muscle_param_names()[i]});
  if (fit_gravity)
    for (int i = 0; i < 2; ++i) cols.push_back({f.g.data(), i, 10.0, 0.0, i == 0 ? "gravity_cos" : "gravity_sin"});
  const int nc = static_cast<int>(cols.size());
  const double dof = std::max<double>(1.0, static_cast<double>(res.samples - nc));
  const double chi2_red = ss / (o.torque_sd * o.torque_sd) / dof;
  double correlation = 1.0;
  for (const auto& s : sessions)
    if (s.session.filter_hz > 0) correlation = std::max(correlation, s.session.rate_hz / (2.0 * s.session.filter_hz));
  detail::FitUncertaintyOptions uo;
  uo.residual_sd = o.torque_sd;
  uo.se_factor = std::sqrt(std::max(1.0, chi2_red) * correlation);
  uo.rank_tolerance = o.rank_tolerance;
  uo.context = "dynamometer fit";
  detail::FitUncertainty u = detail::fit_uncertainty(problem, data_ids, cols, uo);
  if (!u.undetermined_without_prior.empty())
    throw NumericalError("dynamometer fit: the data do not determine " + u.undetermined_without_prior +
                         " (rank-deficient or ill-conditioned Jacobian); fix these parameters or give them a prior" +
                         (fit_gravity ? " (gravity needs a passive session)" : ""));
  if (!u.from_prior.empty()) res.warnings.push_back("determined mostly by the priors, not the data: " + u.from_prior);
  return u;
}

/// A session whose torque has no content (peak |τ| below 1 N·m, far below
/// any joint's strength) would be "fitted" by the priors alone: refuse it.
void require_torque_content(const std::vector<SessionInput>& sessions, const std::vector<Sample>& samples) {
  double peak = 0;
  for (const Sample& s : samples) peak = std::max(peak, std::abs(s.tau));
  if (peak < 1.0)
    throw InputError(sessions.front().session.source + ": the torque has no content (largest |torque| " +
                     format_significant(peak, 3) + " N*m over " + std::to_string(samples.size()) +
                     " samples): check the torque channel and torque_unit");
}

/// Strength and speed fitted onto their bounds mean the data cannot be the
/// joint's torque in the stated units (e.g. N·m read as kN·m): a failure,
/// not a fit.
void require_strength_inside_bounds(const DynamometerFitOptions& o, const std::vector<SessionInput>& sessions,
                                    const DynamometerFitSummary& res) {
  for (const FittedValue& v : res.values) {
    if (v.source == "fixed") continue;
    double lo = 0, hi = 0;
    if (v.name == "tau_iso")
      lo = o.bounds.tau_iso_min, hi = o.bounds.tau_iso_max;
    else if (v.name == "omega_max")
      lo = o.bounds.omega_max_min, hi = o.bounds.omega_max_max;
    else
      continue;
    const double tol = 1e-6 * hi;
    if (v.value <= lo + tol || v.value >= hi - tol)
      throw NumericalError(
          sessions.front().session.source + ": " + v.muscle + "." + v.name + " was fitted onto its " +
          (v.value <= lo + tol ? "lower" : "upper") + " bound " + format_number(v.value <= lo + tol ? lo : hi) +
          ": the data do not look like this joint's torque; check torque_unit, the channels and their signs");
  }
}

/// The fitted muscles and every value with its source and standard errors;
/// q0's change moves into θpeak and ΔP so q0 stays the user's convention.
void report_values(const std::array<TorqueMuscleParams, 2>& start, const DynamometerFitOptions& o, const FitState& f,
                   const detail::FitUncertainty& u, DynamometerFitSummary& res) {
  auto covariance = [&](const double* block, int i, int j) {
    const auto it = u.covariance.find(block);
    return it == u.covariance.end() ? 0.0 : it->second(i, j);
  };
  const auto& x = f.x;
  const auto& x0 = f.x0;
  int c = 0;
  for (int m = 0; m < 2; ++m) {
    TorqueMuscleParams p = start[m];
    const double dq0 = p.angle_sign * (x[m][P::kAngleOffset] - x0[m][P::kAngleOffset]);
    p.tau_iso = x[m][P::kTauIso];
    p.omega_max = x[m][P::kOmegaMax];
    p.theta_peak = start[m].theta_peak + dq0;
    p.active_angle_scale = x[m][P::kActiveAngleScale];
    p.passive_angle_shift = x[m][P::kPassiveAngleShift] + dq0;
    p.damping = x[m][P::kDamping];
    p.active_blend = x[m][P::kActiveBlend];
    p.velocity_blend = x[m][P::kVelocityBlend];
    p.passive_blend = x[m][P::kPassiveBlend];
    res.muscles[m] = p;
    for (int i = 0; i < kN; ++i) {
      FittedValue v;
      v.muscle = start[m].name;
      v.name = muscle_param_names()[i];
      v.start = x0[m][i];
      v.value = x[m][i];
      const bool fitted = f.fit[m][i];
      v.source = fitted ? u.source[c] : "fixed";
      v.identifiable = !fitted || !u.rank_deficient[c];
      v.test = fitted ? u.test[c] : "";
      v.se = fitted ? u.se[c] : 0.0;
      v.data_se = fitted ? u.data_se[c] : 0.0;
      if (i == P::kAngleOffset) {  // reported as the peak angle
        v.name = "theta_peak";
        v.start = start[m].theta_peak;
        v.value = p.theta_peak;
      } else if (i == P::kPassiveAngleShift) {
        v.start = start[m].passive_angle_shift;
        v.value = p.passive_angle_shift;
        const double* b = x[m].data();
        const double var = covariance(b, i, i) + covariance(b, P::kAngleOffset, P::kAngleOffset) +
                           2 * p.angle_sign * covariance(b, i, P::kAngleOffset);
        if (fitted) v.se = std::sqrt(std::max(0.0, var));
      }
      if (fitted) ++c;
      res.values.push_back(v);
    }
  }
  const bool fit_gravity = o.gravity == GravitySource::Fit;
  res.gravity_cos = f.g[0];
  res.gravity_sin = f.g[1];
  for (int i = 0; i < 2; ++i) {
    FittedValue v;
    v.muscle = "gravity";
    v.name = i == 0 ? "gravity_cos" : "gravity_sin";
    v.start = i == 0 ? o.gravity_cos : o.gravity_sin;
    v.value = f.g[i];
    v.source = fit_gravity ? u.source[c] : "fixed";
    v.identifiable = !fit_gravity || !u.rank_deficient[c];
    v.test = fit_gravity ? u.test[c] : "";
    v.se = fit_gravity ? u.se[c] : 0.0;
    v.data_se = fit_gravity ? u.data_se[c] : 0.0;
    if (fit_gravity) ++c;
    res.values.push_back(v);
  }
}

}  // namespace

DynamometerFitSummary fit_dynamometer(const std::array<TorqueMuscleParams, 2>& start,
                                      const std::vector<SessionInput>& sessions, const DynamometerFitOptions& o) {
  if (const std::string m = o.validate(); !m.empty()) throw InputError("dynamometer fit options: " + m);
  if (sessions.empty()) throw InputError("dynamometer fit: no sessions given");
  if (start[0].torque_sign == start[1].torque_sign)
    throw InputError("dynamometer fit: muscles '" + start[0].name + "' and '" + start[1].name +
                     "' have the same torque sign; a pair needs one of each");
  FitState f = initial_state(start, o);
  DynamometerFitSummary res;
  const std::vector<Sample> samples = collect_samples(start, sessions, o, res);
  warn_single_speed(o, res);
  if (samples.empty())
    throw InputError(sessions.front().session.source + ": no samples to fit (no repetition of the session's kind)");
  require_torque_content(sessions, samples);

  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  std::unique_ptr<ceres::LossFunction> loss;
  if (o.huber > 0) loss = std::make_unique<ceres::HuberLoss>(o.huber);
  std::vector<ceres::ResidualBlockId> data_ids;
  for (const Sample& smp : samples) {
    auto* c = new ceres::AutoDiffCostFunction<SampleCost, 1, kN, kN, 2>(
        new SampleCost{&f.muscles[0], &f.muscles[1], smp.q, smp.qdot, smp.tau, smp.a[0], smp.a[1], 1.0 / o.torque_sd});
    data_ids.push_back(problem.AddResidualBlock(c, loss.get(), f.x[0].data(), f.x[1].data(), f.g.data()));
  }
  add_priors_and_bounds(o, f, problem);
  if (o.gravity != GravitySource::Fit) problem.SetParameterBlockConstant(f.g.data());

  solve(start, o, problem, res);
  const double ss = residual_statistics(samples, f, res);
  const detail::FitUncertainty u = uncertainty(start, sessions, o, f, problem, data_ids, ss, res);
  report_values(start, o, f, u, res);
  require_strength_inside_bounds(o, sessions, res);
  for (int m = 0; m < 2; ++m) TorqueMuscle check(res.muscles[m]);  // throws ModelError if the fit left the valid set
  return res;
}

}  // namespace bodytwin::identify
