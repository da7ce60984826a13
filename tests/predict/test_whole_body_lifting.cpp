// The whole-body lifter (predict/whole_body_lifting.hpp): the study's
// sagittal body built from the subject's model, its lumped limbs and
// muscles, and the initial guess that the solves start from. (The solves
// themselves are benchmarks: bench/results/ocp_solves.md.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "devices/catalogue.hpp"
#include "model/constrained_dynamics.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"
#include "model/muscle_set.hpp"
#include "predict/whole_body_lifting.hpp"

namespace bodytwin::predict {
namespace {

/// The study's subject: 1.73 m, 81.68 kg (lifting2017 SOURCES entry).
WholeBodyLifter study_lifter() {
  FullBodyMuscleOptions mo;
  mo.mass_kg = 81.68;
  mo.height_m = 1.73;
  return make_whole_body_lifter(build_fullbody_model(generic_dimensions(1.73, 81.68)), fullbody_muscle_set(mo));
}

TEST(WholeBodyLifter, HasTheStudysDofsWithLumpedLimbsCarryingBothSides) {
  const WholeBodyLifter b = study_lifter();
  const Model& m = b.reduced.model;
  ASSERT_EQ(m.nv(), 12);
  for (const auto& dof : whole_body_lifting_dofs()) EXPECT_GE(m.dof_index(dof), 0) << dof;
  EXPECT_EQ(m.dof_index("hip_flexion_r"), -1);  // lumped: named without the side
  double mass = 0;
  for (const auto& I : m.I) mass += I.m;
  EXPECT_NEAR(mass, 81.68, 1e-9);  // both legs and arms, none lost nor counted twice
  // The lumped thigh weighs two thighs (De Leva 1996: 14.16 % of body mass each).
  EXPECT_NEAR(m.I[m.require_dof("hip_flexion")].m, 2 * 0.1416 * 81.68, 0.05);
  ASSERT_EQ(b.drives.size(), 18u);  // an extensor/flexor pair per hinge
  for (const auto& d : b.drives) {  // both sides' muscles on a lumped limb, one spine
    const std::string& name = m.dof_name[d.dof];
    const bool spine = name == "lumbar_flexion" || name == "thoracic_flexion" || name == "neck_flexion";
    EXPECT_EQ(d.gain, spine ? 1.0 : 2.0) << name;
  }
  EXPECT_LT(b.heel.x(), b.toe.x());  // heel behind toe in the foot frame
}

TEST(WholeBodyLifter, OptionsNameTheBadValueAndTheDevicesThatFit) {
  WholeBodyLiftingOptions o;
  EXPECT_EQ(o.validate(), "");
  EXPECT_EQ(o.lifting.durations, (std::array<double, 3>{1.65, 0.72, 1.17}));  // the study's stages
  o.handle = {-0.2, 0.3};
  EXPECT_EQ(o.validate({{"handle", "--handle"}}),
            "--handle: the box handle must be 0–1.5 m ahead of the heel and 0–1.5 m above the ground");
  o = WholeBodyLiftingOptions();
  o.lifting.box_mass = 200;
  EXPECT_EQ(o.validate().substr(0, 22), "box_mass: 200 kg is ou");
  try {
    whole_body_lifting_task(study_lifter(), o);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).substr(0, 36), "whole-body lifting task: box_mass: 2");
  }
  EXPECT_EQ(devices::devices_fitting(whole_body_lifting_dofs()),
            (std::vector<std::string>{"back-spring", "ankle-spring", "hip-spring", "hip-motor"}));
  // A compliant cuff is the spine lifter's: refused with what to do.
  const WholeBodyLifter b = study_lifter();
  devices::DeviceDescription d = devices::describe("back-spring");
  d.attachment = devices::Attachment::Compliant;
  try {
    whole_body_lifting_task(b, WholeBodyLiftingOptions(), devices::build_exoskeleton({d}, b.reduced.model, "lifting"));
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("use attachment rigid, or --model-detail spine"), std::string::npos);
  }
}

int output_index(const LiftingTask& t, const std::string& name) {
  const auto it = std::find(t.output_names.begin(), t.output_names.end(), name);
  EXPECT_NE(it, t.output_names.end()) << name;
  return static_cast<int>(it - t.output_names.begin());
}

