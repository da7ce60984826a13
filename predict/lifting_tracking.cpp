#include "predict/lifting_tracking.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/scalar.hpp"

namespace bodytwin::predict {

using namespace devices;
using namespace ocp;
namespace {

// Columns of the ik CSV (file comment of lifting_tracking.hpp).
constexpr int kTime = 0, kPelvisTilt = 3, kLumbar = 10, kThoracic = 11;
constexpr int kMinFrames = 10;

/// Measured angles at stage-local node times, tracking and effort residuals.
struct TrackResidual {
  std::shared_ptr<const std::vector<std::array<double, 2>>> measured;  ///< per node
  double h = 0;                                                        ///< [s] interval length
  std::array<int, 2> dofs{};
  double inv_sd = 1;
  double effort = 0;        ///< effort_weight (0: the data problem)
  bool skip_first = false;  ///< node 0 repeats the previous stage's last node
  template <typename T>
  void operator()(const T& t, const T* x, const T* u, const T*, T* r) const {
    const int last = static_cast<int>(measured->size()) - 1;
    const int k = std::clamp(static_cast<int>(std::lround(scalar_value(t) / h)), 0, last);
    const double on = skip_first && k == 0 ? 0.0 : 1.0;
    for (int i = 0; i < 2; ++i) r[i] = on * inv_sd * (x[dofs[i]] - (*measured)[k][i]);
    // Trapezoid weight of the node, so Σ w a² ≈ ∫ a² dt over the stage.
    const double w = std::sqrt(effort * ((k == 0 || k == last) ? h / 2 : h));
    for (int j = 0; j < 4; ++j) r[2 + j] = w * u[j];
  }
};

std::array<double, 2> interpolate(const MeasuredLift& m, double t) {
  const auto it = std::upper_bound(m.time.begin(), m.time.end(), t);
  if (it == m.time.begin()) return m.q.front();
  if (it == m.time.end()) return m.q.back();
  const size_t k = static_cast<size_t>(it - m.time.begin());
  const double r = (t - m.time[k - 1]) / (m.time[k] - m.time[k - 1]);
  return {m.q[k - 1][0] + r * (m.q[k][0] - m.q[k - 1][0]), m.q[k - 1][1] + r * (m.q[k][1] - m.q[k - 1][1])};
}

/// Pause start and lift start [s]: the plateau of the lower-trunk angle (file comment of the header).
std::array<double, 2> detect_phases(const MeasuredLift& m, double plateau) {
  double peak = -kInf;
  for (const auto& q : m.q) peak = std::max(peak, q[0]);
  size_t first = m.q.size(), last = 0;
  for (size_t k = 0; k < m.q.size(); ++k)
    if (m.q[k][0] >= peak - plateau) {
      first = std::min(first, k);
      last = k;
    }
  return {m.time[first], m.time[last]};
}

/// Activations with which the stage dynamics give the measured acceleration
/// `qdd` at state x: the dynamics are affine in the activations (passive
/// torques are off), so per DoF the first drive acting on it takes the
/// needed value, or the opposing drive when that value is negative; clamped
/// to [0, 1].
std::vector<double> activation_guess(const Stage& st, const SagittalLifter& body, const std::array<int, 2>& dofs,
                                     const std::vector<double>& x, const std::array<double, 2>& qdd,
                                     const std::vector<double>& p) {
  const int nu = static_cast<int>(body.drives.size());
  const double* pp = p.empty() ? nullptr : p.data();
  std::vector<double> u(nu, 0.0), xd(x.size()), f0(x.size());
  st.dynamics(0.0, x.data(), u.data(), pp, f0.data());
  std::vector<Eigen::Vector2d> col(nu);
  for (int j = 0; j < nu; ++j) {
    u.assign(nu, 0.0);
    u[j] = 1.0;
    st.dynamics(0.0, x.data(), u.data(), pp, xd.data());
    col[j] = {xd[2 + dofs[0]] - f0[2 + dofs[0]], xd[2 + dofs[1]] - f0[2 + dofs[1]]};
  }
  std::array<int, 2> primary{-1, -1}, opposing{-1, -1};
  for (int j = 0; j < nu; ++j)
    for (int i = 0; i < 2; ++i)
      if (body.drives[j].dof == dofs[i]) (primary[i] < 0 ? primary[i] : opposing[i]) = j;
  u.assign(nu, 0.0);
  if (primary[0] < 0 || primary[1] < 0) return u;
  Eigen::Matrix2d B;
  B << col[primary[0]], col[primary[1]];
  const Eigen::Vector2d need(qdd[0] - f0[2 + dofs[0]], qdd[1] - f0[2 + dofs[1]]);
  const Eigen::Vector2d v = B.fullPivLu().solve(need);
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(v[i])) continue;
    if (v[i] >= 0 || opposing[i] < 0) {
      u[primary[i]] = std::clamp(v[i], 0.0, 1.0);
    } else {  // the opposing drive's column is the primary's times a negative ratio
      const double r = col[opposing[i]].dot(col[primary[i]]) / std::max(1e-12, col[primary[i]].squaredNorm());
      if (r < 0) u[opposing[i]] = std::clamp(v[i] / r, 0.0, 1.0);
    }
  }
  return u;
}

}  // namespace

