#include "ocp/solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "ocp/block_sr1.hpp"
#include "ocp/transcription.hpp"

namespace bodytwin::ocp {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Clock = std::chrono::steady_clock;

/// IPOPT treats |bound| >= 1e19 as infinite (nlp_lower/upper_bound_inf).
double ipopt_bound(double b) { return std::isinf(b) ? (b > 0 ? 1e20 : -1e20) : b; }

const char* app_status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_IPOPT_Status";
}

/// The TNLP adapter: IPOPT's view of a Transcription, with value caching,
/// progress output and the wall-time limit.
class ShootingNlp : public Ipopt::TNLP {
 public:
  ShootingNlp(Transcription& tr, const SolverOptions& opt, std::vector<double> z0, const Solution* warm)
      : tr_(tr), opt_(opt), z0_(std::move(z0)), warm_(warm), start_(Clock::now()) {
    if (opt.hessian == HessianApproximation::BlockSr1) {
      block_sr1_ = std::make_unique<BlockSr1>(tr);
      element_objective_.assign(static_cast<size_t>(tr.element_objective_size()), 0.0);
    }
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = tr_.n();
    m = tr_.m();
    nnz_jac = tr_.nnz_jacobian();
    nnz_h = opt_.hessian == HessianApproximation::GaussNewton ? tr_.nnz_hessian()
            : opt_.hessian == HessianApproximation::Exact || opt_.hessian == HessianApproximation::BlockSr1
                ? tr_.nnz_exact_hessian()
                : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    std::vector<double> zl, zu, cl, cu;
    tr_.bounds(zl, zu, cl, cu);
    for (Index i = 0; i < n; ++i) xl[i] = ipopt_bound(zl[i]), xu[i] = ipopt_bound(zu[i]);
    for (Index i = 0; i < m; ++i) gl[i] = ipopt_bound(cl[i]), gu[i] = ipopt_bound(cu[i]);
    return true;
  }

