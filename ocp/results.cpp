// Solution extraction, post-solve diagnosis and the results files.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/format.hpp"
#include "ocp/solver.hpp"
#include "ocp/transcription.hpp"

namespace bodytwin::ocp {
namespace {

std::string fmt(double v) { return format_significant(v, 10); }

/// Distance of g from [lo, hi] (0 inside).
double violation(double g, double lo, double hi) { return std::max({lo - g, g - hi, 0.0}); }

}  // namespace

const char* to_string(Status s) {
  switch (s) {
    case Status::Optimal:
      return "optimal";
    case Status::Acceptable:
      return "acceptable";
    case Status::Infeasible:
      return "infeasible";
    case Status::MaxIterations:
      return "max_iterations";
    case Status::WallTimeLimit:
      return "wall_time_limit";
    case Status::SmallStep:
      return "small_step";
    case Status::Diverging:
      return "diverging";
    case Status::RestorationFailed:
      return "restoration_failed";
    case Status::EvaluationError:
      return "evaluation_error";
    case Status::InvalidProblem:
      return "invalid_problem";
    case Status::SolverError:
      return "solver_error";
  }
  return "unknown";
}

std::string Summary::brief() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s (IPOPT %s): %d iterations, objective %.10g, max violation %.3g, %.3f s",
                to_string(status), ipopt_status.c_str(), iterations, objective, constraint_violation, wall_time);
  return buf;
}

const char* to_string(HessianApproximation h) {
  switch (h) {
    case HessianApproximation::LimitedMemory:
      return "lbfgs";
    case HessianApproximation::GaussNewton:
      return "gauss-newton";
    case HessianApproximation::Exact:
      return "exact";
    case HessianApproximation::BlockSr1:
      return "block-sr1";
  }
  return "?";
}

std::string Summary::time_breakdown() const {
  char line[200];
  std::snprintf(line, sizeof line,
                "values %.3g s (%d), sensitivities %.3g s (%d), Hessian %.3g s (%d), IPOPT+MUMPS %.3g s", values_time,
                value_evaluations, sensitivities_time, sensitivity_evaluations, hessian_time, hessian_evaluations,
                ipopt_time);
  return line;
}

std::string Diagnosis::report() const {
  std::ostringstream os;
  os << "active bounds: " << active_bound_count;
  if (active_bound_count > static_cast<int>(active_bounds.size()))
    os << " (largest multipliers first, " << active_bounds.size() << " shown)";
  os << "\n";
  for (const ActiveBound& b : active_bounds)
    os << "  " << b.name << " = " << fmt(b.value) << " at its " << (b.upper ? "upper" : "lower") << " bound "
       << fmt(b.bound) << " (multiplier " << fmt(b.multiplier) << ")\n";
  os << "violated constraints: " << violation_count << "\n";
  for (const Violation& v : violations)
    os << "  " << v.name << " = " << fmt(v.value) << ", allowed [" << fmt(v.lower) << ", " << fmt(v.upper)
       << "], violated by " << fmt(v.amount) << "\n";
  return os.str();
}

