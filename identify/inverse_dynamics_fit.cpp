#include "identify/inverse_dynamics_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "identify/fit_uncertainty.hpp"
#include "identify/prior_cost.hpp"

namespace bodytwin::identify {
namespace {

using P = TorqueMuscle::Param;
constexpr int kN = TorqueMuscle::kNumParams;

/// Bound violations of the agonist's required activation at one sample.
struct ActivationBoundCost {
  const TorqueMuscle* ago;
  const TorqueMuscle* ant;
  double q, qdot, tau, a_max;
  const double* penalty;
  template <typename T>
  bool operator()(const T* pg, const T* pa, T* r) const {
    const T tq(q), tqd(qdot), zero(0.0), one(1.0);
    const T base = ago->joint_torque(pg, tq, tqd, zero) + ant->joint_torque(pa, tq, tqd, zero);
    const T gain = ago->joint_torque(pg, tq, tqd, one) - ago->joint_torque(pg, tq, tqd, zero);
    const T a = (T(tau) - base) / gain;
    const T over = a - T(a_max);
    r[0] = over > zero ? T(*penalty) * over : zero;
    r[1] = a < zero ? -T(*penalty) * a : zero;
    return true;
  }
};

/// A sample near the agonist's capacity taken as an equality: the capacity
/// τ_ago(a_max) + τ_ant(0) equals the required torque up to torque_sd.
struct CapacityCost {
  const TorqueMuscle* ago;
  const TorqueMuscle* ant;
  double q, qdot, tau, a_max, inv_sd;
  template <typename T>
  bool operator()(const T* pg, const T* pa, T* r) const {
    const T tq(q), tqd(qdot);
    r[0] = (ago->joint_torque(pg, tq, tqd, T(a_max)) + ant->joint_torque(pa, tq, tqd, T(0.0)) - T(tau)) * T(inv_sd);
    return true;
  }
};

struct Sample {
  double q, qdot, tau;
  int agonist;
};

double activation_of(const std::array<TorqueMuscle, 2>& m, const Sample& s, double min_gain) {
  const int g = s.agonist;
  const double base = m[g].joint_torque(s.q, s.qdot, 0.0) + m[1 - g].joint_torque(s.q, s.qdot, 0.0);
  const double gain = m[g].joint_torque(s.q, s.qdot, 1.0) - m[g].joint_torque(s.q, s.qdot, 0.0);
  if (!(std::abs(gain) > min_gain * m[g].params().tau_iso)) return std::numeric_limits<double>::quiet_NaN();
  return (s.tau - base) / gain;
}

}  // namespace

Eigen::MatrixXd read_numeric_csv(const std::string& path) {
  const std::string text = read_file(path);
  std::vector<std::vector<double>> rows;
  const auto lines = textio::split_lines(text);
  for (std::size_t l = 0; l < lines.size(); ++l) {
    if (textio::trim(lines[l]).empty()) continue;
    std::vector<double> row;
    for (auto cell : textio::split_cells(lines[l], ',')) {
      double v = 0;
      if (textio::parse_cell(textio::trim(cell), v) != textio::CellKind::Number || !std::isfinite(v))
        throw InputError(path + ": line " + std::to_string(l + 1) + ": '" + std::string(textio::trim(cell)) +
                         "' is not a finite number");
      row.push_back(v);
    }
    if (!rows.empty() && row.size() != rows.front().size())
      throw InputError(path + ": line " + std::to_string(l + 1) + " has " + std::to_string(row.size()) +
                       " values, the first row " + std::to_string(rows.front().size()));
    rows.push_back(std::move(row));
  }
  if (rows.empty()) throw InputError(path + ": no numbers; expected comma-separated rows");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.front().size()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) m(i, j) = rows[i][j];
  return m;
}