  bool get_scaling_parameters(Number& obj_scaling, bool& use_x, Index n, Number* xs, bool& use_g, Index m,
                              Number* gs) override {
    std::vector<double> zf, gf;
    tr_.scaling(zf, gf);
    obj_scaling = 1.0 / tr_.problem().objective_scale;
    use_x = use_g = true;
    std::copy(zf.begin(), zf.end(), xs);
    std::copy(gf.begin(), gf.end(), gs);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* zl, Number* zu, Index m,
                          bool init_lambda, Number* lambda) override {
    if (init_x) std::copy(z0_.begin(), z0_.end(), x);
    if (init_z || init_lambda) {
      if (!warm_) return false;
      if (init_z) {
        std::copy(warm_->z_lower_multipliers.begin(), warm_->z_lower_multipliers.end(), zl);
        std::copy(warm_->z_upper_multipliers.begin(), warm_->z_upper_multipliers.end(), zu);
      }
      if (init_lambda) std::copy(warm_->lambda.begin(), warm_->lambda.end(), lambda);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    if (!values(x)) return false;
    f = f_;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    if (!values(x)) return false;
    std::copy(g_.begin(), g_.end(), g);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    if (!derivatives(x)) return false;
    std::copy(grad_.begin(), grad_.end(), grad);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    if (!values) {
      tr_.jacobian_structure(rows, cols);
      return true;
    }
    if (!derivatives(x)) return false;
    std::copy(jac_.begin(), jac_.end(), values);
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    const bool exact = opt_.hessian == HessianApproximation::Exact;
    if (!values) {
      if (exact || block_sr1_)
        tr_.exact_hessian_structure(rows, cols);
      else
        tr_.hessian_structure(rows, cols);
      return true;
    }
    if (block_sr1_) {
      if (!derivatives(x)) return false;
      const Clock::time_point t0 = Clock::now();
      block_sr1_->update(x, obj_factor, lambda, jac_.data(), element_objective_.data(), values);
      timing.add_hessian(t0);
      return true;
    }
    const Clock::time_point t0 = Clock::now();
    const bool ok = exact ? guarded([&] { return tr_.eval_exact_hessian(x, obj_factor, lambda, values); })
                          : guarded([&] { return tr_.eval_gauss_newton(x, obj_factor, values); });
    timing.add_hessian(t0);
    return ok;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* zl, const Number* zu, Index m,
                         const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    final_z.assign(x, x + n);
    final_zl.assign(zl, zl + n);
    final_zu.assign(zu, zu + n);
    final_lambda.assign(lambda, lambda + m);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj, Number inf_pr, Number inf_du, Number mu,
                             Number d_norm, Number regularization, Number, Number alpha_pr, Index ls,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations = iter;
    const double t = elapsed();
    if (opt_.progress) {
      if (iter == 0)
        opt_.progress("ocp: iter  objective      inf_pr    inf_du    lg(mu)  ||step||  lg(rg)  alpha_pr ls  time[s]");
      // lg(rg): IPOPT's Hessian regularisation (inertia correction), "-" if none.
      char rg[8] = "     -";
      if (regularization > 0) std::snprintf(rg, sizeof rg, "%6.1f", std::log10(regularization));
      char line[160];
      std::snprintf(line, sizeof line, "ocp: %4d%c %13.6e %9.2e %9.2e %6.1f %9.2e %s %9.2e %2d %8.3f",
                    static_cast<int>(iter), mode == Ipopt::RestorationPhaseMode ? 'r' : ' ', obj, inf_pr, inf_du,
                    mu > 0 ? std::log10(mu) : -99.0, d_norm, rg, alpha_pr, static_cast<int>(ls), t);
      opt_.progress(line);
    }
    if (t > opt_.max_wall_time) {
      wall_time_hit = true;
      return false;
    }
    return true;
  }

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  /// Time and counts per kind of evaluation (Summary::time_breakdown).
  struct Timing {
    double values = 0, sensitivities = 0, hessian = 0;
    int value_count = 0, sensitivity_count = 0, hessian_count = 0;
    static double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
    void add_values(Clock::time_point t0) { values += since(t0), ++value_count; }
    void add_sensitivities(Clock::time_point t0) { sensitivities += since(t0), ++sensitivity_count; }
    void add_hessian(Clock::time_point t0) { hessian += since(t0), ++hessian_count; }
  } timing;

  std::vector<double> final_z, final_zl, final_zu, final_lambda;
  int iterations = 0;
  bool wall_time_hit = false;
  std::string callback_error;  ///< message of an exception thrown by a user function

 private:
  template <typename F>
  bool guarded(F&& f) {
    try {
      return f();
    } catch (const std::exception& e) {
      if (callback_error.empty()) callback_error = e.what();
      return false;
    }
  }
  bool same(const std::vector<double>& cached, const Number* x) const {
    return !cached.empty() && std::memcmp(cached.data(), x, sizeof(double) * cached.size()) == 0;
  }
  bool values(const Number* x) {
    if (same(zv_, x)) return values_ok_;
    zv_.assign(x, x + tr_.n());
    g_.assign(tr_.m(), 0.0);
    const Clock::time_point t0 = Clock::now();
    values_ok_ = guarded([&] { return tr_.eval(x, f_, g_.data()); });
    timing.add_values(t0);
    return values_ok_;
  }
  bool derivatives(const Number* x) {
    if (same(zd_, x)) return derivs_ok_;
    zd_.assign(x, x + tr_.n());
    grad_.assign(tr_.n(), 0.0);
    jac_.assign(tr_.nnz_jacobian(), 0.0);
    const Clock::time_point t0 = Clock::now();
    derivs_ok_ = guarded([&] {
      return tr_.eval_derivatives(x, grad_.data(), jac_.data(), block_sr1_ ? element_objective_.data() : nullptr);
    });
    timing.add_sensitivities(t0);
    return derivs_ok_;
  }

  Transcription& tr_;
  const SolverOptions& opt_;
  std::vector<double> z0_;
  const Solution* warm_;
  Clock::time_point start_;
  std::vector<double> zv_, zd_, g_, grad_, jac_, element_objective_;
  std::unique_ptr<BlockSr1> block_sr1_;
  double f_ = 0;
  bool values_ok_ = false, derivs_ok_ = false;
};

double clip(double v, double lo, double hi) { return std::min(std::max(v, lo), hi); }

/// z0 from the guess (see InitialGuess), clipped into the bounds.
std::vector<double> initial_point(const Problem& pb, const Transcription& tr, const InitialGuess& g) {
  std::vector<double> zl, zu, gl, gu;
  tr.bounds(zl, zu, gl, gu);
  std::vector<double> z(tr.n(), 0.0);
  const int S = static_cast<int>(pb.stages.size());
  std::vector<double> T(S);
  for (int s = 0; s < S; ++s) {
    T[s] = g.durations.empty() ? pb.stages[s].duration : g.durations[s];
    if (tr.duration_index(s) >= 0) z[tr.duration_index(s)] = T[s];
  }
  for (int i = 0; i < pb.np() && !g.parameters.empty(); ++i) z[tr.p_index() + i] = g.parameters[i];
  double t0 = 0;
  for (int s = 0; s < S; ++s) {
    for (int k = 0; k < tr.node_count(s); ++k) {
      const double t = t0 + T[s] * k / pb.stages[s].intervals;
      auto fill = [&](int i0, int n, const std::vector<double>& constant,
                      const std::vector<std::vector<double>>& samples) {
        std::vector<double> v =
            samples.empty() ? std::vector<double>() : interpolate_samples(g.sample_time, samples, t);
        for (int i = 0; i < n; ++i) {
          double x = constant.empty() ? 0.0 : constant[i];
          if (!v.empty() && !std::isnan(v[i])) x = v[i];
          z[i0 + i] = x;
        }
      };
      fill(tr.x_index(s, k), pb.nx(), g.state, g.sample_states);
      if (pb.nu()) fill(tr.u_index(s, k), pb.nu(), g.control, g.sample_controls);
    }
    t0 += T[s];
  }
  for (int i = 0; i < tr.n(); ++i) z[i] = clip(z[i], zl[i], zu[i]);
  return z;
}

void check_guess(const Problem& pb, const InitialGuess& g) {
  auto size = [](const std::vector<double>& v, int n, const char* what) {
    if (!v.empty() && static_cast<int>(v.size()) != n)
      throw InputError(std::string("ocp initial guess: ") + what + " has " + std::to_string(v.size()) +
                       " values, expected " + std::to_string(n));
  };
  size(g.state, pb.nx(), "state");
  size(g.control, pb.nu(), "control");
  size(g.parameters, pb.np(), "parameters");
  size(g.durations, static_cast<int>(pb.stages.size()), "durations");
  for (size_t i = 1; i < g.sample_time.size(); ++i)
    if (!(g.sample_time[i] > g.sample_time[i - 1]))
      throw InputError("ocp initial guess: sample_time must be strictly increasing (row " + std::to_string(i) + ")");
  auto rows = [&](const std::vector<std::vector<double>>& r, int n, const char* what) {
    if (r.empty()) return;
    if (r.size() != g.sample_time.size())
      throw InputError(std::string("ocp initial guess: ") + what + " has " + std::to_string(r.size()) +
                       " rows but sample_time has " + std::to_string(g.sample_time.size()));
    for (const auto& row : r) size(row, n, what);
  };
  rows(g.sample_states, pb.nx(), "sample_states");
  rows(g.sample_controls, pb.nu(), "sample_controls");
}

void set_option(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value) {
  char* end = nullptr;
  const long iv = std::strtol(value.c_str(), &end, 10);
  if (end && *end == '\0' && !value.empty()) {
    app.Options()->SetIntegerValue(name, static_cast<Index>(iv));
    return;
  }
  const double dv = std::strtod(value.c_str(), &end);
  if (end && *end == '\0' && !value.empty()) {
    app.Options()->SetNumericValue(name, dv);
    return;
  }
  app.Options()->SetStringValue(name, value);
}

Status map_status(Ipopt::ApplicationReturnStatus s, bool wall_time_hit) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return Status::Optimal;
    case Ipopt::Solved_To_Acceptable_Level:
      return Status::Acceptable;
    case Ipopt::Infeasible_Problem_Detected:
      return Status::Infeasible;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return Status::SmallStep;
    case Ipopt::Diverging_Iterates:
      return Status::Diverging;
    case Ipopt::User_Requested_Stop:
      return wall_time_hit ? Status::WallTimeLimit : Status::SolverError;
    case Ipopt::Maximum_Iterations_Exceeded:
      return Status::MaxIterations;
    case Ipopt::Restoration_Failed:
      return Status::RestorationFailed;
    case Ipopt::Invalid_Number_Detected:
      return Status::EvaluationError;
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option:
      return Status::InvalidProblem;
    default:
      return Status::SolverError;
  }
}

