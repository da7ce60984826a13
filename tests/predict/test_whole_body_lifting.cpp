// The whole-body lifter (predict/whole_body_lifting.hpp): the study's
// sagittal body built from the subject's model, its lumped limbs and
// muscles, and the initial guess that the solves start from. (The solves
// themselves are benchmarks: bench/results/ocp_solves.md.)
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "devices/catalogue.hpp"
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
  ASSERT_EQ(pb.nx(), 24);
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
    std::vector<double> xdot(24), grip(2), feet(4);
    pb.stages[1].dynamics(time, x.data(), g.sample_controls[k].data(), nullptr, xdot.data());
    for (int i = 12; i < 24; ++i) EXPECT_NEAR(xdot[i], 0.0, 1e-6) << pb.state_names[i];  // held statically
    pb.stages[1].path.back().g(time, x.data(), g.sample_controls[k].data(), nullptr, grip.data());
    EXPECT_NEAR(grip[0], 0.0, 1e-6);  // grip on the handle
    EXPECT_NEAR(grip[1], 0.0, 1e-6);
    pb.stages[1].path[0].g(time, x.data(), g.sample_controls[k].data(), nullptr, feet.data());
    EXPECT_GT(feet[0], 0.0);  // heel and toe both pressed: the centre of pressure inside the foot
    EXPECT_GT(feet[1], 0.0);
    // Bent mostly at the hip, as the study's subjects (pelvis 1.25, lumbar 0.4 rad in data/lifting2017/id).
    EXPECT_GT(x[b.root_pitch], 0.6);
  }
  EXPECT_GT(pause_samples, 3);
}

}  // namespace
}  // namespace bodytwin::predict