/// The states are the hinges' (the pelvis follows the feet): the task's
/// dynamics must be the constrained dynamics of the whole 12-DoF body with
/// the foot held. Checked against constrained_forward_dynamics of the full
/// model at a moving state of the guess, with the pelvis pose from the
/// outputs and its rates by central differences of that pose along the
/// hinges' rates (error O(h²) ≈ 1e-10; 1e-5 rad/s² leaves room for the
/// differences' rounding, far below a wrong pelvis rate's effect, ~0.1).
TEST(WholeBodyLifter, DynamicsAreTheFullBodysWithTheFootHeld) {
  const WholeBodyLifter b = study_lifter();
  WholeBodyLiftingOptions o;
  o.lifting.intervals = {4, 3, 4};
  const LiftingTask t = whole_body_lifting_task(b, o);
  const ocp::Stage& bend = t.problem.stages[0];
  const size_t k = t.guess.sample_time.size() / 6;  // mid-bend: moving
  const std::vector<double> x = t.guess.sample_states[k], u = t.guess.sample_controls[k];
  ASSERT_GT(std::abs(x[9]), 0.1);
  const int tx = output_index(t, "root_tx_m");
  auto root = [&](double h) {  // pelvis x, z, tilt at the hinge angles moved by h × their rates
    std::vector<double> xs = x, out(bend.outputs.dim());
    for (int j = 0; j < 9; ++j) xs[j] += h * x[9 + j];
    bend.outputs(0.0, xs.data(), u.data(), nullptr, out.data());
    return Eigen::Vector3d(out[tx], out[tx + 1], out[tx + 2]);
  };
  const Model& m = b.reduced.model;
  VecX<double> q(12), qd(12), tau = VecX<double>::Zero(12);
  const double h = 1e-5;
  const Eigen::Vector3d r0 = root(0), rd = (root(h) - root(-h)) / (2 * h);
  for (int i = 0; i < 3; ++i) {
    q[i] = r0[i];
    qd[i] = rd[i];
  }
  for (int j = 0; j < 9; ++j) {
    q[3 + j] = x[j];
    qd[3 + j] = x[9 + j];
  }
  add_drive_torques(
      b.drives, b.muscles, static_cast<const double*>(nullptr), [&](size_t i) { return u[i]; }, q, qd, tau);
  // The held points: heel (x, z) and toe (z) where they are upright.
  DataTpl<double> data(m);
  forward_kinematics(m, data, VecX<double>(VecX<double>::Zero(12)));
  const std::vector<Constraint> feet = {
      point_constraint<double>("heel", b.foot_body, b.heel, point_position(data, b.foot_body, b.heel),
                               {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()}),
      point_constraint<double>("toe", b.foot_body, b.toe, point_position(data, b.foot_body, b.toe),
                               {Eigen::Vector3d::UnitZ()})};
  ConstraintData cd(m, feet);
  constrained_forward_dynamics(m, data, cd, feet, q, qd, tau);
  EXPECT_LT(cd.position.norm(), 1e-12);  // the outputs' pelvis puts the foot on its points
  EXPECT_LT(cd.velocity.norm(), 1e-8);   // and moves it with the hinges
  std::vector<double> xdot(18);
  bend.dynamics(0.0, x.data(), u.data(), nullptr, xdot.data());
  for (int j = 0; j < 9; ++j) {
    EXPECT_EQ(xdot[j], x[9 + j]);
    EXPECT_NEAR(xdot[9 + j], data.qdd[3 + j], 1e-5) << t.problem.state_names[j];
  }
}

/// The guess the solves start from: the grasp pose puts the grip on the
/// handle with the feet flat and the centre of mass over the foot, and its
/// activations hold the pause statically (the pause's velocities are fixed
/// at 0, so a guess that does not hold would start every pause interval
/// infeasible).
TEST(WholeBodyLifter, GuessHoldsTheGraspPoseWithTheFeetFlat) {
  const WholeBodyLifter b = study_lifter();
  WholeBodyLiftingOptions o;
  o.lifting.intervals = {4, 3, 4};
  const LiftingTask t = whole_body_lifting_task(b, o);
  const Problem& pb = t.problem;
  ASSERT_EQ(pb.nx(), 18);  // the hinges' angles and rates: the pelvis follows the feet
  ASSERT_EQ(pb.nu(), 18);
  for (const auto& st : pb.stages) EXPECT_TRUE(st.stiff);  // SDIRK2 (see the task)
  const auto& g = t.guess;
  int pause_samples = 0;
  for (size_t k = 0; k < g.sample_time.size(); ++k) {
    const double time = g.sample_time[k];
    const bool pause = time > 1.65 + 1e-9 && time < 1.65 + 0.72 - 1e-9;
    if (!pause) continue;
    ++pause_samples;
    const std::vector<double>& x = g.sample_states[k];
    std::vector<double> xdot(18), grip(2), feet(4), out(pb.stages[1].outputs.dim());
    pb.stages[1].dynamics(time, x.data(), g.sample_controls[k].data(), nullptr, xdot.data());
    for (int i = 9; i < 18; ++i) EXPECT_NEAR(xdot[i], 0.0, 1e-6) << pb.state_names[i];  // held statically
    ASSERT_EQ(pb.point_constraints.size(), 1u);  // the grip, at the pause's first node
    pb.point_constraints[0].g(time, x.data(), g.sample_controls[k].data(), nullptr, grip.data());
    EXPECT_NEAR(grip[0], 0.0, 1e-6);  // grip on the handle
    EXPECT_NEAR(grip[1], 0.0, 1e-6);
    pb.stages[1].path[0].g(time, x.data(), g.sample_controls[k].data(), nullptr, feet.data());
    EXPECT_GT(feet[0], 0.0);  // heel and toe both pressed: the centre of pressure inside the foot
    EXPECT_GT(feet[1], 0.0);
    // Bent mostly at the hip, as the study's subjects (pelvis 1.25, lumbar 0.4 rad in data/lifting2017/id).
    pb.stages[1].outputs(time, x.data(), g.sample_controls[k].data(), nullptr, out.data());
    EXPECT_GT(out[output_index(t, "root_tilt_rad")], 0.6);
  }
  EXPECT_GT(pause_samples, 3);
}

}  // namespace
}  // namespace bodytwin::predict
