// The device catalogue (devices/catalogue.hpp): descriptions and their
// checks, which models a device fits, the parts it builds (shared designs of
// two-sided devices, clutches) and the outputs named after them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "devices/catalogue.hpp"
#include "devices/device_outputs.hpp"
#include "model/fullbody_template.hpp"
#include "ocp/reduced_model.hpp"

namespace bodytwin::devices {
namespace {

/// The 39-DoF template reduced to `keep` (the way the tasks build their models).
Model reduced(const std::vector<std::string>& keep) {
  ocp::ReduceOptions ro;
  ro.keep = keep;
  return ocp::reduce_model(build_fullbody_model(generic_dimensions(1.73, 81.68)), ro).model;
}

const std::vector<std::string> kSpine = {"lumbar_flexion", "thoracic_flexion"};
const std::vector<std::string> kLegs = {"root_tx",        "root_tz",         "root_tilt",
                                        "hip_flexion_l",  "hip_flexion_r",   "knee_flexion_l",
                                        "knee_flexion_r", "ankle_flexion_l", "ankle_flexion_r"};

TEST(DeviceCatalogue, ListsEveryDeviceWithTheJointsItSpans) {
  EXPECT_EQ(device_names(), "back-spring, ankle-spring, hip-spring, hip-motor");
  EXPECT_EQ(devices_fitting(kSpine), std::vector<std::string>{"back-spring"});
  EXPECT_EQ(devices_fitting(kLegs), (std::vector<std::string>{"ankle-spring", "hip-spring"}));
  for (const auto& t : device_catalogue()) {
    EXPECT_EQ(t.defaults.type, t.name);
    EXPECT_EQ(t.defaults.validate(), "") << t.name;  // the defaults can be built
    EXPECT_FALSE(t.summary.empty());
  }
  try {
    describe("knee-brace");
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "exoskeleton device 'knee-brace' is not in the catalogue; use one of: back-spring, ankle-spring, "
                 "hip-spring, hip-motor");
  }
}

TEST(DeviceCatalogue, ValidateNamesTheValueAsTheCallerCallsItAndWhatToDo) {
  DeviceDescription d = describe("back-spring");
  d.stiffness = DesignValue::free(500, 0, 400);
  EXPECT_NE(d.validate().find("stiffness: the guess 500 is outside the bounds [0, 400]"), std::string::npos)
      << d.validate();
  d = describe("back-spring");
  d.attachment = Attachment::Compliant;
  EXPECT_EQ(d.validate(), "");  // the documented strap defaults
  d.cuff_stiffness = 0;
  EXPECT_EQ(d.validate({{"cuff_stiffness", "--cuff-stiffness"}}),
            "--cuff-stiffness: 0 N/m is outside (0, 1e+06]; give the strap's stiffness (> 0) in N/m");
  d.attachment = Attachment::Rigid;  // the strap's values only matter with a strap
  EXPECT_EQ(d.validate(), "");
  d = describe("back-spring");
  d.attachment = Attachment::Compliant;
  d.cuff_rotational_stiffness = 2e5;
  EXPECT_EQ(d.validate(),
            "cuff_rotational_stiffness: 200000 N·m/rad is outside (0, 100000]; give the strap's stiffness (> 0) in "
            "N·m/rad");
  d.cuff_rotational_stiffness = 1e5;  // the upper limit itself is allowed
  EXPECT_EQ(d.validate(), "");
  d.mass = 0;
  EXPECT_EQ(d.validate({{"mass", "exoskeleton.mass_kg"}}),
            "exoskeleton.mass_kg: a compliant attachment needs a device frame with mass > 0 kg");
  d = describe("hip-spring");
  d.attachment = Attachment::Compliant;
  EXPECT_EQ(d.validate({{"attachment", "--attachment"}}),
            "--attachment: a compliant attachment is available for back-spring only; use rigid");
  d = describe("ankle-spring");
  d.mass = -1;
  EXPECT_NE(d.validate().find("mass: -1 kg;"), std::string::npos) << d.validate();
  d.type = "exo";
  EXPECT_EQ(d.validate({{"type", "--exo"}}),
            "--exo: 'exo' is not in the catalogue; use one of: back-spring, ankle-spring, hip-spring, hip-motor");

  d = describe("hip-motor");
  EXPECT_EQ(d.torque_max, 66.7);  // the study's SPEXOR limit
  d.torque_max = 0;
  EXPECT_EQ(d.validate({{"torque_max", "--motor-torque-max"}}),
            "--motor-torque-max: 0 N·m is outside (0, 1000]; give each motor's peak torque");
  d = describe("hip-motor");
  d.power_max = -1;
  EXPECT_NE(d.validate().find("power_max: -1 W;"), std::string::npos) << d.validate();

  Attachment a = Attachment::Rigid;
  EXPECT_TRUE(parse_attachment("compliant", a));
  EXPECT_EQ(a, Attachment::Compliant);
  EXPECT_FALSE(parse_attachment("soft", a));
  EXPECT_STREQ(to_string(Attachment::Rigid), "rigid");
}

TEST(DeviceCatalogue, ADeviceFitsOnlyAModelWithTheJointsItSpans) {
  const Model spine = reduced(kSpine), legs = reduced(kLegs);
  EXPECT_NO_THROW(build_exoskeleton({describe("back-spring")}, spine, "lifting"));
  try {
    build_exoskeleton({describe("hip-spring")}, spine, "lifting");
    ADD_FAILURE() << "no throw";
  } catch (const ModelError& e) {
    EXPECT_STREQ(e.what(),
                 "exoskeleton hip-spring: the lifting model has no hip_flexion_l, hip_flexion_r, which the device "
                 "spans; use a device whose joints the task moves");
  }
  EXPECT_THROW(build_exoskeleton({describe("back-spring")}, legs, "walking"), ModelError);
  DeviceDescription bad = describe("ankle-spring");
  bad.stiffness = DesignValue::fixed(-5);
  EXPECT_THROW(build_exoskeleton({bad}, legs, "walking"), InputError);
}

/// The whole-body lifter's DoFs with the limbs lumped (named without a side),
/// as predict/whole_body_lifting.hpp reduces them.
Model lumped_whole_body() {
  Model m = reduced(
      {"root_tx", "root_tz", "root_tilt", "lumbar_flexion", "thoracic_flexion", "hip_flexion_r", "knee_flexion_r"});
  for (auto& name : m.dof_name) name = lumped_name(name);
  return m;
}

TEST(DeviceCatalogue, HipDevicesActFromTrunkToThighOnEachSideOfALumpedLeg) {
  const std::vector<std::string> whole = {"root_tx",      "root_tz",        "root_tilt",       "hip_flexion",
                                          "knee_flexion", "lumbar_flexion", "thoracic_flexion"};
  EXPECT_EQ(devices_fitting(whole), (std::vector<std::string>{"back-spring", "hip-spring", "hip-motor"}));
  EXPECT_EQ(lumped_name("hip_flexion_r"), "hip_flexion");
  EXPECT_EQ(lumped_name("lumbar_flexion"), "lumbar_flexion");
  const Model m = lumped_whole_body();
  const int hip = m.require_dof("hip_flexion"), lumbar = m.require_dof("lumbar_flexion");
  const int thoracic = m.require_dof("thoracic_flexion");
  const Exoskeleton motor = build_exoskeleton({describe("hip-motor")}, m, "lifting");
  // Trunk bar + cuff, pelvis module, a thigh bar + cuff per side; both motors on the lumped leg.
  ASSERT_EQ(motor.segments.size(), 4u);
  EXPECT_EQ(motor.segments[0].name, "exo_trunk");
  EXPECT_EQ(motor.segments[1].mass, 2.0);  // the pelvis module carries both drives
  ASSERT_EQ(motor.actuators.size(), 2u);
  for (const auto& a : motor.actuators) {
    EXPECT_EQ(a.dofs, (std::vector<int>{hip, lumbar, thoracic}));  // trunk–thigh angle
    EXPECT_EQ(a.torque_max, 66.7);
    EXPECT_EQ(a.power_max, 150.0);
    EXPECT_EQ(a.segment, 0);
  }
  EXPECT_EQ(motor.actuators[0].reaction_segment, 2);
  EXPECT_EQ(motor.actuators[1].reaction_segment, 3);
  EXPECT_TRUE(motor.springs.empty());  // no parallel spring unless a stiffness is given
  // With a stiffness: a parallel spring per side, one design.
  DeviceDescription with_spring = describe("hip-motor");
  with_spring.stiffness = DesignValue::free(20, 0, 200);
  EXPECT_EQ(build_exoskeleton({with_spring}, m, "lifting").springs.size(), 2u);
  // The hip spring spans the same angle; in walking (spine locked) only the hip.
  const Exoskeleton spring = build_exoskeleton({describe("hip-spring")}, m, "lifting");
  ASSERT_EQ(spring.springs.size(), 2u);
  EXPECT_EQ(spring.springs[1].dofs, (std::vector<int>{hip, lumbar, thoracic}));
  const Model legs = reduced(kLegs);
  const Exoskeleton walking = build_exoskeleton({describe("hip-spring")}, legs, "walking");
  EXPECT_EQ(walking.springs[0].dofs, std::vector<int>{legs.require_dof("hip_flexion_l")});
  EXPECT_EQ(walking.segments.size(), 2u);  // thigh cuffs only: no trunk or pelvis module without the spine
  EXPECT_THROW(build_exoskeleton({describe("hip-motor")}, legs, "walking"), ModelError);
}

TEST(DeviceCatalogue, MotorMomentsReachTheTrunkCuffAndTheirReactionTheThighCuffs) {
  const Model m = lumped_whole_body();
  Exoskeleton exo = build_exoskeleton({describe("hip-motor")}, m, "lifting");
  for (auto& s : exo.segments) s.mass = 0, s.inertia_com.setZero();  // the moments alone
  ocp::Problem pb;
  exo.add_to_problem(pb);
  DataTpl<double> data(m);
  VecX<double> q = VecX<double>::Zero(m.nv()), qd = q;
  q[m.require_dof("hip_flexion")] = 0.8;
  forward_kinematics(m, data, q, qd, VecX<double>(VecX<double>::Zero(m.nv())));
  const std::vector<double> u = {10.0, 30.0};  // hip_motor_l, hip_motor_r [N·m]
  const auto w = interaction_wrenches(exo, m, data, nullptr, u.data(), q, qd);
  EXPECT_NEAR(w[0][1], 40.0, 1e-12);   // trunk: both motors, about +y (trunk flexion axis)
  EXPECT_NEAR(w[2][1], -10.0, 1e-12);  // each thigh cuff: its own motor's reaction
  EXPECT_NEAR(w[3][1], -30.0, 1e-12);
  EXPECT_NEAR(w[1].norm(), 0.0, 1e-12);  // the pelvis module passes no moment
  // The power limit: τ·θ̇ of each motor, θ̇ the sum of the spanned rates.
  const ocp::PathConstraint power = actuator_power_limits(exo, m.nv());
  ASSERT_EQ(power.g.dim(), 2);
  EXPECT_EQ(power.upper, (std::vector<double>{150.0, 150.0}));
  std::vector<double> x(2 * m.nv(), 0.0), g(2);
  x[m.nv() + m.require_dof("hip_flexion")] = 1.5;
  x[m.nv() + m.require_dof("lumbar_flexion")] = 0.5;
  power.g(0.0, x.data(), u.data(), nullptr, g.data());
  EXPECT_NEAR(g[0], 20.0, 1e-12);
  EXPECT_NEAR(g[1], 60.0, 1e-12);
}

TEST(DeviceCatalogue, TwoSidedDevicesShareOneDesignAndClutchOnTheirFoot) {
  const Model legs = reduced(kLegs);
  Exoskeleton exo = build_exoskeleton({describe("ankle-spring"), describe("hip-spring")}, legs, "walking");
  EXPECT_EQ(exo.name, "ankle-spring+hip-spring");
  ASSERT_EQ(exo.springs.size(), 4u);
  ASSERT_EQ(exo.segments.size(), 4u);
  ocp::Problem pb;
  EXPECT_EQ(exo.add_to_problem(pb), 4);  // stiffness and rest angle per device, not per side
  EXPECT_EQ(pb.parameter_names, (std::vector<std::string>{"ankle_spring.stiffness", "ankle_spring.rest_angle",
                                                          "hip_spring.stiffness", "hip_spring.rest_angle"}));
  EXPECT_EQ(exo.springs[0].stiffness.index, exo.springs[1].stiffness.index);
  EXPECT_EQ(exo.springs[2].rest_angle.index, exo.springs[3].rest_angle.index);
  const auto values = exo.design_values();  // every value once, fixed ones too (attachments, preloads, dampings)
  EXPECT_EQ(std::count_if(values.begin(), values.end(), [](const auto& v) { return v.second->optimise; }), 4);
  EXPECT_EQ(values.size(), 4u * 3 + 2u * 4);
  // Each ankle spring pushes on its foot and is engaged while that foot is down; the hip springs always.
  const int foot_l = legs.require_dof("ankle_flexion_l"), foot_r = legs.require_dof("ankle_flexion_r");
  EXPECT_EQ(exo.springs[0].clutch_body, foot_l);
  EXPECT_EQ(exo.springs[2].clutch_body, -1);
  const Exoskeleton single = exo.engaged({foot_r});
  std::vector<std::string> on;
  for (const auto& sp : single.springs) on.push_back(sp.name);
  EXPECT_EQ(on, (std::vector<std::string>{"ankle_spring_r", "hip_spring_l", "hip_spring_r"}));

  // Outputs under the parts' names; a disengaged spring gives 0.
  const std::vector<std::string> names = device_output_names(exo);
  EXPECT_EQ(names, (std::vector<std::string>{"ankle_spring_l_torque_Nm", "ankle_spring_r_torque_Nm",
                                             "hip_spring_l_torque_Nm", "hip_spring_r_torque_Nm"}));
  const std::vector<double> p = {80.0, 0.1, 30.0, -0.2};  // k, θ0 per device
  VecX<double> q = VecX<double>::Zero(legs.nv()), qd = VecX<double>::Zero(legs.nv());
  q[foot_l] = 0.3;
  q[foot_r] = 0.2;
  q[legs.require_dof("hip_flexion_l")] = 0.5;
  std::vector<double> out(names.size());
  device_outputs(exo, single, p.data(), nullptr, q, qd, out.data());
  EXPECT_EQ(out[0], 0.0);
  EXPECT_NEAR(out[1], -80.0 * (0.2 - 0.1), 1e-12);
  EXPECT_NEAR(out[2], -30.0 * (0.5 + 0.2), 1e-12);
  EXPECT_NEAR(out[3], -30.0 * (0.0 + 0.2), 1e-12);
}

}  // namespace
}  // namespace bodytwin::devices
