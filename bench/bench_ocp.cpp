// Speed of the optimal-control module: whole IPOPT solves. Google Benchmark
// reports wall ("Time", UseRealTime) and CPU time of this thread; the machine
// is shared, so both matter. Counters: ipopt_iterations, converged (1 = IPOPT
// Solve_Succeeded), objective, solver_wall_s; the label is the final status.
#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

/// Stoop 1's inverse kinematics (data/lifting2017/ik: time, then the RBDL
/// model's 18 coordinates; PROVENANCE.md there) mapped onto the whole-body
/// lifter's angles: pelvis tilt (column 3), hip (4, extension positive: −),
/// knee (5), ankle (6), lumbar (10), thoracic (11), shoulder (13, the arm
/// reaching forward is negative there: −) [rad]. Angle offsets between the
/// two models' upright poses are kept (both are 0 at their own upright).
struct MeasuredStoop {
  std::vector<double> time;
  std::vector<std::vector<double>> angle;  ///< per row: tilt, hip, knee, ankle, lumbar, thoracic, shoulder
};
const char* const kStoopAngles[] = {"root_tilt",      "hip_flexion",      "knee_flexion",    "ankle_flexion",
                                    "lumbar_flexion", "thoracic_flexion", "shoulder_flexion"};
MeasuredStoop measured_stoop1() {
  std::ifstream in(std::string(BODYTWIN_DATA_DIR) + "/lifting2017/ik/qIK_stoop1_2D.csv");
  MeasuredStoop m;
  std::string line;
  const int column[7] = {3, 4, 5, 6, 10, 11, 13};
  const double sign[7] = {1, -1, 1, 1, 1, 1, -1};
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    m.time.push_back(v.at(0));
    std::vector<double> a(7);
    for (int k = 0; k < 7; ++k) a[k] = sign[k] * v.at(column[k]);
    m.angle.push_back(a);
  }
  return m;
}

/// RMS over the measured frames inside the predicted motion's time span
/// (both start upright at t = 0) of predicted − measured angle [deg], as
/// counters rms_<dof>_deg; the predicted angle is linear between nodes.
void report_angle_rms(benchmark::State& st, const bodytwin::predict::LiftingTask& task, const Solution& sol) {
  const MeasuredStoop m = measured_stoop1();
  std::vector<double> t;
  std::vector<std::vector<double>> pred;
  const auto& pb = task.problem;
  auto column = [&](const std::string& name, bool& is_output) {
    for (size_t i = 0; i < pb.state_names.size(); ++i)
      if (pb.state_names[i] == name) return (is_output = false, static_cast<int>(i));
    const std::string out = name + "_rad";
    for (size_t i = 0; i < task.output_names.size(); ++i)
      if (task.output_names[i] == out) return (is_output = true, static_cast<int>(i));
    return (is_output = false, -1);
  };
  for (const auto& stage : sol.stages)
    for (size_t n = 0; n < stage.time.size(); ++n) {
      std::vector<double> a;
      for (const char* name : kStoopAngles) {
        bool out = false;
        const int c = column(name, out);
        a.push_back(c < 0 ? NAN : out ? stage.outputs[n][c] : stage.states[n][c]);
      }
      t.push_back(stage.time[n]);
      pred.push_back(a);
    }
  if (t.size() < 2) return;
  for (int k = 0; k < 7; ++k) {
    double sum = 0;
    int frames = 0;
    size_t j = 0;
    for (size_t f = 0; f < m.time.size(); ++f) {
      const double tf = m.time[f];
      if (tf > t.back()) break;
      while (j + 2 < t.size() && t[j + 1] < tf) ++j;
      const double w = t[j + 1] > t[j] ? (tf - t[j]) / (t[j + 1] - t[j]) : 0.0;
      const double e = (1 - w) * pred[j][k] + w * pred[j + 1][k] - m.angle[f][k];
      sum += e * e;
      ++frames;
    }
    st.counters[std::string("rms_") + kStoopAngles[k] + "_deg"] = std::sqrt(sum / frames) * 180 / M_PI;
  }
}

/// The whole-body stoop lift of predict/whole_body_lifting.hpp without exo on
/// the study's grid (15/12/15; its stages are stiff: SDIRK2, here 2 sub-steps
/// per interval), the study's subject (1.73 m, 81.68 kg), from the task's
/// guess, with the task's solver settings (whole_body_solver_options: block
/// SR1), IPOPT tol 1e-6, at most 3000 iterations or 1800 s. Counters beside report()'s: peak lumbar extension [N·m]
/// (the study's inverse dynamics: 199.6 / 199.5 / 199.1 N·m) and the RMS of the angles against stoop 1's inverse
/// kinematics (report_angle_rms).
void BM_WholeBodyStoopLiftNoExo(benchmark::State& st) {
  bodytwin::FullBodyMuscleOptions mo;
  mo.mass_kg = 81.68;
  mo.height_m = 1.73;
  const auto body = bodytwin::predict::make_whole_body_lifter(
      bodytwin::build_fullbody_model(bodytwin::generic_dimensions(1.73, 81.68)), bodytwin::fullbody_muscle_set(mo));
  const auto task = bodytwin::predict::whole_body_lifting_task(body, bodytwin::predict::WholeBodyLiftingOptions());
  SolverOptions so = bodytwin::predict::whole_body_solver_options(SolverOptions());
  so.tolerance = so.constraint_tolerance = 1e-6;
  so.max_wall_time = 1800;
  Solution sol;
  for (auto _ : st) sol = solve(task.problem, so, task.guess);
  report(st, sol);
  st.counters["peak_lumbar_extension_Nm"] = bodytwin::predict::lifting_report(task, sol).peak_lumbar_extension;
  report_angle_rms(st, task, sol);
}
BENCHMARK(BM_WholeBodyStoopLiftNoExo)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace
