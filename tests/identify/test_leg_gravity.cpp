// The leg's gravity torque removed from dynamometer torques (`--gravity limb`,
// identify/muscle_identification.hpp leg_gravity) against an independent
// route: the gravity torques of the subject's 39-DoF template model
// (model/nle.hpp) with the same De Leva segments.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "identify/muscle_identification.hpp"
#include "model/data.hpp"
#include "model/fullbody_template.hpp"
#include "model/nle.hpp"

namespace bodytwin::identify {
namespace {

calib::SubjectDescription lifting_subject() {
  calib::SubjectDescription s;
  s.mass_kg = 81.68;
  s.stature_m = 1.73;
  s.sex = Sex::Male;
  return s;
}

/// Gravity's torque on `dof` [N·m] (the negative of the holding torque g(q))
/// with only that DoF away from the upright zero pose.
double model_gravity_torque(const calib::SubjectDescription& s, const std::string& dof, double q) {
  const Model model = build_fullbody_model(generic_dimensions(s.stature_m, s.mass_kg, s.sex));
  Data data(model);
  Eigen::VectorXd pose = Eigen::VectorXd::Zero(model.nq());
  const int i = model.dof_index(dof);
  pose[i] = q;
  return -gravity_torques(model, data, pose)[i];
}

// The tolerance: leg_gravity puts the foot's mass at the ankle, the model at
// its own centre of mass ≈ 4 cm further along the limb and ≈ 5 cm across
// it; that moves the lever of the whole leg by ≲ 3 % and of the shank + foot
// by ≲ 5 % (measured: 50.06 vs 50.43 N·m at the hip, 11.41 vs 11.78 at the
// knee, horizontal). A missing segment (thigh: 11.6 kg) or a wrong sign is far
// outside.
struct LegCase {
  const char* joint;
  const char* dof;
  double tolerance;
};

class LegGravity : public ::testing::TestWithParam<LegCase> {};

TEST_P(LegGravity, MatchesTheTemplateModelsGravityTorque) {
  const LegCase c = GetParam();
  const calib::SubjectDescription s = lifting_subject();
  // Horizontal at 90° of flexion (thigh forward, or shank backward), gravity
  // then turns the limb towards extension (−q).
  const auto g = leg_gravity(s, c.joint, M_PI / 2, -1);
  for (double q : {M_PI / 2, M_PI / 2 - 0.5, 0.3}) {
    const double ours = g[0] * std::cos(q) + g[1] * std::sin(q);
    const double model = model_gravity_torque(s, c.dof, q);
    EXPECT_NEAR(ours, model, c.tolerance * std::abs(model_gravity_torque(s, c.dof, M_PI / 2)))
        << c.joint << " at q = " << q;
  }
}

INSTANTIATE_TEST_SUITE_P(Lifting2017Subject, LegGravity,
                         ::testing::Values(LegCase{"hip", "hip_flexion_r", 0.03},
                                           LegCase{"knee", "knee_flexion_r", 0.05}),
                         [](const auto& info) { return std::string(info.param.joint); });

TEST(LegGravityInput, AnkleIsRefusedWithWhatToUseInstead) {
  try {
    leg_gravity(lifting_subject(), "ankle", 0, 1);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--gravity fit"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ankle"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bodytwin::identify