MotionTrial read_lifting2017_trial(const std::string& dir, const std::string& name) {
  MotionTrial t;
  t.source = dir + "/{q,qDot,tau,time}_" + name + ".csv";
  t.q = read_numeric_csv(dir + "/q_" + name + ".csv");
  t.qdot = read_numeric_csv(dir + "/qDot_" + name + ".csv");
  t.tau = read_numeric_csv(dir + "/tau_" + name + ".csv");
  const Eigen::MatrixXd time = read_numeric_csv(dir + "/time_" + name + ".csv");
  if (t.qdot.rows() != t.q.rows() || t.tau.rows() != t.q.rows() || time.rows() != t.q.rows() ||
      t.qdot.cols() != t.q.cols() || t.tau.cols() != t.q.cols() || time.cols() != 1)
    throw InputError(t.source + ": q, qDot, tau and time must have the same rows (and q, qDot, tau the same columns)");
  t.time = time.col(0);
  return t;
}

std::string InverseDynamicsFitOptions::validate() const {
  if (!(max_activation > 0 && max_activation <= 1)) return "max activation must lie in (0, 1]";
  if (!(prior_weight >= 0)) return "prior weight must be >= 0";
  if (!(tau_iso_prior_sd > 0 && active_scale_prior_sd > 0 && passive_shift_prior_sd > 0))
    return "prior SDs must be > 0";
  if (!(penalty > 0) || rounds < 1) return "penalty must be > 0 and rounds >= 1";
  if (!(min_gain > 0)) return "min gain must be > 0";
  if (!(torque_sd > 0)) return "torque SD must be > 0 N·m";
  if (!(capacity_band >= 0 && capacity_band < max_activation)) return "capacity band must lie in [0, max activation)";
  if (!(rank_tolerance > 0 && rank_tolerance < 1)) return "rank tolerance must lie in (0, 1)";
  return "";
}

double required_activation(const std::array<TorqueMuscle, 2>& m, double q, double qdot, double tau) {
  const Sample s{q, qdot, tau, m[0].params().torque_sign == (tau >= 0 ? 1 : -1) ? 0 : 1};
  return activation_of(m, s, 1e-3);
}

namespace {

/// The estimate: the pair (x, started at x0), the free entries of each muscle
/// with their prior SDs (τiso relative to the population value) and the
/// prior weight's square root.
struct IdState {
  std::array<TorqueMuscle, 2> muscles;
  std::array<TorqueMuscle::Params, 2> x, x0;
  std::array<std::vector<std::pair<int, double>>, 2> priors;
  double w = 1;
};

IdState initial_state(const std::array<TorqueMuscleParams, 2>& start, const InverseDynamicsFitOptions& o) {
  IdState f{{TorqueMuscle(start[0]), TorqueMuscle(start[1])}, {}, {}, {}, std::sqrt(o.prior_weight)};
  f.x = {f.muscles[0].param_array(), f.muscles[1].param_array()};
  f.x0 = f.x;
  for (int m = 0; m < 2; ++m) {
    f.priors[m] = {{P::kTauIso, o.tau_iso_prior_sd * f.x0[m][P::kTauIso]}};
    if (o.fit_active_scale) f.priors[m].push_back({P::kActiveAngleScale, o.active_scale_prior_sd});
    if (o.fit_passive_shift && !f.muscles[m].passive_curve().empty())
      f.priors[m].push_back({P::kPassiveAngleShift, o.passive_shift_prior_sd});
  }
  return f;
}

/// Every frame of every trial at `dof`, assigned to the muscle whose torque sign it has.
std::vector<Sample> collect_samples(const std::array<TorqueMuscleParams, 2>& start,
                                    const std::vector<MotionTrial>& trials, int dof) {
  std::vector<Sample> samples;
  for (const MotionTrial& t : trials) {
    if (dof < 0 || dof >= t.q.cols())
      throw InputError(t.source + ": no DoF column " + std::to_string(dof) + " (the trial has " +
                       std::to_string(t.q.cols()) + ")");
    for (Eigen::Index k = 0; k < t.q.rows(); ++k) {
      const double tau = t.tau(k, dof);
      samples.push_back({t.q(k, dof), t.qdot(k, dof), tau, start[0].torque_sign == (tau >= 0 ? 1 : -1) ? 0 : 1});
    }
  }
  if (samples.empty()) throw InputError("inverse-dynamics fit: no samples");
  return samples;
}

/// Each muscle's parameter block (the entries without a prior held) and its prior residual.
void add_parameter_blocks(IdState& f, ceres::Problem& pr) {
  for (int m = 0; m < 2; ++m) {
    std::vector<int> fixed;
    for (int i = 0; i < kN; ++i)
      if (std::none_of(f.priors[m].begin(), f.priors[m].end(), [&](const auto& p) { return p.first == i; }))
        fixed.push_back(i);
    pr.AddParameterBlock(f.x[m].data(), kN, new ceres::SubsetManifold(kN, fixed));
    std::array<double, kN> weights{};
    for (const auto& [i, sd] : f.priors[m]) weights[i] = f.w / sd;
    pr.AddResidualBlock(new detail::PriorCost(f.x0[m], weights), nullptr, f.x[m].data());
  }
}

/// The pair at the current estimate.
std::array<TorqueMuscle, 2> muscles_at(const std::array<TorqueMuscleParams, 2>& start, const IdState& f) {
  std::array<TorqueMuscle, 2> m = {TorqueMuscle(start[0]), TorqueMuscle(start[1])};
  for (int i = 0; i < 2; ++i) m[i].set_param_array(f.x[i]);
  return m;
}

/// The range of activations the samples need, and how many no activation can produce.
void evaluate_activations(const std::array<TorqueMuscleParams, 2>& start, const IdState& f,
                          const std::vector<Sample>& samples, const InverseDynamicsFitOptions& o,
                          InverseDynamicsFitSummary& res) {
  const std::array<TorqueMuscle, 2> m = muscles_at(start, f);
  res.max_activation = -1e300;
  res.min_activation = 1e300;
  res.unreachable = 0;
  for (const Sample& s : samples) {
    const double a = activation_of(m, s, o.min_gain);
    if (std::isnan(a)) {
      ++res.unreachable;
      continue;
    }
    res.max_activation = std::max(res.max_activation, a);
    res.min_activation = std::min(res.min_activation, a);
  }
}

/// Solves with a penalty on a > a_max, ten times stiffer each round until
/// every activation is within bounds; records Ceres' account of the last solve.
void solve_rounds(const std::array<TorqueMuscleParams, 2>& start, const IdState& f, const std::vector<Sample>& samples,
                  const InverseDynamicsFitOptions& o, ceres::Problem& problem, double& penalty,
                  InverseDynamicsFitSummary& res) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.num_threads = 1;
  auto evaluate = [&] { evaluate_activations(start, f, samples, o, res); };
  ceres::Solver::Summary cs;
  for (res.rounds = 1; res.rounds <= o.rounds; ++res.rounds) {
    const auto t0 = std::chrono::steady_clock::now();
    ceres::Solve(so, &problem, &cs);
    res.summary.solve_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (cs.termination_type == ceres::FAILURE)
      throw NumericalError("inverse-dynamics fit of '" + start[0].name + "'/'" + start[1].name + "': Ceres failed (" +
                           cs.message + ")");
    evaluate();
    if (res.max_activation <= o.max_activation + 1e-6 && res.min_activation >= -1e-6) break;
    penalty *= 10;
  }
  res.rounds = std::min(res.rounds, o.rounds);
  res.summary.status = ceres::TerminationTypeToString(cs.termination_type);
  res.summary.message = cs.message;
  res.summary.converged = cs.termination_type == ceres::CONVERGENCE;
  res.summary.iterations = static_cast<int>(cs.iterations.size()) - 1;
  res.summary.initial_cost = cs.initial_cost;
  res.summary.final_cost = cs.final_cost;
  res.summary.brief = cs.BriefReport();
  if (!res.summary.converged)
    res.warnings.push_back("Ceres did not report convergence: " + res.summary.status + " (" + cs.message + ")");
}

/// Guarantees a <= a_max: τiso up to the smallest value that produces every required torque.
void raise_tau_iso_to_capacity(const std::array<TorqueMuscleParams, 2>& start, IdState& f,
                               const std::vector<Sample>& samples, const InverseDynamicsFitOptions& o,
                               InverseDynamicsFitSummary& res) {
  auto& x = f.x;
  for (int g = 0; g < 2; ++g) {
    const std::array<TorqueMuscle, 2> m = muscles_at(start, f);
    TorqueMuscle::Params unit = x[g];
    unit[P::kTauIso] = 1.0;
    double need = 0;
    for (const Sample& s : samples) {
      if (s.agonist != g || std::isnan(activation_of(m, s, o.min_gain))) continue;
      const double rest = s.tau - m[1 - g].joint_torque(s.q, s.qdot, 0.0);
      const double per_unit = m[g].joint_torque(unit.data(), s.q, s.qdot, o.max_activation);
      if (per_unit * rest > 0) need = std::max(need, rest / per_unit);
    }
    if (need > x[g][P::kTauIso]) {
      res.warnings.push_back(start[g].name + ": tau_iso raised from " + std::to_string(x[g][P::kTauIso]) + " to " +
                             std::to_string(need * (1 + 1e-9)) + " N*m so that a <= a_max everywhere");
      x[g][P::kTauIso] = need * (1 + 1e-9);
      res.tau_iso_raised = true;
    }
  }
}

/// Standard errors: the samples within capacity_band of a_max bind the
/// strength (identify/fit_uncertainty.hpp; the fit's own penalty residuals
/// vanish at the solution and carry no information). Fills `free` with the
/// free parameters in the order of the result's columns.
detail::FitUncertainty uncertainty(const std::array<TorqueMuscleParams, 2>& start, IdState& f,
                                   const std::vector<Sample>& samples, const InverseDynamicsFitOptions& o,
                                   std::vector<detail::FreeParameter>& free, InverseDynamicsFitSummary& res) {
  ceres::Problem uq;
  std::vector<ceres::ResidualBlockId> binding;
  const std::array<TorqueMuscle, 2> m = muscles_at(start, f);
  add_parameter_blocks(f, uq);
  for (const Sample& s : samples) {
    const double a = activation_of(m, s, o.min_gain);
    if (!(a >= o.max_activation - o.capacity_band)) continue;
    const int g = s.agonist;
    binding.push_back(uq.AddResidualBlock(
        new ceres::AutoDiffCostFunction<CapacityCost, 1, kN, kN>(new CapacityCost{
            &f.muscles[g], &f.muscles[1 - g], s.q, s.qdot, s.tau, o.max_activation, 1.0 / o.torque_sd}),
        nullptr, f.x[g].data(), f.x[1 - g].data()));
  }
  res.binding_samples = static_cast<long>(binding.size());
  for (int k = 0; k < 2; ++k)
    for (const auto& [i, sd] : f.priors[k])
      free.push_back(
          {f.x[k].data(), i, sd, o.prior_weight > 0 ? sd / f.w : 0.0, start[k].name + "." + muscle_param_names()[i]});
  detail::FitUncertaintyOptions uo;
  uo.residual_sd = o.torque_sd;
  uo.rank_tolerance = o.rank_tolerance;
  uo.context = "inverse-dynamics fit of '" + start[0].name + "'/'" + start[1].name + "'";
  detail::FitUncertainty u = detail::fit_uncertainty(uq, binding, free, uo);
  std::string unidentified;
  for (std::size_t c = 0; c < free.size(); ++c)
    if (u.rank_deficient[c]) unidentified += (unidentified.empty() ? "" : ", ") + free[c].label;
  if (!unidentified.empty())
    res.warnings.push_back("not separately identifiable from the motion data (" + std::to_string(binding.size()) +
                           " samples near capacity): " + unidentified +
                           "; their values follow the prior and the combination the data determine");
  return u;
}

