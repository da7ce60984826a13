// One periodic walking step (single support, heel
// strike, double support; left/right mirrored) of the lifting2017 subject
// with and without ankle springs, on a coarse grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "devices/catalogue.hpp"
#include "model/constrained_dynamics.hpp"
#include "model/fullbody_template.hpp"
#include "model/impact.hpp"
#include "model/kinematics.hpp"
#include "model/muscle_set.hpp"
#include "model/rnea.hpp"
#include "predict/walking.hpp"

namespace bodytwin::predict {
using namespace devices;
using namespace ocp;
namespace {

const SagittalWalker& walker() {
  static const SagittalWalker body = [] {
    FullBodyMuscleOptions mo;
    mo.mass_kg = 81.68;
    mo.height_m = 1.73;
    return make_sagittal_walker(build_fullbody_model(generic_dimensions(1.73, 81.68)), fullbody_muscle_set(mo));
  }();
  return body;
}

constexpr std::array<int, 2> kGrid{6, 2};

WalkingOptions coarse() {
  WalkingOptions o;
  o.intervals = kGrid;
  return o;
}

int column(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  EXPECT_NE(it, names.end()) << n;
  return static_cast<int>(it - names.begin());
}

/// The state of the default guess at time t (no solve).
std::vector<double> guess_state(const WalkingTask& task, double t) {
  return interpolate_samples(task.guess.sample_time, task.guess.sample_states, t);
}

/// Both walks solved in one test: each gtest case runs in its own ctest
/// process, so every case that needs a solution pays for its solves (minutes
/// under ASan). The exo solve starts at the no-exo optimum with k = 0 (a
/// feasible point of the exo problem with the no-exo objective). IPOPT is not
/// thread-safe: one solve after the other.
TEST(OcpWalking, NoExoWalkConvergesAndAnOptimisedAnkleSpringNeverIncreasesTheObjective) {
  const SagittalWalker& b = walker();
  WalkingOptions o = coarse();
  SolverOptions so;
  so.tolerance = 1e-6;
  so.constraint_tolerance = 1e-6;
  so.max_iterations = 500;
  const WalkingTask plain = walking_task(b, o);
  const Solution s = solve(plain.problem, so, plain.guess);
  ASSERT_EQ(s.summary.status, Status::Optimal) << s.summary.brief() << "\n" << s.diagnosis.report();
  const WalkingReport r = walking_report(plain, s);
  std::printf(
      "no exo: objective %.4f s, peak ankle plantarflexion %.1f N·m, min normal force %.3f N, step %.3f m, "
      "%d iterations, %.1f s\n",
      r.objective, r.peak_ankle_plantarflexion, r.min_normal_force, r.step_length, s.summary.iterations,
      s.summary.wall_time);
  {
    SCOPED_TRACE("contact forces");
    // Heel and toe normal forces of every stance foot at every node (IPOPT's
    // tolerance 1e-6 on the constraint scaled by 500 N).
    EXPECT_GE(r.min_normal_force, -1e-3);
    EXPECT_GT(r.peak_ankle_plantarflexion, 1.0);
    // The whole body weight is carried: mean vertical force over single support ≈ m g.
    const auto& names = plain.output_names;
    double fz = 0;
    for (const auto& row : s.stages[0].outputs)
      fz += (row[column(names, "heel_fz_r_N")] + row[column(names, "toe_fz_r_N")]) / s.stages[0].outputs.size();
    EXPECT_NEAR(fz, 81.68 * 9.81, 0.25 * 81.68 * 9.81);
  }
  {
    SCOPED_TRACE("periodicity");
    // The link (start = mirrored end moved back by one step) holds.
    const LinkConstraint& link = plain.problem.link_constraints.at(0);
    const std::vector<double>& xa = s.stages[0].states.front();
    const std::vector<double>& xb = s.stages[1].states.back();
    std::vector<double> g(link.g.dim());
    link.g(xa.data(), xb.data(), nullptr, g.data());
    for (size_t i = 0; i < g.size(); ++i) EXPECT_NEAR(g[i], 0.0, 1e-6) << plain.problem.state_names[i];
    EXPECT_NEAR(xb[b.root_x] - xa[b.root_x], r.step_length, 1e-6);
    EXPECT_NEAR(xa[b.hip[1]], xb[b.hip[0]], 1e-6);  // right hip at the start = left hip at the end
    EXPECT_NEAR(r.step_length, 1.2 * (0.42 + 0.12), 1e-12);
  }
  {
    SCOPED_TRACE("heel strike at the solution");
    // The post-impact node is the impact map of the pre-impact one.
    const std::vector<double>& pre = s.stages[0].states.back();
    const std::vector<double>& post = s.stages[1].states.front();
    std::vector<double> xp(plain.problem.nx()), u(plain.problem.nu(), 0.1);
    plain.problem.stages[0].transition(0.0, pre.data(), u.data(), nullptr, xp.data());
    for (int i = 0; i < plain.problem.nx(); ++i) EXPECT_NEAR(xp[i], post[i], 1e-5) << plain.problem.state_names[i];
  }

  const WalkingTask exo_task =
      walking_task(b, o, build_exoskeleton({describe("ankle-spring")}, b.reduced.model, "walking"));
  const std::vector<double> p(exo_task.problem.np(), 0.0);  // k = 0, rest angle 0
  const Solution start = with_parameters(s, p);
  const Solution e = solve(exo_task.problem, so, exo_task.guess, &start);
  ASSERT_EQ(e.summary.status, Status::Optimal) << e.summary.brief() << "\n" << e.diagnosis.report();
  ASSERT_EQ(e.parameters.size(), 2u);  // ankle_spring.stiffness, ankle_spring.rest_angle (both ankles)
  const WalkingReport exo = walking_report(exo_task, e);
  std::printf(
      "exo: k = %.1f N·m/rad, rest %.3f rad; objective %.4f s (without %.4f), peak ankle plantarflexion "
      "%.1f N·m (without %.1f), peak spring %.1f N·m, %d iterations, %.1f s\n",
      exo.stiffness, exo.rest_angle, exo.objective, r.objective, exo.peak_ankle_plantarflexion,
      r.peak_ankle_plantarflexion, exo.peak_spring_torque, e.summary.iterations, e.summary.wall_time);
  EXPECT_LE(exo.objective, r.objective * (1 + 1e-6));
  EXPECT_GE(exo.stiffness, 0.0);
  EXPECT_LE(exo.stiffness, 400.0);
  EXPECT_GE(exo.rest_angle, -0.3);
  EXPECT_LE(exo.rest_angle, 0.3);
  EXPECT_GE(exo.min_normal_force, -1e-3);
  EXPECT_EQ(r.peak_spring_torque, 0.0);
}

TEST(OcpWalking, HeelStrikeStopsBothFeet) {
  // The transition of single support is the impact map: from any pre-impact
  // velocity, both feet's contact points stop (plastic impact) and q stays.
  // Pose: the default guess at the end of single support (no solve needed).
  const SagittalWalker& b = walker();
  const WalkingOptions o = coarse();
  const WalkingTask task = walking_task(b, o);
  std::vector<double> x = guess_state(task, o.durations[0]);
  const int nx = task.problem.nx();
  for (int i = 0; i < 9; ++i) x[9 + i] += std::sin(1.7 * i + 0.4);  // arbitrary pre-impact velocities
  std::vector<double> xp(nx), u(task.problem.nu(), 0.1);
  task.problem.stages[0].transition(0.0, x.data(), u.data(), nullptr, xp.data());
  Model m = b.reduced.model;
  Data d(m);
  VecX<double> q(9), qd(9), qdp(9);
  for (int i = 0; i < 9; ++i) {
    q[i] = x[i];
    qd[i] = x[9 + i];
    qdp[i] = xp[9 + i];
    EXPECT_EQ(xp[i], x[i]);
  }
  for (int i = 18; i < nx; ++i) EXPECT_EQ(xp[i], x[i]);  // activations
  forward_kinematics(m, d, q, qd);
  const double before = point_velocity(d, b.foot_body[0], b.heel[0]).norm();
  EXPECT_GT(before, 0.05);
  forward_kinematics(m, d, q, qdp);
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector3d vh = point_velocity(d, b.foot_body[side], b.heel[side]);
    const Eigen::Vector3d vt = point_velocity(d, b.foot_body[side], b.toe[side]);
    EXPECT_NEAR(vh.x(), 0.0, 1e-9) << side;
    EXPECT_NEAR(vh.z(), 0.0, 1e-9) << side;
    EXPECT_NEAR(vt.z(), 0.0, 1e-9) << side;
  }
}

TEST(OcpWalking, ADrivesStrengthScalesItsTorqueInTheDynamicsAndOutputs) {
  // Only the right plantarflexors active (activation 0.6, a state): the human
  // ankle moment and the extensor torque output halve with strength 0.5, and
  // so does the muscle's share of the accelerations (constrained dynamics are
  // affine in τ at a fixed state).
  const SagittalWalker& full = walker();
  SagittalWalker half = full;
  int drive = -1;
  for (size_t m = 0; m < half.drives.size(); ++m)
    if (half.drives[m].dof == half.ankle[1] && half.muscles.muscles[half.drives[m].muscle].params().torque_sign < 0)
      drive = static_cast<int>(m);
  ASSERT_GE(drive, 0);
  half.drives[drive].strength = DesignValue::fixed(0.5);
  const WalkingOptions o = coarse();
  const WalkingTask tf = walking_task(full, o), th = walking_task(half, o);
  const int act = tf.activation_state.at(drive);
  ASSERT_GE(act, 0);
  std::vector<double> x = guess_state(tf, 0.2);
  for (int i = 18; i < tf.problem.nx(); ++i) x[i] = 0.0;
  std::vector<double> x_on = x;
  x_on[act] = 0.6;
  const std::vector<double> u(tf.problem.nu(), 0.0);
  auto eval = [&](const WalkingTask& t, const std::vector<double>& xs, std::vector<double>& xdot,
                  std::vector<double>& out) {
    xdot.assign(t.problem.nx(), 0.0);
    out.assign(t.output_names.size(), 0.0);
    t.problem.stages[0].dynamics(0.0, xs.data(), u.data(), nullptr, xdot.data());
    t.problem.stages[0].outputs(0.0, xs.data(), u.data(), nullptr, out.data());
  };
  std::vector<double> f_off, f_on, h_off, h_on, of_off, of_on, oh_off, oh_on;
  eval(tf, x, f_off, of_off);
  eval(tf, x_on, f_on, of_on);
  eval(th, x, h_off, oh_off);
  eval(th, x_on, h_on, oh_on);
  const int moment = column(tf.output_names, "ankle_moment_r_Nm"),
            ext = column(tf.output_names, "ankle_extensor_torque_r_Nm");
  EXPECT_LT(of_on[moment], -20.0);          // a plantarflexion moment at 0.6 activation
  EXPECT_NEAR(of_off[moment], 0.0, 1e-12);  // passive curves off
  EXPECT_NEAR(oh_on[moment], 0.5 * of_on[moment], 1e-9 * std::abs(of_on[moment]));
  EXPECT_NEAR(oh_on[ext], 0.5 * of_on[ext], 1e-9 * std::abs(of_on[ext]));
  double largest = 0;
  for (int i = 9; i < 18; ++i) {
    largest = std::max(largest, std::abs(f_on[i] - f_off[i]));
    EXPECT_NEAR(h_off[i], f_off[i], 1e-9) << tf.problem.state_names[i];
    EXPECT_NEAR(h_on[i] - h_off[i], 0.5 * (f_on[i] - f_off[i]), 1e-7 * (1 + std::abs(f_on[i])))
        << tf.problem.state_names[i];
  }
  EXPECT_GT(largest, 1.0);  // the muscle's share is not negligible [rad/s² or m/s²]
}

TEST(OcpWalking, TheDeviceMassEntersTheDynamics) {
  // Newton's law along the root translations (world x, z DoFs, no muscle acts
  // on them): at a state with q̇ = 0, the ground's force on the stance foot
  // equals the x and z rows of M q̈ + g of the human plus both 2 kg foot
  // plates, not of the human alone (which misses ≈ 2·m·g vertically).
  const SagittalWalker& b = walker();
  const WalkingOptions o = coarse();
  DeviceDescription device = describe("ankle-spring");
  device.mass = 2.0;
  device.stiffness = DesignValue::fixed(80.0);
  device.rest_angle = DesignValue::fixed(0.05);
  const WalkingTask task = walking_task(b, o, build_exoskeleton({device}, b.reduced.model, "walking"));
  ASSERT_EQ(task.problem.np(), 0);
  std::vector<double> x = guess_state(task, 0.2);
  for (int i = 9; i < 18; ++i) x[i] = 0.0;
  const std::vector<double> u(task.problem.nu(), 0.0);
  std::vector<double> xdot(task.problem.nx()), out(task.output_names.size());
  task.problem.stages[0].dynamics(0.0, x.data(), u.data(), nullptr, xdot.data());
  task.problem.stages[0].outputs(0.0, x.data(), u.data(), nullptr, out.data());
  const double fx = out[column(task.output_names, "heel_fx_r_N")];
  const double fz = out[column(task.output_names, "heel_fz_r_N")] + out[column(task.output_names, "toe_fz_r_N")];
  Model human = b.reduced.model, with_exo = human;
  apply_segment_inertias(task.exo, human.I, static_cast<const double*>(nullptr), with_exo);
  VecX<double> q(9), zero = VecX<double>::Zero(9), qdd(9);
  for (int i = 0; i < 9; ++i) {
    q[i] = x[i];
    qdd[i] = xdot[9 + i];
  }
  Data dh(human), de(with_exo);
  const VecX<double> need_exo = rnea(with_exo, de, q, zero, qdd);
  const VecX<double> need_human = rnea(human, dh, q, zero, qdd);
  const double g = 9.81;
  EXPECT_NEAR(need_exo[b.root_z], fz, 1e-6 * fz);
  EXPECT_NEAR(need_exo[b.root_x], fx, 1e-6 * fz);
  // The human alone is short of the plates' weight plus their inertia: Σ m (g + a_z)
  // with a_z the ankle joint centre's vertical acceleration (the plates' centre;
  // with q̇ = 0 it is J q̈, here by central differences of its height along q̈).
  double plates = 0;
  for (int side = 0; side < 2; ++side) {
    auto height = [&](double h) {
      forward_kinematics(human, dh, VecX<double>(q + h * qdd));
      return point_position(dh, b.foot_body[side], Eigen::Vector3d(Eigen::Vector3d::Zero())).z();
    };
    plates += 2.0 * (g + (height(1e-6) - height(-1e-6)) / 2e-6);
  }
  EXPECT_GT(plates, 2.0);
  EXPECT_NEAR(fz - need_human[b.root_z], plates, 1e-4 * fz);
  // A massless device: the human's equation balances.
  device.mass = 0.0;
  const WalkingTask light = walking_task(b, o, build_exoskeleton({device}, b.reduced.model, "walking"));
  light.problem.stages[0].dynamics(0.0, x.data(), u.data(), nullptr, xdot.data());
  light.problem.stages[0].outputs(0.0, x.data(), u.data(), nullptr, out.data());
  for (int i = 0; i < 9; ++i) qdd[i] = xdot[9 + i];
  const double fz_light =
      out[column(light.output_names, "heel_fz_r_N")] + out[column(light.output_names, "toe_fz_r_N")];
  EXPECT_NEAR(rnea(human, dh, q, zero, qdd)[b.root_z], fz_light, 1e-6 * fz_light);
}

TEST(OcpWalking, AHipSpringFromTheCatalogueActsOnTheHipsWithoutWalkingCode) {
  // The walking task knows no hip device: the catalogue builds it on the
  // walker's model, and the task applies its torque (the accelerations
  // change) and reports it under the spring's name, τ = −k (θ − θ0).
  const SagittalWalker& b = walker();
  const WalkingOptions o = coarse();
  DeviceDescription hip = describe("hip-spring");
  hip.stiffness = DesignValue::fixed(60.0);
  hip.rest_angle = DesignValue::fixed(0.1);
  const WalkingTask plain = walking_task(b, o);
  const WalkingTask task = walking_task(b, o, build_exoskeleton({hip}, b.reduced.model, "walking"));
  ASSERT_EQ(task.problem.np(), 0);
  EXPECT_EQ(task.output_names.size(), plain.output_names.size() + 2);
  const int l = column(task.output_names, "hip_spring_l_torque_Nm");
  const int r = column(task.output_names, "hip_spring_r_torque_Nm");
  const std::vector<double> x = guess_state(task, 0.2);
  const std::vector<double> u(task.problem.nu(), 0.1);
  std::vector<double> out(task.output_names.size()), xdot(task.problem.nx()), xdot0(task.problem.nx());
  task.problem.stages[0].outputs(0.0, x.data(), u.data(), nullptr, out.data());
  EXPECT_NEAR(out[l], -60.0 * (x[b.hip[0]] - 0.1), 1e-12);
  EXPECT_NEAR(out[r], -60.0 * (x[b.hip[1]] - 0.1), 1e-12);
  task.problem.stages[0].dynamics(0.0, x.data(), u.data(), nullptr, xdot.data());
  plain.problem.stages[0].dynamics(0.0, x.data(), u.data(), nullptr, xdot0.data());
  double change = 0;
  for (int i = 9; i < 18; ++i) change += std::abs(xdot[i] - xdot0[i]);
  EXPECT_GT(change, 1e-3);  // the spring moves the body
  // Free design values: one stiffness and rest angle for both hips.
  const WalkingTask free = walking_task(b, o, build_exoskeleton({describe("hip-spring")}, b.reduced.model, "walking"));
  EXPECT_EQ(free.problem.parameter_names, (std::vector<std::string>{"hip_spring.stiffness", "hip_spring.rest_angle"}));
  EXPECT_EQ(free.guess.parameters.size(), 2u);
}

}  // namespace
}  // namespace bodytwin::predict