std::vector<double> interpolate_samples(const std::vector<double>& time, const std::vector<std::vector<double>>& values,
                                        double t) {
  if (time.empty() || values.empty()) return {};
  if (t <= time.front()) return values.front();
  if (t >= time.back()) return values.back();
  const size_t j = std::upper_bound(time.begin(), time.end(), t) - time.begin();  // time[j-1] <= t < time[j]
  const double w = (t - time[j - 1]) / (time[j] - time[j - 1]);
  std::vector<double> out(values[j].size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = (1 - w) * values[j - 1][i] + w * values[j][i];
  return out;
}

void extract_solution(Transcription& tr, const SolverOptions& opt, Solution& sol) {
  const Problem& pb = tr.problem();
  const double* z = sol.z.data();
  std::vector<double> g(tr.m(), 0.0), zl, zu, gl, gu;
  double f = std::numeric_limits<double>::quiet_NaN();
  if (!tr.eval(z, f, g.data())) f = std::numeric_limits<double>::quiet_NaN();
  tr.bounds(zl, zu, gl, gu);
  sol.objective = sol.summary.objective = f;

  Diagnosis& d = sol.diagnosis;
  double worst = 0;
  for (int i = 0; i < tr.m(); ++i) {
    const double a = std::isfinite(g[i]) ? violation(g[i], gl[i], gu[i]) : kInf;
    worst = std::max(worst, a);
    if (a > opt.constraint_tolerance) d.violations.push_back({tr.constraint_names()[i], g[i], gl[i], gu[i], a});
  }
  for (int i = 0; i < tr.n(); ++i) worst = std::max(worst, violation(z[i], zl[i], zu[i]));
  sol.summary.constraint_violation = worst;
  d.violation_count = static_cast<int>(d.violations.size());
  std::sort(d.violations.begin(), d.violations.end(),
            [](const Violation& a, const Violation& b) { return a.amount > b.amount; });
  if (static_cast<int>(d.violations.size()) > opt.diagnosis_count) d.violations.resize(opt.diagnosis_count);

  // Active bounds; fixed variables (lower == upper, e.g. given initial states) are not listed.
  for (int i = 0; i < tr.n(); ++i) {
    if (zl[i] == zu[i]) continue;
    auto near = [&](double b) {
      return std::isfinite(b) && std::abs(z[i] - b) <= opt.active_tolerance * std::max(1.0, std::abs(b));
    };
    const double ml = i < static_cast<int>(sol.z_lower_multipliers.size()) ? sol.z_lower_multipliers[i] : 0.0;
    const double mu = i < static_cast<int>(sol.z_upper_multipliers.size()) ? sol.z_upper_multipliers[i] : 0.0;
    if (near(zl[i]))
      d.active_bounds.push_back({tr.variable_names()[i], z[i], zl[i], false, ml});
    else if (near(zu[i]))
      d.active_bounds.push_back({tr.variable_names()[i], z[i], zu[i], true, mu});
  }
  d.active_bound_count = static_cast<int>(d.active_bounds.size());
  std::stable_sort(d.active_bounds.begin(), d.active_bounds.end(),
                   [](const ActiveBound& a, const ActiveBound& b) { return a.multiplier > b.multiplier; });
  if (static_cast<int>(d.active_bounds.size()) > opt.diagnosis_count) d.active_bounds.resize(opt.diagnosis_count);

  sol.parameters.assign(z + tr.p_index(), z + tr.p_index() + pb.np());
  sol.stages.clear();
  double t0 = 0;
  for (int s = 0; s < static_cast<int>(pb.stages.size()); ++s) {
    const Stage& st = pb.stages[s];
    StageResult r;
    r.name = st.name;
    r.start_time = t0;
    r.duration = tr.duration(z, s);
    for (int k = 0; k <= st.intervals; ++k) {
      const double tl = r.duration * k / st.intervals;
      r.time.push_back(t0 + tl);
      const double* x = z + tr.x_index(s, k);
      r.states.emplace_back(x, x + pb.nx());
      r.controls.push_back(tr.control_at(z, s, k));
      if (!st.outputs.empty()) {
        std::vector<double> y(st.outputs.dim());
        const std::vector<double> u = pb.nu() ? r.controls.back() : std::vector<double>(1, 0.0);
        st.outputs(tl, x, u.data(), pb.np() ? sol.parameters.data() : nullptr, y.data());
        r.outputs.push_back(std::move(y));
      }
    }
    t0 += r.duration;
    sol.stages.push_back(std::move(r));
  }
}

std::string results_csv(const Problem& pb, const Solution& sol) {
  std::ostringstream os;
  os << "stage,time";
  for (const auto& n : pb.state_names) os << "," << n;
  for (const auto& n : pb.control_names) os << "," << n;
  std::vector<std::string> outs;
  for (const Stage& st : pb.stages)
    for (const auto& n : st.output_names)
      if (std::find(outs.begin(), outs.end(), n) == outs.end()) outs.push_back(n);
  for (const auto& n : outs) os << "," << n;
  os << "\n";
  for (size_t s = 0; s < sol.stages.size(); ++s) {
    const StageResult& r = sol.stages[s];
    const Stage& st = pb.stages[s];
    for (size_t k = 0; k < r.time.size(); ++k) {
      os << (r.name.empty() ? std::to_string(s) : r.name) << "," << fmt(r.time[k]);
      for (double v : r.states[k]) os << "," << fmt(v);
      for (double v : r.controls[k]) os << "," << fmt(v);
      for (const auto& n : outs) {  // outputs a stage does not have stay empty
        const auto it = std::find(st.output_names.begin(), st.output_names.end(), n);
        os << ",";
        if (it != st.output_names.end() && !r.outputs.empty()) os << fmt(r.outputs[k][it - st.output_names.begin()]);
      }
      os << "\n";
    }
  }
  return os.str();
}

std::string results_json(const Problem& pb, const Solution& sol) {
  using nlohmann::json;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  const Summary& s = sol.summary;
  json j;
  j["status"] = to_string(s.status);
  j["ipopt_status"] = s.ipopt_status;
  j["message"] = s.message;
  j["iterations"] = s.iterations;
  j["objective"] = num(sol.objective);
  j["constraint_violation"] = num(s.constraint_violation);
  j["wall_time_s"] = s.wall_time;
  j["hessian"] = s.hessian;
  j["time_s"] = {{"values", s.values_time},
                 {"sensitivities", s.sensitivities_time},
                 {"hessian", s.hessian_time},
                 {"ipopt_and_linear_solver", s.ipopt_time}};
  j["evaluations"] = {{"values", s.value_evaluations},
                      {"sensitivities", s.sensitivity_evaluations},
                      {"hessian", s.hessian_evaluations}};
  j["variables"] = s.variables;
  j["constraints"] = s.constraints;
  json params = json::object();
  for (int i = 0; i < pb.np() && i < static_cast<int>(sol.parameters.size()); ++i)
    params[pb.parameter_names[i]] = num(sol.parameters[i]);
  j["parameters"] = params;
  json stages = json::array();
  for (size_t i = 0; i < sol.stages.size(); ++i)
    stages.push_back({{"name", sol.stages[i].name},
                      {"start_time_s", sol.stages[i].start_time},
                      {"duration_s", sol.stages[i].duration},
                      {"free_duration", pb.stages[i].free_duration},
                      {"intervals", pb.stages[i].intervals}});
  j["stages"] = stages;
  json active = json::array(), viol = json::array();
  for (const ActiveBound& b : sol.diagnosis.active_bounds)
    active.push_back({{"name", b.name},
                      {"value", b.value},
                      {"bound", b.bound},
                      {"side", b.upper ? "upper" : "lower"},
                      {"multiplier", b.multiplier}});
  for (const Violation& v : sol.diagnosis.violations)
    viol.push_back({{"name", v.name},
                    {"value", num(v.value)},
                    {"lower", num(v.lower)},
                    {"upper", num(v.upper)},
                    {"violation", num(v.amount)}});
  j["diagnosis"] = {{"active_bound_count", sol.diagnosis.active_bound_count},
                    {"active_bounds", active},
                    {"violation_count", sol.diagnosis.violation_count},
                    {"violations", viol}};
  return j.dump(2) + "\n";
}

void write_results_csv(const Problem& pb, const Solution& sol, const std::string& path) {
  write_file_atomic(path, results_csv(pb, sol));
}

void write_results_json(const Problem& pb, const Solution& sol, const std::string& path) {
  write_file_atomic(path, results_json(pb, sol));
}

}  // namespace bodytwin::ocp