std::string status_message(Status st, const SolverOptions& opt, int iterations) {
  const std::string it = " after " + std::to_string(iterations) + " iterations";
  switch (st) {
    case Status::Optimal:
      return "IPOPT converged to a local optimum (tol " + std::to_string(opt.tolerance) + ")" + it;
    case Status::Acceptable:
      return "IPOPT stopped at an acceptable point (looser than tol)" + it + "; check the diagnosis before using it";
    case Status::Infeasible:
      return "IPOPT converged to a point of local infeasibility" + it +
             ": the constraints cannot be met near this point; see the violated constraints, relax them or give "
             "another initial guess";
    case Status::MaxIterations:
      return "IPOPT reached max_iterations = " + std::to_string(opt.max_iterations) +
             " without converging; raise SolverOptions::max_iterations, improve the guess or the scaling";
    case Status::WallTimeLimit:
      return "stopped by max_wall_time = " + std::to_string(opt.max_wall_time) + " s" + it + "; not converged";
    case Status::SmallStep:
      return "IPOPT's search direction became too small" + it + "; the point may be suboptimal";
    case Status::Diverging:
      return "IPOPT's iterates diverged" + it + "; bound the variables or rescale the problem";
    case Status::RestorationFailed:
      return "IPOPT's feasibility restoration failed" + it + "; the problem may be infeasible or badly scaled";
    case Status::EvaluationError:
      return "a function or integration returned non-finite values IPOPT could not recover from" + it;
    case Status::InvalidProblem:
      return "IPOPT rejected the problem or an option (see ipopt_status)";
    case Status::SolverError:
      return "IPOPT failed" + it + " (see ipopt_status)";
  }
  return "";
}

}  // namespace