MeasuredLift parse_lifting_ik(const std::string& text, const std::string& where) {
  MeasuredLift out;
  out.source = where;
  std::istringstream in(text);
  std::string line;
  std::array<double, 2> first{};
  int row = 0;
  double t0 = 0;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    ++row;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const std::string ctx = "row " + std::to_string(row) + " column " + std::to_string(v.size());
      size_t used = 0;
      double x = 0;
      try {
        x = std::stod(cell, &used);
      } catch (const std::exception&) {
        throw ParseError(where,
                         ctx + ": '" + cell + "' is not a number (expected the study's ik CSV: time, 18 coordinates)");
      }
      if (cell.find_first_not_of(" \t\r", used) != std::string::npos || !std::isfinite(x))
        throw ParseError(where, ctx + ": '" + cell + "' is not a finite number");
      v.push_back(x);
    }
    if (static_cast<int>(v.size()) <= kThoracic) {
      const int miss = static_cast<int>(v.size());
      const char* what = miss == 0             ? "time [s]"
                         : miss <= kPelvisTilt ? "pelvis"
                         : miss <= kLumbar     ? "leg/lumbar"
                                               : "thoracic";
      throw ParseError(where, "row " + std::to_string(row) + " has " + std::to_string(miss) + " columns; column " +
                                  std::to_string(miss) + " (" + what +
                                  ") is missing: need time + at least 11 coordinates (the study's ik CSV)");
    }
    const std::array<double, 2> q{v[kPelvisTilt] + v[kLumbar], v[kThoracic]};
    if (row == 1) {
      first = q;
      t0 = v[kTime];
    } else if (!(v[kTime] > t0 + out.time.back())) {
      throw ParseError(where, "row " + std::to_string(row) + ": time " + std::to_string(v[kTime]) +
                                  " s does not increase; rows must be frames in time order");
    }
    out.time.push_back(v[kTime] - t0);
    out.q.push_back({q[0] - first[0], q[1] - first[1]});
  }
  if (row < kMinFrames)
    throw ParseError(where,
                     "has " + std::to_string(row) + " frames; a lift needs at least " + std::to_string(kMinFrames));
  return out;
}

MeasuredLift read_lifting_ik(const std::string& path) { return parse_lifting_ik(read_file(path), path); }

