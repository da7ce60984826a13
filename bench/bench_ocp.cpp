// Speed of the optimal-control module: whole IPOPT solves. Google Benchmark
// reports wall ("Time", UseRealTime) and CPU time of this thread; the machine
// is shared, so both matter. Counters: ipopt_iterations, converged (1 = IPOPT
// Solve_Succeeded), objective, solver_wall_s; the label is the final status.
#include <benchmark/benchmark.h>

#include "model/fullbody_template.hpp"
#include "model/muscle_set.hpp"
#include "ocp/examples.hpp"
#include "ocp/solver.hpp"
#include "predict/whole_body_lifting.hpp"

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

/// The whole-body stoop lift of predict/whole_body_lifting.hpp without exo on
/// the study's grid (15/12/15; its stages are stiff: SDIRK2, here 2 sub-steps
/// per interval), the study's subject (1.73 m, 81.68 kg), from the task's
/// guess, L-BFGS, IPOPT tol 1e-6, at most 3000 iterations or 600 s.
void BM_WholeBodyStoopLiftNoExo(benchmark::State& st) {
  bodytwin::FullBodyMuscleOptions mo;
  mo.mass_kg = 81.68;
  mo.height_m = 1.73;
  const auto body = bodytwin::predict::make_whole_body_lifter(
      bodytwin::build_fullbody_model(bodytwin::generic_dimensions(1.73, 81.68)), bodytwin::fullbody_muscle_set(mo));
  const auto task = bodytwin::predict::whole_body_lifting_task(body, bodytwin::predict::WholeBodyLiftingOptions());
  SolverOptions so;
  so.tolerance = so.constraint_tolerance = 1e-6;
  so.integrator.substeps = 2;
  so.max_wall_time = 600;
  Solution sol;
  for (auto _ : st) sol = solve(task.problem, so, task.guess);
  report(st, sol);
}
BENCHMARK(BM_WholeBodyStoopLiftNoExo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
