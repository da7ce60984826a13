// The compliant attachment of the lifting task (the device's trunk frame on a
// quasi-static strap, predict/lifting.hpp): its equations at the nodes of the
// default guess, and solves on the coarse test grid — the compliant lift
// converges, its strap load balances, stiff straps approach the rigid
// attachment and a soft strap lets the spring do less.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "devices/catalogue.hpp"
#include "model/fullbody_template.hpp"
#include "model/muscle_set.hpp"
#include "model/rnea.hpp"
#include "predict/lifting.hpp"

namespace bodytwin::predict {
using namespace devices;
using namespace ocp;
namespace {

const SagittalLifter& lifter() {
  static const SagittalLifter body = [] {
    FullBodyMuscleOptions mo;  // the lifting2017 subject: 1.73 m, 81.68 kg
    mo.mass_kg = 81.68;
    mo.height_m = 1.73;
    return make_sagittal_lifter(build_fullbody_model(generic_dimensions(1.73, 81.68)), fullbody_muscle_set(mo));
  }();
  return body;
}

/// A lift on the coarse test grid, with the back spring (`exo`) as described.
struct Lift {
  LiftingOptions lifting;
  DeviceDescription device = describe("back-spring");
  bool exo = true;
};

Lift compliant(double stiffness_factor = 1) {
  Lift o;
  o.lifting.intervals = {6, 5, 6};
  o.device.attachment = Attachment::Compliant;
  o.device.cuff_stiffness *= stiffness_factor;
  o.device.cuff_rotational_stiffness *= stiffness_factor;
  return o;
}

LiftingTask task_of(const Lift& o) {
  return lifting_task(lifter(), o.lifting,
                      o.exo ? build_exoskeleton({o.device}, lifter().reduced.model, "lifting") : Exoskeleton{});
}

SolverOptions coarse_solver() {
  SolverOptions so;
  so.tolerance = 1e-6;
  so.constraint_tolerance = 1e-6;
  so.max_iterations = 400;
  return so;
}

/// Stage of a guess sample at time t (stage boundaries belong to the earlier stage).
int stage_of(const LiftingOptions& o, double t) {
  return t <= o.durations[0] ? 0 : t <= o.durations[0] + o.durations[1] ? 1 : 2;
}

struct Column {
  const std::vector<std::string>& names;
  size_t operator()(const std::string& n) const {
    const size_t c = std::find(names.begin(), names.end(), n) - names.begin();
    EXPECT_LT(c, names.size()) << n;
    return c;
  }
};

/// Checks one node (stage k, state x, controls u, parameters p) of a
/// compliant task; returns the strap force |F| [N]. Three routes to the
/// strap's load agree: (1) its spring law at the equilibrium deflection
/// (trunk_cuff_*) and the frame's Newton–Euler balance with the spring's
/// moment (interaction_*); (2) the human alone (no exo mass), driven by its
/// muscle moments and loaded by the strap's wrench, has the accelerations of
/// the task's dynamics; (3) the spring torque is the spring's law at the
/// tilted frame, τ = −k (lumbar + thoracic + δθ − θ0).
double check_balance(const LiftingTask& task, const LiftingOptions& o, int k, const std::vector<double>& x,
                     const std::vector<double>& u, const std::vector<double>& params, const std::string& where) {
  const SagittalLifter& b = lifter();
  const Column col{task.output_names};
  const double* p = params.data();
  std::vector<double> xdot(4), out(task.output_names.size());
  task.problem.stages[k].dynamics(0.0, x.data(), u.data(), p, xdot.data());
  task.problem.stages[k].outputs(0.0, x.data(), u.data(), p, out.data());
  for (double v : out) EXPECT_TRUE(std::isfinite(v)) << where;
  const double F = std::hypot(out[col("trunk_cuff_fx_N")], out[col("trunk_cuff_fz_N")]);
  for (const char* part : {"fx_N", "fz_N", "my_Nm"})
    EXPECT_NEAR(out[col(std::string("trunk_cuff_") + part)], out[col(std::string("exo_trunk_frame_") + part)],
                1e-9 * (1 + F + std::abs(out[col("exo_trunk_frame_my_Nm")])))
        << part << " at " << where;
  const double kspring = task.exo.springs[0].stiffness.get(p), rest = task.exo.springs[0].rest_angle.get(p);
  EXPECT_NEAR(out[col("back_spring_torque_Nm")], -kspring * (x[0] + x[1] + out[col("trunk_cuff_dtheta_rad")] - rest),
              1e-9 * (1 + std::abs(out[col("back_spring_torque_Nm")])))
      << where;
  Model human = b.reduced.model;
  if (k == 2)  // lift: the box in the hand, as lifting_task adds it
    human.I[b.hand_body] +=
        SpatialInertia<double>::from_com(o.box_mass, b.grip, Mat3<double>::Identity() * o.box_mass * 0.09 / 6);
  Data d(human);
  VecX<double> q(2), qd(2), qdd(2);
  for (int i = 0; i < 2; ++i) {
    q[i] = x[i];
    qd[i] = x[2 + i];
    qdd[i] = xdot[2 + i];
  }
  forward_kinematics(human, d, q, qd, qdd);
  const auto& at = task.exo.segments[0].attachment;
  const Eigen::Vector3d A =
      d.X_0[b.trunk_body].point_from_local(Eigen::Vector3d(at[0].value, at[1].value, at[2].value));
  const Eigen::Vector3d f(out[col("trunk_cuff_fx_N")], 0, out[col("trunk_cuff_fz_N")]);
  std::vector<Vec6<double>> f_ext(2, Vec6<double>::Zero());
  f_ext[b.trunk_body].head<3>() = Eigen::Vector3d(0, out[col("trunk_cuff_my_Nm")], 0) + A.cross(f);  // about the origin
  f_ext[b.trunk_body].tail<3>() = f;
  const VecX<double> tau = rnea(human, d, q, qd, qdd, f_ext);
  const double scale = 1 + std::abs(out[col("lumbar_moment_Nm")]);
  EXPECT_NEAR(tau[b.lumbar], out[col("lumbar_moment_Nm")], 1e-8 * scale) << where;
  EXPECT_NEAR(tau[b.thoracic], out[col("thoracic_moment_Nm")], 1e-8 * scale) << where;
  return F;
}

TEST(OcpLiftingCuff, QuasiStaticStrapAddsNoStates) {
  const LiftingTask task = task_of(compliant());
  EXPECT_EQ(task.model.nv(), 2);
  EXPECT_EQ(task.problem.nx(), 4);
  EXPECT_EQ(task.problem.nu(), 4);  // the 4 activations: no control for the strap
  EXPECT_EQ(task.problem.np(), 2);  // spring stiffness and rest angle
  EXPECT_EQ(task.output_names.back(), "trunk_cuff_dtheta_rad");
  const LiftingTask rigid = task_of([] {
    Lift o = compliant();
    o.device.attachment = Attachment::Rigid;
    return o;
  }());
  EXPECT_EQ(rigid.output_names.size() + 6, task.output_names.size());
}

TEST(OcpLiftingCuff, StrapWrenchBalancesAtTheGuess) {
  // At every guess sample, with velocities added so the accelerations and
  // the frame's inertial load are not those of statics.
  const LiftingOptions o = compliant().lifting;
  const LiftingTask task = task_of(compliant());
  const double rates[2] = {0.6, -0.4};  // [rad/s]
  int checked = 0;
  for (size_t n = 0; n < task.guess.sample_time.size(); ++n) {
    const int k = stage_of(o, task.guess.sample_time[n]);
    std::vector<double> x = task.guess.sample_states[n];
    for (int i = 0; i < 2; ++i) x[2 + i] = k == 1 ? 0.0 : rates[i];
    const double F = check_balance(task, o, k, x, task.guess.sample_controls[n], task.guess.parameters,
                                   "guess sample " + std::to_string(n));
    EXPECT_GT(F, 1.0);  // the strap carries the frame's weight at least
    ++checked;
  }
  EXPECT_EQ(checked, 25);  // 8 samples per stage and the start
}

struct Solved {
  LiftingTask task;
  Solution sol;
};
Solved solve_lift(const Lift& o) {
  Solved s{task_of(o), {}};
  s.sol = solve(s.task.problem, coarse_solver(), s.task.guess);
  return s;
}

TEST(OcpLiftingCuff, CompliantLiftConvergesAndApproachesRigidWithStiffStraps) {
  // All solves from the task's default guess, on the 6/5/6 grid.
  Lift ro = compliant();
  ro.device.attachment = Attachment::Rigid;
  const Solved rigid = solve_lift(ro), strap = solve_lift(compliant()), stiff = solve_lift(compliant(100));
  for (const Solved* s : {&rigid, &strap, &stiff})
    ASSERT_EQ(s->sol.summary.ipopt_status, "Solve_Succeeded") << s->sol.summary.brief();
  const LiftingReport rr = lifting_report(rigid.task, rigid.sol), rs = lifting_report(strap.task, strap.sol),
                      rk = lifting_report(stiff.task, stiff.sol);
  const double k_rigid = rigid.sol.parameters[0], k_strap = strap.sol.parameters[0], k_stiff = stiff.sol.parameters[0];
  std::printf(
      "rigid: objective %.5f, k %.2f, rest %.3f (%d iterations); strap: %.5f, k %.2f, rest %.3f (%d), "
      "peak strap %.1f N %.1f N·m; 100x stiffer: %.5f, k %.2f (%d)\n",
      rr.objective, k_rigid, rigid.sol.parameters[1], rigid.sol.summary.iterations, rs.objective, k_strap,
      strap.sol.parameters[1], strap.sol.summary.iterations, rs.peak_strap_force, rs.peak_strap_moment, rk.objective,
      k_stiff, stiff.sol.summary.iterations);
  // 100x stiffer straps (24000 N·m/rad in series with ≈ 35 N·m/rad: 0.15 % softer): the rigid optimum.
  EXPECT_NEAR(rk.objective, rr.objective, 2e-3 * rr.objective);
  EXPECT_NEAR(k_stiff, k_rigid, 0.01 * k_rigid);
  EXPECT_NEAR(stiff.sol.parameters[1], rigid.sol.parameters[1], 0.01);
  // Default strap: the spring is well inside its bound, so the optimiser
  // stiffens it until the series stiffness k·k_r/(k + k_r) is the rigid
  // optimum's; the objective is then the rigid one but for the frame's tilt
  // inertia (I_yy α, a fraction of a N·m).
  const double kr = compliant().device.cuff_rotational_stiffness;
  EXPECT_NEAR(k_strap * kr / (k_strap + kr), k_rigid, 0.02 * k_rigid);
  EXPECT_GT(k_strap, k_rigid * 1.1);
  EXPECT_NEAR(rs.objective, rr.objective, 0.01 * rr.objective);
  // The strap's load: the spring's moment and the frame's weight, non-zero and finite.
  EXPECT_GT(rs.peak_strap_moment, 30.0);
  EXPECT_LT(rs.peak_strap_moment, 400.0);
  EXPECT_GT(rs.peak_strap_force, 2 * 9.81 * 0.9);
  EXPECT_LT(rs.peak_strap_force, 200.0);
  EXPECT_NEAR(rs.peak_strap_moment, rs.peak_interaction_moment, 1e-9 * rs.peak_strap_moment);
  // The balance at every node of the compliant optimum.
  const LiftingOptions o = compliant().lifting;
  for (size_t k = 0; k < strap.sol.stages.size(); ++k)
    for (size_t n = 0; n < strap.sol.stages[k].states.size(); ++n)
      check_balance(strap.task, o, static_cast<int>(k), strap.sol.stages[k].states[n], strap.sol.stages[k].controls[n],
                    strap.sol.parameters, "optimum stage " + std::to_string(k) + " node " + std::to_string(n));
}

TEST(OcpLiftingCuff, ASoftStrapLetsTheSpringDoLess) {
  // k_r = 20 N·m/rad: even the stiffest spring (400) gives a series
  // stiffness of 19 N·m/rad, below the rigid optimum's ≈ 35: the spring
  // takes less of the lumbar moment and the objective lies between the
  // rigid attachment's and no exoskeleton's.
  Lift soft = compliant();
  soft.device.cuff_rotational_stiffness = 20;
  Lift ro = compliant(), none = compliant();
  ro.device.attachment = Attachment::Rigid;
  none.exo = false;
  const Solved s = solve_lift(soft), r = solve_lift(ro), n = solve_lift(none);
  for (const Solved* x : {&s, &r, &n})
    ASSERT_EQ(x->sol.summary.ipopt_status, "Solve_Succeeded") << x->sol.summary.brief();
  const LiftingReport rs = lifting_report(s.task, s.sol), rr = lifting_report(r.task, r.sol),
                      rn = lifting_report(n.task, n.sol);
  std::printf(
      "soft strap: objective %.5f, k %.1f, peak spring %.1f N·m, strap %.1f N %.1f N·m; rigid %.5f (%.1f N·m); "
      "no exo %.5f\n",
      rs.objective, s.sol.parameters[0], rs.peak_exo_torque, rs.peak_strap_force, rs.peak_strap_moment, rr.objective,
      rr.peak_exo_torque, rn.objective);
  EXPECT_GT(rs.objective, rr.objective * 1.05);
  EXPECT_LT(rs.objective, rn.objective * 0.95);
  EXPECT_LT(rs.peak_exo_torque, rr.peak_exo_torque);
  EXPECT_GT(rs.peak_lumbar_extension, rr.peak_lumbar_extension);
  EXPECT_TRUE(std::isfinite(rs.peak_strap_moment));
  EXPECT_GT(rs.peak_strap_moment, 10.0);
}

}  // namespace
}  // namespace bodytwin::predict