std::string LiftingTrackingOptions::validate() const {
  if (!(angle_sd > 0)) return "lifting tracking: angle_sd must be > 0 rad";
  if (!(effort_weight >= 0) || !std::isfinite(effort_weight)) return "lifting tracking: effort_weight must be >= 0";
  if (!(plateau > 0)) return "lifting tracking: plateau must be > 0 rad";
  if (const std::string bad = lifting.validate(); !bad.empty()) return "lifting tracking: " + bad;
  for (const auto& s : strength)
    if (!(s.value > 0) || (s.optimise && !(s.lower > 0 && s.lower <= s.value && s.value <= s.upper)))
      return "lifting tracking: a strength scale needs value > 0 within bounds 0 < lower <= value <= upper";
  if (std::isnan(phases[0]) != std::isnan(phases[1]))
    return "lifting tracking: give both phases (pause and lift start) or neither";
  return "";
}

LiftingTrackingTask lifting_tracking_task(const SagittalLifter& body_in, const MeasuredLift& m,
                                          const LiftingTrackingOptions& o) {
  if (const std::string msg = o.validate(); !msg.empty()) throw InputError(msg);
  if (m.time.size() < static_cast<size_t>(kMinFrames) || m.q.size() != m.time.size())
    throw InputError("lifting tracking: motion '" + m.source + "' has too few frames");
  const std::array<double, 2> ph = std::isnan(o.phases[0]) ? detect_phases(m, o.plateau) : o.phases;
  const double end = m.time.back();
  LiftingTrackingTask task;
  task.durations = {ph[0], ph[1] - ph[0], end - ph[1]};
  const double min_stage = 2 * end / static_cast<double>(m.time.size() - 1);
  for (int k = 0; k < 3; ++k)
    if (!(task.durations[k] >= min_stage))
      throw InputError("lifting tracking: motion '" + m.source + "': stage " + std::to_string(k) +
                       " (bend/pause/lift) would last " + std::to_string(task.durations[k]) +
                       " s; the pause was not found, give the phases explicitly");

  LiftingOptions lo = o.lifting;
  lo.durations = task.durations;
  // Parameters: the exo's free design values first (as lifting_task numbers
  // them), then the free strength scales.
  SagittalLifter body = body_in;
  const int np_exo = lifting_task(body, lo, o.exo).problem.np();
  std::vector<int> free_strength;
  for (size_t j = 0; j < body.drives.size() && j < o.strength.size(); ++j) {
    body.drives[j].strength = o.strength[j];
    if (o.strength[j].optimise) {
      body.drives[j].strength.index = np_exo + static_cast<int>(free_strength.size());
      free_strength.push_back(static_cast<int>(j));
    }
  }
  LiftingTask lt = lifting_task(body, lo, o.exo);
  Problem& pb = lt.problem;
  task.exo = lt.exo;
  pb.parameter_scale.resize(pb.np(), 1.0);
  for (int c = 0; c < pb.np(); ++c) {
    const double range = pb.p_upper[c] - pb.p_lower[c];
    const bool angle = pb.parameter_names[c].find("angle") != std::string::npos;
    task.relevance.push_back(angle ? 0.5 : std::isfinite(range) ? range / 4 : 1.0);
  }
  for (int j : free_strength) {
    const DesignValue& s = o.strength[j];
    pb.parameter_names.push_back(pb.control_names[j] + ".strength");
    pb.p_lower.push_back(s.lower);
    pb.p_upper.push_back(s.upper);
    pb.parameter_scale.push_back(1.0);
    task.relevance.push_back(1.0);
  }
  std::vector<double> p0;
  for (const auto& [name, v] : task.exo.design_values())
    if (v->optimise) p0.push_back(v->value);
  for (int j : free_strength) p0.push_back(o.strength[j].value);

  pb.point_constraints.clear();
  pb.node_bounds.clear();
  const std::array<int, 2> dofs{body.lumbar, body.thoracic};
  task.dofs = dofs;
  double t0 = 0;
  for (int s = 0; s < 3; ++s) {
    Stage& st = pb.stages[s];
    st.lagrange = NodeFunction();
    st.path.clear();
    // The measured bend goes beyond the lifting task's bounds (1.66 rad in stoop1).
    for (int i = 0; i < 2; ++i) {
      st.x_lower[i] = -1.0;
      st.x_upper[i] = 2.5;
      st.x_lower[2 + i] = -10.0;
      st.x_upper[2 + i] = 10.0;
    }
    auto measured = std::make_shared<std::vector<std::array<double, 2>>>();
    const double h = st.duration / st.intervals;
    for (int k = 0; k <= st.intervals; ++k) measured->push_back(interpolate(m, t0 + k * h));
    task.measured_at_nodes.push_back(*measured);
    task.tracking_residuals += 2 * (st.intervals + (s == 0 ? 1 : 0));
    TrackResidual r{measured, h, dofs, 1.0 / o.angle_sd, o.effort_weight, s > 0};
    st.residual = NodeFunction(6, r);
    t0 += st.duration;
  }
  task.data_problem = pb;
  for (int s = 0; s < 3; ++s) {
    TrackResidual r{std::make_shared<std::vector<std::array<double, 2>>>(task.measured_at_nodes[s]),
                    pb.stages[s].duration / pb.stages[s].intervals,
                    dofs,
                    1.0 / o.angle_sd,
                    0.0,
                    s > 0};
    task.data_problem.stages[s].residual = NodeFunction(6, r);
  }
  task.problem = std::move(pb);

  // Guess: measured angles, central-difference velocities, and the
  // activations that reproduce the measured acceleration (differences over
  // ±kSmooth, so that frame-to-frame noise does not dominate).
  constexpr double kSmooth = 0.05;  // [s]
  InitialGuess& g = task.guess;
  g.parameters = p0;
  const size_t nf = m.time.size();
  for (size_t k = 0; k < nf; ++k) {
    const double t = m.time[k];
    const std::array<double, 2> a = interpolate(m, t - kSmooth), b = interpolate(m, t + kSmooth);
    std::vector<double> x(4);
    std::array<double, 2> qdd{};
    for (int i = 0; i < 2; ++i) {
      x[dofs[i]] = m.q[k][i];
      x[2 + dofs[i]] = (b[i] - a[i]) / (2 * kSmooth);
      qdd[i] = (b[i] - 2 * m.q[k][i] + a[i]) / (kSmooth * kSmooth);
    }
    const int stage = t < task.durations[0] ? 0 : t < task.durations[0] + task.durations[1] ? 1 : 2;
    g.sample_time.push_back(t);
    g.sample_states.push_back(x);
    g.sample_controls.push_back(activation_guess(task.problem.stages[stage], body, dofs, x, qdd, p0));
  }
  return task;
}

