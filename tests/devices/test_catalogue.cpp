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
  EXPECT_EQ(device_names(), "back-spring, ankle-spring, hip-spring");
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
                 "hip-spring");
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
            "--exo: 'exo' is not in the catalogue; use one of: back-spring, ankle-spring, hip-spring");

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