std::string SolverOptions::validate() const {
  const std::string integ = integrator.validate();
  if (!integ.empty()) return integ;
  if (!(tolerance > 0)) return "tolerance must be > 0";
  if (!(constraint_tolerance > 0)) return "constraint_tolerance must be > 0";
  if (max_iterations < 0) return "max_iterations must be >= 0";
  if (!(max_wall_time > 0)) return "max_wall_time must be > 0 seconds";
  if (lbfgs_memory < 1) return "lbfgs_memory must be >= 1";
  if (diagnosis_count < 0) return "diagnosis_count must be >= 0";
  if (!(active_tolerance >= 0)) return "active_tolerance must be >= 0";
  return "";
}

Solution solve(const Problem& pb, const SolverOptions& opt, const InitialGuess& guess, const Solution* warm) {
  const std::string bad = opt.validate();
  if (!bad.empty()) throw InputError("ocp solver options: " + bad);
  pb.validate();
  check_guess(pb, guess);
  if (opt.hessian == HessianApproximation::GaussNewton && !pb.least_squares_only())
    throw InputError(
        "ocp solver options: hessian = GaussNewton needs an objective made only of Stage::residual "
        "terms; use LimitedMemory or rewrite the Lagrange/Mayer terms as residuals");
  if (opt.hessian == HessianApproximation::Exact) {
    const std::string missing = pb.first_without_second_order();
    if (!missing.empty())
      throw InputError("ocp solver options: hessian = Exact needs second derivatives, but the " + missing +
                       " was built without SecondOrder; construct it as NodeFunction(dim, f, SecondOrder{}) "
                       "(f must also accept ocp::Jet2) or use LimitedMemory");
  }

  Transcription tr(pb, opt.integrator);
  if (warm && (static_cast<int>(warm->z.size()) != tr.n() || static_cast<int>(warm->lambda.size()) != tr.m()))
    throw InputError("ocp warm start: the previous solution has " + std::to_string(warm->z.size()) + " variables and " +
                     std::to_string(warm->lambda.size()) + " constraints, this problem " + std::to_string(tr.n()) +
                     " and " + std::to_string(tr.m()) + "; warm-start only the same layout");
  std::vector<double> z0 = warm ? warm->z : initial_point(pb, tr, guess);

  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
  app->Options()->SetStringValue("sb", "yes");  // no IPOPT banner on stdout
  app->Options()->SetIntegerValue("print_level", opt.ipopt_print_level);
  app->Options()->SetNumericValue("tol", opt.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", opt.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", opt.max_iterations);
  if (!opt.allow_acceptable) app->Options()->SetIntegerValue("acceptable_iter", 0);
  app->Options()->SetStringValue("linear_solver", opt.linear_solver);
  app->Options()->SetStringValue("nlp_scaling_method", opt.use_scaling ? "user-scaling" : "none");
  if (opt.hessian == HessianApproximation::LimitedMemory) {
    app->Options()->SetStringValue("hessian_approximation", "limited-memory");
    app->Options()->SetIntegerValue("limited_memory_max_history", opt.lbfgs_memory);
  }
  if (warm) {
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("warm_start_bound_push", 1e-9);
    app->Options()->SetNumericValue("warm_start_mult_bound_push", 1e-9);
    app->Options()->SetNumericValue("warm_start_slack_bound_push", 1e-9);
    app->Options()->SetNumericValue("mu_init", 1e-6);
  }
  for (const auto& o : opt.ipopt_options) set_option(*app, o.first, o.second);

  Solution sol;
  Summary& sum = sol.summary;
  sum.variables = tr.n();
  sum.constraints = tr.m();
  sum.jacobian_nonzeros = tr.nnz_jacobian();
  std::istringstream no_options_file;  // never read ./ipopt.opt behind the caller's back
  Ipopt::ApplicationReturnStatus st = app->Initialize(no_options_file);
  Ipopt::SmartPtr<ShootingNlp> nlp = new ShootingNlp(tr, opt, z0, warm);
  if (st == Ipopt::Solve_Succeeded) st = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
  sum.wall_time = nlp->elapsed();
  sum.hessian = to_string(opt.hessian);
  sum.values_time = nlp->timing.values;
  sum.sensitivities_time = nlp->timing.sensitivities;
  sum.hessian_time = nlp->timing.hessian;
  sum.ipopt_time = std::max(0.0, sum.wall_time - sum.values_time - sum.sensitivities_time - sum.hessian_time);
  sum.value_evaluations = nlp->timing.value_count;
  sum.sensitivity_evaluations = nlp->timing.sensitivity_count;
  sum.hessian_evaluations = nlp->timing.hessian_count;
  if (opt.progress) opt.progress("ocp: time: " + sum.time_breakdown());
  sum.ipopt_status = app_status_name(st);
  sum.status = map_status(st, nlp->wall_time_hit);
  sum.iterations = nlp->iterations;
  sum.message = status_message(sum.status, opt, sum.iterations);
  if (!nlp->callback_error.empty()) sum.message += "; a user function threw: " + nlp->callback_error;

  sol.z = nlp->final_z.empty() ? z0 : nlp->final_z;
  sol.z_lower_multipliers = nlp->final_zl.empty() ? std::vector<double>(tr.n(), 0.0) : nlp->final_zl;
  sol.z_upper_multipliers = nlp->final_zu.empty() ? std::vector<double>(tr.n(), 0.0) : nlp->final_zu;
  sol.lambda = nlp->final_lambda.empty() ? std::vector<double>(tr.m(), 0.0) : nlp->final_lambda;
  extract_solution(tr, opt, sol);
  return sol;
}

}  // namespace bodytwin::ocp