std::array<double, 2> tracking_rms(const LiftingTrackingTask& task, const Solution& sol) {
  std::array<double, 2> sum{0, 0};
  int count = 0;
  const std::array<int, 2>& dofs = task.dofs;
  for (size_t s = 0; s < sol.stages.size() && s < task.measured_at_nodes.size(); ++s)
    for (size_t k = s == 0 ? 0 : 1; k < sol.stages[s].states.size(); ++k) {
      for (int i = 0; i < 2; ++i)
        sum[i] += std::pow(sol.stages[s].states[k][dofs[i]] - task.measured_at_nodes[s][k][i], 2);
      ++count;
    }
  return {std::sqrt(sum[0] / std::max(1, count)), std::sqrt(sum[1] / std::max(1, count))};
}

TrackingSummary fit_lifting_tracking(const LiftingTrackingTask& task, const SolverOptions& options) {
  TrackingSummary fit;
  fit.solution = solve(task.problem, options, task.guess);
  fit.rms = tracking_rms(task, fit.solution);
  if (fit.solution.summary.converged())
    fit.uncertainty = parameter_uncertainty(task.problem, task.data_problem, fit.solution, task.tracking_residuals,
                                            task.relevance, options.integrator);
  return fit;
}

}  // namespace bodytwin::predict
