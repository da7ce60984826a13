#pragma once
/// \file
/// Solving a Problem (ocp/problem.hpp) with IPOPT 3.11 (Wächter & Biegler
/// 2006) on its multiple-shooting transcription (ocp/transcription.hpp).
///
///     ocp::SolverOptions options;            // defaults documented below
///     ocp::Solution sol = ocp::solve(problem, options);
///     std::cerr << sol.summary.brief() << "\n" << sol.diagnosis.report();
///     if (!sol.summary.converged()) ...      // IPOPT did not report optimality
///     ocp::write_results_csv(problem, sol, "out/motion.csv");
///
/// IPOPT's linear solver (MUMPS) is not thread-safe: never call solve() from
/// two threads of one process at the same time.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/progress.hpp"
#include "ocp/integrator.hpp"
#include "ocp/problem.hpp"

namespace bodytwin::ocp {

enum class HessianApproximation {
  LimitedMemory,  ///< IPOPT's L-BFGS (any objective; default)
  GaussNewton,    ///< Σ J_rᵀ J_r of the node residuals; needs an objective of residuals only
  /// Exact Hessian of the Lagrangian (objective and constraint curvature) by
  /// second-order AD through the integrator (ocp/jet2.hpp). Every user function
  /// must be built with SecondOrder (ModelDynamics and the examples are). Far
  /// fewer iterations than L-BFGS; each costs about (columns/8)² / 2 · 17 times
  /// a Jacobian pass per interval (cheap for small problems, the dominant cost
  /// for a 12-DoF body).
  Exact,
  /// One dense SR1 block per element of the Lagrangian (per shooting
  /// interval, path/point/link constraint and objective term), each updated
  /// with its own gradient differences and handed over convexified
  /// (ocp/block_sr1.hpp): the structure IPOPT's L-BFGS ignores, with first
  /// derivatives only. Converges the 12-DoF effort-integral squat, where
  /// L-BFGS stalls; slower than L-BFGS on small, strongly nonlinear swings.
  BlockSr1,
};
/// "lbfgs", "gauss-newton", "exact", "block-sr1".
const char* to_string(HessianApproximation h);

struct SolverOptions {
  IntegratorOptions integrator;
  HessianApproximation hessian = HessianApproximation::LimitedMemory;
  int lbfgs_memory = 6;                ///< IPOPT limited_memory_max_history
  double tolerance = 1e-8;             ///< IPOPT tol (scaled overall optimality error)
  double constraint_tolerance = 1e-8;  ///< IPOPT constr_viol_tol (absolute, unscaled)
  int max_iterations = 3000;           ///< IPOPT max_iter
  /// IPOPT may stop early at a point meeting its looser "acceptable" tolerances
  /// (Status::Acceptable). Off by default: solve to `tolerance` or report failure.
  bool allow_acceptable = false;
  double max_wall_time = kInf;  ///< [s] stop after this wall time (checked once per iteration)
  bool use_scaling = true;      ///< use the problem's scales; false: IPOPT without scaling
  /// One line per IPOPT iteration ("ocp:  12  1.234567e+00 ..." after a header
  /// line); empty (the default): none.
  Progress progress;
  int ipopt_print_level = 0;  ///< IPOPT's own output (0 = silent, 5 = IPOPT default)
  std::string linear_solver = "mumps";
  /// Extra IPOPT options by name, e.g. {"mu_strategy", "adaptive"}. Values are
  /// parsed as integer, then number, then taken as a string.
  std::vector<std::pair<std::string, std::string>> ipopt_options;
  int diagnosis_count = 10;        ///< how many violated constraints / active bounds to list
  double active_tolerance = 1e-6;  ///< a variable within this (relative) distance of a bound is active

  std::string validate() const;  ///< empty if valid, else a one-line message naming the option
};

enum class Status {
  Optimal,            ///< IPOPT: Solve_Succeeded
  Acceptable,         ///< IPOPT: Solved_To_Acceptable_Level (looser tolerances)
  Infeasible,         ///< IPOPT: Infeasible_Problem_Detected (locally infeasible)
  MaxIterations,      ///< IPOPT: Maximum_Iterations_Exceeded
  WallTimeLimit,      ///< stopped by SolverOptions::max_wall_time
  SmallStep,          ///< IPOPT: Search_Direction_Becomes_Too_Small
  Diverging,          ///< IPOPT: Diverging_Iterates
  RestorationFailed,  ///< IPOPT: Restoration_Failed
  EvaluationError,    ///< integration failed / non-finite values IPOPT could not recover from
  InvalidProblem,     ///< rejected before solving (options, sizes, too few degrees of freedom)
  SolverError,        ///< any other IPOPT failure (see Summary::ipopt_status)
};
const char* to_string(Status s);

struct Summary {
  Status status = Status::SolverError;
  std::string ipopt_status;  ///< IPOPT's ApplicationReturnStatus name, verbatim
  std::string message;       ///< one line: what happened and what to try
  int iterations = 0;
  double objective = std::numeric_limits<double>::quiet_NaN();             ///< unscaled
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();  ///< max |violation|, unscaled
  double wall_time = 0;                                                    ///< [s]
  int variables = 0, constraints = 0, jacobian_nonzeros = 0;
  /// Where the wall time went [s]: objective and constraint values (the
  /// integrations), their first derivatives (sensitivities), the Hessian
  /// (AD, Gauss–Newton or block updates) and the rest: IPOPT itself with its
  /// linear solver (MUMPS). Counts of each evaluation beside them.
  double values_time = 0, sensitivities_time = 0, hessian_time = 0, ipopt_time = 0;
  int value_evaluations = 0, sensitivity_evaluations = 0, hessian_evaluations = 0;
  std::string hessian;  ///< the approximation used (to_string(HessianApproximation))
  /// One line: "values 0.12 s (40), sensitivities 1.3 s (31), Hessian 0.02 s (30), IPOPT+MUMPS 0.4 s".
  std::string time_breakdown() const;

