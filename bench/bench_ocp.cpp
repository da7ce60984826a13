// Speed of the optimal-control module: whole IPOPT solves. Google Benchmark
// reports wall ("Time", UseRealTime) and CPU time of this thread; the machine
// is shared, so both matter. Counters: ipopt_iterations, converged (1 = IPOPT
// Solve_Succeeded), objective, solver_wall_s; the label is the final status.
#include <benchmark/benchmark.h>

#include "ocp/examples.hpp"
#include "ocp/solver.hpp"

namespace {

using namespace bodytwin::ocp;

void report(benchmark::State& st, const Solution& sol) {
  st.counters["ipopt_iterations"] = sol.summary.iterations;
  st.counters["converged"] = sol.summary.converged() ? 1 : 0;
  st.counters["objective"] = sol.objective;
  st.counters["solver_wall_s"] = sol.summary.wall_time;  // of the last solve, as IPOPT's callback saw it
  // Where that time went (Summary::time_breakdown).
  st.counters["values_s"] = sol.summary.values_time;
  st.counters["sensitivities_s"] = sol.summary.sensitivities_time;
  st.counters["hessian_s"] = sol.summary.hessian_time;
  st.counters["ipopt_mumps_s"] = sol.summary.ipopt_time;
  st.SetLabel(to_string(sol.summary.status));
}

/// Cart-pole swing-up (4 states, 1 control, 50 intervals, RK4 × 4 sub-steps),
/// IPOPT tol 1e-8, with the given Hessian. Goal (L-BFGS): <= 1 s.
void solve_cart_pole(benchmark::State& st, HessianApproximation hessian) {
  const Problem pb = examples::cart_pole_swing_up(50);
  SolverOptions o;
  o.tolerance = 1e-8;
  o.hessian = hessian;
  Solution sol;
  for (auto _ : st) sol = solve(pb, o);
  report(st, sol);
}
void BM_CartPoleSwingUp50(benchmark::State& st) { solve_cart_pole(st, HessianApproximation::LimitedMemory); }
BENCHMARK(BM_CartPoleSwingUp50)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

/// The exact Hessian of the Lagrangian (second-order AD).
void BM_CartPoleSwingUp50Exact(benchmark::State& st) { solve_cart_pole(st, HessianApproximation::Exact); }
BENCHMARK(BM_CartPoleSwingUp50Exact)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

/// The block SR1 Hessian (ocp/block_sr1.hpp).
void BM_CartPoleSwingUp50BlockSr1(benchmark::State& st) { solve_cart_pole(st, HessianApproximation::BlockSr1); }
BENCHMARK(BM_CartPoleSwingUp50BlockSr1)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

/// 12-DoF planar body (fixed at the ankles, ABA dynamics), squat to stand in
/// 1.2 s, 20 intervals, RK4 × 1 sub-step, 24 states, 12 torques, tol 1e-6,
/// from the gravity-compensating straight-line guess.
void solve_squat(benchmark::State& st, bool least_squares, HessianApproximation hessian, double max_wall_time) {
  InitialGuess guess;
  const Problem pb = least_squares ? examples::squat_to_stand_least_squares(20, 1.2, &guess)
                                   : examples::squat_to_stand(20, 1.2, &guess);
  SolverOptions o;
  o.integrator.substeps = 1;
  o.tolerance = 1e-6;
  o.hessian = hessian;
  o.max_wall_time = max_wall_time;
  Solution sol;
  for (auto _ : st) sol = solve(pb, o, guess);
  report(st, sol);
}

/// Least-squares effort (+ 1e-4 × node velocities²) with the Gauss–Newton
/// Hessian: each iteration costs one Jacobian (no second derivatives).
void BM_PlanarBody12SquatToStandGaussNewton(benchmark::State& st) {
  solve_squat(st, true, HessianApproximation::GaussNewton, 300);
}
BENCHMARK(BM_PlanarBody12SquatToStandGaussNewton)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

/// The effort-integral formulation with L-BFGS (does not converge: stalls on
/// dual infeasibility ~1e-2), capped at 60 s wall time for comparison.
void BM_PlanarBody12SquatToStandLbfgs(benchmark::State& st) {
  solve_squat(st, false, HessianApproximation::LimitedMemory, 60);
}
BENCHMARK(BM_PlanarBody12SquatToStandLbfgs)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

/// The effort integral with the block SR1 Hessian (ocp/block_sr1.hpp).
/// Goal: converged from the straight-line guess at tol 1e-6 in <= 200
/// iterations and <= 60 s.
void BM_PlanarBody12SquatToStandBlockSr1(benchmark::State& st) {
  solve_squat(st, false, HessianApproximation::BlockSr1, 300);
}
BENCHMARK(BM_PlanarBody12SquatToStandBlockSr1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
