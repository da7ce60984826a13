// Speed of the optimal-control module: whole IPOPT solves, wall time.
// Counters: ipopt_iterations, converged (1 = IPOPT Solve_Succeeded), objective;
// the label is the final status.
#include <benchmark/benchmark.h>

#include "ocp/examples.hpp"
#include "ocp/solver.hpp"

namespace {

using namespace bodytwin::ocp;

void report(benchmark::State& st, const Solution& sol) {
  st.counters["ipopt_iterations"] = sol.summary.iterations;
  st.counters["converged"] = sol.summary.converged() ? 1 : 0;
  st.counters["objective"] = sol.objective;
  st.SetLabel(to_string(sol.summary.status));
}

/// Cart-pole swing-up (4 states, 1 control, 50 intervals, RK4 × 4 sub-steps),
/// L-BFGS, IPOPT tol 1e-8. Goal: <= 1 s.
void BM_CartPoleSwingUp50(benchmark::State& st) {
  const Problem pb = examples::cart_pole_swing_up(50);
  SolverOptions o;
  o.progress = false;
  o.tolerance = 1e-8;
  Solution sol;
  for (auto _ : st) sol = solve(pb, o);
  report(st, sol);
}
BENCHMARK(BM_CartPoleSwingUp50)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

/// The same with the exact Hessian of the Lagrangian (second-order AD).
void BM_CartPoleSwingUp50Exact(benchmark::State& st) {
  const Problem pb = examples::cart_pole_swing_up(50);
  SolverOptions o;
  o.progress = false;
  o.tolerance = 1e-8;
  o.hessian = HessianApproximation::Exact;
  Solution sol;
  for (auto _ : st) sol = solve(pb, o);
  report(st, sol);
}
BENCHMARK(BM_CartPoleSwingUp50Exact)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

/// 12-DoF planar body (fixed at the ankles, ABA dynamics), squat to stand in
/// 1.2 s, 20 intervals, RK4 × 1 sub-step, 24 states, 12 torques, L-BFGS,
/// IPOPT tol 1e-6, capped at 300 s wall time.
void BM_PlanarBody12SquatToStand(benchmark::State& st) {
  InitialGuess guess;
  const Problem pb = examples::squat_to_stand(20, 1.2, &guess);
  SolverOptions o;
  o.progress = false;
  o.integrator.substeps = 1;
  o.tolerance = 1e-6;
  o.max_wall_time = 300;
  Solution sol;
  for (auto _ : st) sol = solve(pb, o, guess);
  report(st, sol);
}
BENCHMARK(BM_PlanarBody12SquatToStand)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