  bool converged() const { return status == Status::Optimal; }
  /// Optimal or acceptable: a solution one may use (still check the diagnosis).
  bool usable() const { return status == Status::Optimal || status == Status::Acceptable; }
  std::string brief() const;
};

struct ActiveBound {
  std::string name;  ///< e.g. "control 'F' at stage 'swing' node 3"
  double value, bound;
  bool upper;
  double multiplier;  ///< IPOPT's bound multiplier (>= 0)
};
struct Violation {
  std::string name;  ///< e.g. "path 'clearance' at stage 'swing' node 7"
  double value, lower, upper;
  double amount;  ///< distance to the feasible interval, > 0
};
/// Post-solve diagnosis: what limits the solution and what is not satisfied.
struct Diagnosis {
  int active_bound_count = 0;              ///< all active bounds
  std::vector<ActiveBound> active_bounds;  ///< the first SolverOptions::diagnosis_count, largest multiplier first
  int violation_count = 0;                 ///< constraints violated by more than constraint_tolerance
  std::vector<Violation> violations;       ///< the worst ones, largest first
  std::string report() const;              ///< multi-line text for people
};

/// Trajectory of one stage at its shooting nodes.
struct StageResult {
  std::string name;
  double start_time = 0;                      ///< [s] since the start of stage 0
  double duration = 0;                        ///< [s]
  std::vector<double> time;                   ///< N+1 node times, global [s]
  std::vector<std::vector<double>> states;    ///< N+1 rows of nx
  std::vector<std::vector<double>> controls;  ///< N+1 rows of nu (piecewise constant: the interval's value)
  std::vector<std::vector<double>> outputs;   ///< N+1 rows of Stage::outputs (empty if none)
};

struct Solution {
  Summary summary;
  Diagnosis diagnosis;
  std::vector<StageResult> stages;
  std::vector<double> parameters;
  double objective = std::numeric_limits<double>::quiet_NaN();
  /// Raw NLP vectors (layout: ocp/transcription.hpp), used for warm starts.
  std::vector<double> z, lambda, z_lower_multipliers, z_upper_multipliers;
};

/// Initial guess. Anything not given defaults to 0 clipped into the bounds
/// (and the stage's `duration`). Samples (e.g. measured joint angles) are
/// interpolated linearly at the node times and held constant outside their
/// time range; NaN entries are "not measured" and fall back to `state`/`control`.
struct InitialGuess {
  std::vector<double> state, control;                ///< constant guesses (size nx / nu, or empty)
  std::vector<double> parameters;                    ///< size np or empty
  std::vector<double> durations;                     ///< per stage, or empty (Stage::duration)
  std::vector<double> sample_time;                   ///< [s] global time (stage 0 starts at 0), increasing
  std::vector<std::vector<double>> sample_states;    ///< rows of nx (or empty)
  std::vector<std::vector<double>> sample_controls;  ///< rows of nu (or empty)
};

/// Linear interpolation of `values` (rows) at time t, held at the ends.
/// NaN components stay NaN. `time` must be increasing.
std::vector<double> interpolate_samples(const std::vector<double>& time, const std::vector<std::vector<double>>& values,
                                        double t);

/// Solves the problem. Throws InputError for an invalid problem or options;
/// every other outcome (including IPOPT failures) is reported in the Summary.
/// `warm_start`: a previous Solution of a problem with the same layout; its
/// variables and multipliers start IPOPT (warm_start_init_point), overriding `guess`.
Solution solve(const Problem& problem, const SolverOptions& options, const InitialGuess& guess = {},
               const Solution* warm_start = nullptr);

/// Results CSV: header `stage,time,<states>,<controls>,<outputs>` then one row
/// per node and stage (a stage boundary appears twice, before and after the
/// transition). Units are those of the problem (SI in bodytwin).
std::string results_csv(const Problem& problem, const Solution& solution);
/// Results JSON: status, IPOPT status, message, iterations, objective,
/// constraint violation, wall time, parameters by name, stage durations and the diagnosis.
std::string results_json(const Problem& problem, const Solution& solution);
/// Both written with write_file_atomic.
void write_results_csv(const Problem& problem, const Solution& solution, const std::string& path);
void write_results_json(const Problem& problem, const Solution& solution, const std::string& path);

}  // namespace bodytwin::ocp