/// The fitted muscles and every value with its source and standard errors.
void report_values(const std::array<TorqueMuscleParams, 2>& start, const IdState& f,
                   const std::vector<detail::FreeParameter>& free, const detail::FitUncertainty& u,
                   InverseDynamicsFitSummary& res) {
  const auto& x = f.x;
  const auto& x0 = f.x0;
  for (int m = 0; m < 2; ++m) {
    TorqueMuscleParams p = start[m];
    p.tau_iso = x[m][P::kTauIso];
    p.active_angle_scale = x[m][P::kActiveAngleScale];
    p.passive_angle_shift = x[m][P::kPassiveAngleShift];
    res.muscles[m] = p;
    for (int i : {P::kTauIso, P::kActiveAngleScale, P::kPassiveAngleShift}) {
      FittedValue v;
      v.muscle = p.name;
      v.name = muscle_param_names()[i];
      v.start = x0[m][i];
      v.value = x[m][i];
      v.source = "fixed";
      for (std::size_t c = 0; c < free.size(); ++c) {
        if (free[c].block != x[m].data() || free[c].index != i) continue;
        v.source = u.source[c];
        v.identifiable = !u.rank_deficient[c];
        v.test = u.test[c];
        v.data_se = u.data_se[c];
        // The posterior SE (data + prior), as the dynamometer fit reports it;
        // without priors on a poorly determined value no Ceres covariance
        // exists: the data-only SE then (infinite, written as null, when the
        // data leave it undetermined).
        v.se = u.undetermined_without_prior.empty() ? u.se[c] : u.data_se[c];
      }
      res.values.push_back(v);
    }
  }
}

}  // namespace

InverseDynamicsFitSummary fit_inverse_dynamics(const std::array<TorqueMuscleParams, 2>& start,
                                               const std::vector<MotionTrial>& trials, int dof,
                                               const InverseDynamicsFitOptions& o) {
  if (const std::string m = o.validate(); !m.empty()) throw InputError("inverse-dynamics fit options: " + m);
  if (start[0].torque_sign == start[1].torque_sign)
    throw InputError("inverse-dynamics fit: muscles '" + start[0].name + "' and '" + start[1].name +
                     "' have the same torque sign; a pair needs one of each");
  IdState f = initial_state(start, o);
  InverseDynamicsFitSummary res;
  const std::vector<Sample> samples = collect_samples(start, trials, dof);

  ceres::Problem problem;
  double penalty = o.penalty;
  for (const Sample& s : samples) {
    if (std::isnan(activation_of(f.muscles, s, o.min_gain))) continue;  // counted after the fit
    const int g = s.agonist;
    auto* c = new ceres::AutoDiffCostFunction<ActivationBoundCost, 2, kN, kN>(
        new ActivationBoundCost{&f.muscles[g], &f.muscles[1 - g], s.q, s.qdot, s.tau, o.max_activation, &penalty});
    problem.AddResidualBlock(c, nullptr, f.x[g].data(), f.x[1 - g].data());
  }
  add_parameter_blocks(f, problem);
  for (int m = 0; m < 2; ++m) {
    problem.SetParameterLowerBound(f.x[m].data(), P::kTauIso, 0.05 * f.x0[m][P::kTauIso]);
    problem.SetParameterUpperBound(f.x[m].data(), P::kTauIso, 20 * f.x0[m][P::kTauIso]);
    problem.SetParameterLowerBound(f.x[m].data(), P::kActiveAngleScale, 0.3);
    problem.SetParameterUpperBound(f.x[m].data(), P::kActiveAngleScale, 3.0);
  }
  solve_rounds(start, f, samples, o, problem, penalty, res);
  raise_tau_iso_to_capacity(start, f, samples, o, res);
  evaluate_activations(start, f, samples, o, res);
  res.samples = static_cast<long>(samples.size());
  if (res.unreachable > 0)
    res.warnings.push_back(std::to_string(res.unreachable) + " of " + std::to_string(res.samples) +
                           " samples lie where the agonist's active curve is ~0; no strength can produce them");
  if (res.min_activation < -1e-6)
    res.warnings.push_back(
        "passive torque exceeds the required torque somewhere (a = " + std::to_string(res.min_activation) + ")");
  std::vector<detail::FreeParameter> free;
  const detail::FitUncertainty u = uncertainty(start, f, samples, o, free, res);
  report_values(start, f, free, u, res);
  return res;
}

}  // namespace bodytwin::identify
