// `bodytwin ocp example NAME -o OUTDIR`: solves one of the worked optimal-
// control problems of ocp/examples.hpp with IPOPT, so people can run and
// inspect the solver (results CSV/JSON, an SVG of states and controls)
// without writing C++.
#include <filesystem>
#include <iostream>
#include <map>

#include "apps/command_registry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "ocp/examples.hpp"
#include "ocp/results_plot.hpp"

namespace bodytwin::app {
namespace {

struct OcpExampleOptions {
  std::string name, outdir, hessian = "auto";
  int intervals = 0;  // 0: the example's default
  int max_iterations = 3000;
  double tolerance = 0;  // 0: the example's default
  bool quiet = false;
};

struct Example {
  int default_intervals;
  std::string title;
  std::function<ocp::Problem(int, ocp::InitialGuess*)> make;
  ocp::HessianApproximation hessian = ocp::HessianApproximation::LimitedMemory;  ///< for --hessian auto
  double tolerance = 1e-8;
  int substeps = 4;  ///< RK4 sub-steps per interval
};

const std::map<std::string, Example>& examples() {
  namespace ex = ocp::examples;
  static const std::map<std::string, Example> all = {
      {"cartpole",
       {50, "Cart-pole swing-up (Kelly 2017)", [](int n, ocp::InitialGuess*) { return ex::cart_pole_swing_up(n); }}},
      {"double-integrator",
       {20, "Minimum-energy double integrator (J* = 12)",
        [](int n, ocp::InitialGuess*) { return ex::min_energy_double_integrator(n); }}},
      {"bryson-denham",
       {90, "Bryson-Denham, x <= 1/9 (J* = 4)", [](int n, ocp::InitialGuess*) { return ex::bryson_denham(n); }}},
      {"pendulum-spring",
       {40, "Pendulum with a parallel spring (k* = I (2 pi / P)^2, J* = 0)",
        [](int n, ocp::InitialGuess* g) { return ex::spring_pendulum(n, g); }}},
      {"squat",
       {20, "12-DoF planar body, squat to stand in 1.2 s (least-squares effort)",
        [](int n, ocp::InitialGuess* g) { return ex::squat_to_stand_least_squares(n, 1.2, g); },
        ocp::HessianApproximation::GaussNewton, 1e-6, 1}},
      {"squat-effort",
       {20, "12-DoF planar body, squat to stand in 1.2 s (effort integral)",
        [](int n, ocp::InitialGuess* g) { return ex::squat_to_stand(n, 1.2, g); }, ocp::HessianApproximation::BlockSr1,
        1e-6, 1}},
  };
  return all;
}

std::string example_names() {
  std::string s;
  for (const auto& [name, e] : examples()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

void run_example(const OcpExampleOptions& o) {
  const auto it = examples().find(o.name);
  if (it == examples().end())
    throw InputError("ocp example: unknown example '" + o.name + "'; choose one of " + example_names());
  const Example& ex = it->second;
  ocp::SolverOptions so;
  if (o.hessian == "auto")
    so.hessian = ex.hessian;
  else if (o.hessian == "lbfgs")
    so.hessian = ocp::HessianApproximation::LimitedMemory;
  else if (o.hessian == "exact")
    so.hessian = ocp::HessianApproximation::Exact;
  else if (o.hessian == "gauss-newton")
    so.hessian = ocp::HessianApproximation::GaussNewton;
  else if (o.hessian == "block-sr1")
    so.hessian = ocp::HessianApproximation::BlockSr1;
  else
    throw InputError("--hessian: '" + o.hessian + "' is not one of auto, lbfgs, exact, gauss-newton, block-sr1");
  so.max_iterations = o.max_iterations;
  so.tolerance = o.tolerance > 0 ? o.tolerance : ex.tolerance;
  so.integrator.substeps = ex.substeps;
  so.progress = stderr_progress(o.quiet);
  if (const std::string msg = so.validate(); !msg.empty()) throw InputError("ocp example: " + msg);
  const int intervals = o.intervals > 0 ? o.intervals : ex.default_intervals;
  ocp::InitialGuess guess;
  const ocp::Problem pb = ex.make(intervals, &guess);
  const ocp::Solution sol = ocp::solve(pb, so, guess);

  ensure_directory(o.outdir);
  const std::filesystem::path dir(o.outdir);
  ocp::write_results_csv(pb, sol, (dir / "results.csv").string());
  ocp::write_results_json(pb, sol, (dir / "results.json").string());
  ocp::write_results_svg(pb, sol, ex.title + ", " + std::to_string(intervals) + " intervals",
                         (dir / "results.svg").string());
  std::cout << "status: " << ocp::to_string(sol.summary.status) << " (IPOPT " << sol.summary.ipopt_status << ")\n"
            << "iterations: " << sol.summary.iterations << "\n"
            << "objective: " << sol.objective << "\n"
            << "max constraint violation: " << sol.summary.constraint_violation << "\n"
            << "wall time [s]: " << sol.summary.wall_time << "\n"
            << "time: " << sol.summary.time_breakdown() << "\n";
  for (int i = 0; i < pb.np(); ++i)
    std::cout << "parameter " << pb.parameter_names[i] << ": " << sol.parameters[i] << "\n";
  std::cout << sol.diagnosis.report();
  if (!sol.summary.converged())
    throw NumericalError("ocp example " + o.name + ": IPOPT did not succeed: status " +
                         ocp::to_string(sol.summary.status) + " (" + sol.summary.ipopt_status + ") after " +
                         std::to_string(sol.summary.iterations) + " iterations; the results in " + o.outdir +
                         " are that last iterate, not an optimum (try --max-iterations or --hessian exact)");
}

void setup(CLI::App& app) {
  CLI::App& group = command_group(app, "ocp", "Optimal control (multiple shooting, IPOPT)");
  auto o = std::make_shared<OcpExampleOptions>();
  CLI::App* c = group.add_subcommand("example", "Solve a worked optimal-control example and write its results");
  c->add_option("name", o->name, "example: " + example_names())->required();
  c->add_option("-o,--output", o->outdir, "output directory (created if missing)")->required();
  c->add_option("--intervals", o->intervals, "shooting intervals (default: the example's; pendulum-spring: even)")
      ->check(CLI::Range(1, 100000));
  c->add_option(
       "--hessian", o->hessian,
       "auto (the example's: gauss-newton for squat, block-sr1 for squat-effort, else lbfgs), lbfgs "
       "(IPOPT's L-BFGS), exact (second-order AD), gauss-newton (least-squares objectives only: squat) or "
       "block-sr1 (an SR1 block per shooting interval and constraint, convexified: MUSCOD-II's partitioned update)")
      ->capture_default_str();
  c->add_option("--max-iterations", o->max_iterations, "IPOPT max_iter")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->add_option("--tolerance", o->tolerance,
                "IPOPT tol (scaled optimality error; default 1e-8, squat and squat-effort 1e-6)")
      ->check(CLI::PositiveNumber);
  c->add_flag("--quiet", o->quiet, "no per-iteration progress on stderr");
  c->footer(
      "Writes OUTDIR/results.csv (stage,time,states,controls; SI units), OUTDIR/results.json (status,\n"
      "IPOPT status, iterations, objective, parameters, diagnosis, where the time went) and\n"
      "OUTDIR/results.svg (states and controls over time). Prints IPOPT's status, iteration count and the\n"
      "time in function values, sensitivities, Hessian and IPOPT+MUMPS; exits 1 naming the status if IPOPT\n"
      "did not report success (the files are still written). Examples (ocp/examples.hpp):\n"
      "  cartpole           swing-up of Kelly (2017): 4 states, 1 force, 2 s, min integral of F^2\n"
      "  double-integrator  rest to rest over 1 m in 1 s, min integral of u^2 (u = 6 - 12 t)\n"
      "  bryson-denham      Bryson & Ho (1975) with the state constraint x <= 1/9\n"
      "  pendulum-spring    optimal parallel-spring stiffness (a global parameter)\n"
      "  squat              12-DoF planar body (De Leva), squat to stand, 12 torques (~40 iterations)\n"
      "  squat-effort       the same with the effort integral of (tau/tau_max)^2 as its objective\n"
      "Example:\n"
      "  bodytwin ocp example cartpole -o out/cartpole --hessian exact");
  c->callback([o] { run_example(*o); });
}

const bool registered = register_command("ocp", &setup);

}  // namespace
}  // namespace bodytwin::app
