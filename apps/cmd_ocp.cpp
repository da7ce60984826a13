// `bodytwin ocp example NAME -o OUTDIR`: solves one of the worked optimal-
// control problems of ocp/examples.hpp with IPOPT, so people can run and
// inspect the solver (results CSV/JSON, an SVG of states and controls)
// without writing C++.
#include <filesystem>
#include <iostream>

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

std::string example_names() {
  std::string s;
  for (const auto& [name, e] : ocp::examples::worked_examples()) s += (s.empty() ? "" : ", ") + name;
  return s;
}

void run_example(const OcpExampleOptions& o) {
  const ocp::examples::WorkedExample& ex = ocp::examples::worked_example(o.name);
  ocp::SolverOptions so =
      ocp::examples::worked_example_options(ex, o.hessian, o.max_iterations, o.tolerance, "--hessian");
  so.progress = stderr_progress(o.quiet);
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
