// Subject-specific scaling from static landmark positions (synthetic trials
// generated from a known model, so every recovered value has an exact answer).
#include <gtest/gtest.h>

#include <cmath>

#include "calib/scaling.hpp"
#include "core/error.hpp"
#include "scaling_fixture.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;
using bodytwin::testing::synthetic_person;
using bodytwin::testing::synthetic_subject_yaml;
using Eigen::Vector3d;

namespace {
SubjectDescription subject_from(const std::string& yaml) { return parse_subject(yaml, "subject.yaml", "."); }

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

std::vector<Vector3d> joint_offsets(const Model& m) {
  std::vector<Vector3d> v;
  for (const auto& X : m.X_tree) v.push_back(X.r);
  return v;
}
}  // namespace

// Markers sitting exactly on a known body must give that body back: every
// length, joint offset, inertia and marker position, although the lab is y-up
// and turned.
TEST(Scaling, RecoversTheModelThatGeneratedTheStaticTrial) {
  const auto person = synthetic_person(1.80, 80.0, Sex::Male);
  const auto subject = subject_from(synthetic_subject_yaml(1.80, 80.0, "male", bodytwin::testing::kExactLandmarks,
                                                           bodytwin::testing::kTemplateSegments));
  const ScaledSubject sc = scale_subject(subject, person.markers);
  EXPECT_TRUE(sc.default_segments.empty()) << sc.default_segments.front();
  const auto& a = sc.dims;
  const auto& b = person.dims;
  EXPECT_NEAR(a.lower_trunk, b.lower_trunk, 1e-9);
  EXPECT_NEAR(a.middle_trunk, b.middle_trunk, 1e-9);
  EXPECT_NEAR(a.upper_trunk, b.upper_trunk, 1e-9);
  EXPECT_NEAR(a.neck, b.neck, 1e-9);
  EXPECT_NEAR(a.head, b.head, 1e-9);
  for (int s = 0; s < 2; ++s) {
    EXPECT_NEAR(a.upper_arm[s], b.upper_arm[s], 1e-9);
    EXPECT_NEAR(a.forearm[s], b.forearm[s], 1e-9);
    EXPECT_NEAR(a.hand[s], b.hand[s], 1e-9);
    EXPECT_NEAR(a.thigh[s], b.thigh[s], 1e-9);
    EXPECT_NEAR(a.shank[s], b.shank[s], 1e-9);
    EXPECT_NEAR(a.foot_length[s], b.foot_length[s], 1e-9);
    EXPECT_NEAR(a.heel_offset[s], b.heel_offset[s], 1e-9);
    EXPECT_NEAR(a.ankle_height[s], b.ankle_height[s], 1e-9);
  }
  const auto ja = joint_offsets(sc.model), jb = joint_offsets(person.model);
  ASSERT_EQ(ja.size(), jb.size());
  for (size_t i = 0; i < ja.size(); ++i) EXPECT_LT((ja[i] - jb[i]).norm(), 1e-9) << sc.model.body_name[i];
  for (int i = 0; i < sc.model.nv(); ++i) {
    EXPECT_NEAR(sc.model.I[i].m, person.model.I[i].m, 1e-9);
    EXPECT_LT((sc.model.I[i].h - person.model.I[i].h).norm(), 1e-9);
    EXPECT_LT((sc.model.I[i].I - person.model.I[i].I).norm(), 1e-9) << sc.model.body_name[i];
  }
  // Markers back in their segment frames, on the bodies the template had them on.
  ASSERT_EQ(sc.markers.size(), 34u);
  for (const auto& pm : sc.markers) {
    const auto& want = person.model.markers[person.model.marker_index(pm.name)];
    const auto& got = sc.model.markers[sc.model.marker_index(pm.name)];
    EXPECT_EQ(got.body, want.body) << pm.name;
    EXPECT_LT((got.position - want.position).norm(), 1e-9) << pm.name;
  }
  EXPECT_GE(sc.model.marker_index("LHEEL_CONTACT"), 0);  // contact points are kept
  // Sources name how each joint centre was found.
  for (const auto& jc : sc.joint_centres)
    if (jc.joint == "hip_l") {
      EXPECT_NE(jc.source.find("virtual marker LHJC"), std::string::npos);
    }
}

TEST(Scaling, TotalMassIsExactlyTheSubjectsMass) {
  const auto person = synthetic_person(1.62, 58.3, Sex::Female);
  for (const char* sex : {"male", "female"}) {
    const auto subject = subject_from(synthetic_subject_yaml(1.62, 58.3, sex, bodytwin::testing::kExactLandmarks,
                                                             bodytwin::testing::kTemplateSegments));
    const ScaledSubject sc = scale_subject(subject, person.markers);
    EXPECT_NEAR(sc.model.total_mass(), 58.3, 1e-12) << sex;
    double sum = 0;
    for (const auto& s : sc.segments) sum += s.inertial.mass;
    EXPECT_NEAR(sum, 58.3, 1e-12) << sex;
  }
}

// Only the pelvis markers: Harrington's regression places the hips, and every
// other length is a stature default that the report lists.
TEST(Scaling, HarringtonHipCentresAndReportedDefaults) {
  const Vector3d asis_l(0.30, 0.13, 1.00), asis_r(0.30, -0.12, 1.00), psis_l(0.13, 0.045, 1.03),
      psis_r(0.13, -0.045, 1.03);
  const StaticMarkers mk = {{"LASI", asis_l}, {"RASI", asis_r}, {"LPSI", psis_l}, {"RPSI", psis_r}};
  const auto subject = subject_from(synthetic_subject_yaml(
      1.75, 70.0, "male", "    asis_l: LASI\n    asis_r: RASI\n    psis_l: LPSI\n    psis_r: RPSI\n",
      "    pelvis: [LASI, RASI, LPSI, RPSI]\n"));
  const ScaledSubject sc = scale_subject(subject, mk);
  // Hand computation in the ISB pelvis frame (origin mid-ASIS, x anterior, y up, z right), mm.
  const Vector3d mid = 0.5 * (asis_l + asis_r), z_right = (asis_r - asis_l).normalized();
  const Vector3d x_ant =
      ((mid - 0.5 * (psis_l + psis_r)) - (mid - 0.5 * (psis_l + psis_r)).dot(z_right) * z_right).normalized();
  const Vector3d y_up = z_right.cross(x_ant);
  const double PW = (asis_l - asis_r).norm() * 1000, PD = (mid - 0.5 * (psis_l + psis_r)).norm() * 1000;
  const Vector3d want_r =
      mid + (x_ant * (-0.24 * PD - 9.9) + y_up * (-0.30 * PW - 10.9) + z_right * (0.33 * PW + 7.3)) / 1000;
  const Vector3d want_l =
      mid + (x_ant * (-0.24 * PD - 9.9) + y_up * (-0.30 * PW - 10.9) - z_right * (0.33 * PW + 7.3)) / 1000;
  int found = 0;
  for (const auto& jc : sc.joint_centres) {
    if (jc.joint == "hip_r") {
      EXPECT_LT((jc.lab - want_r).norm(), 1e-12);
      ++found;
    }
    if (jc.joint == "hip_l") {
      EXPECT_LT((jc.lab - want_l).norm(), 1e-12);
      ++found;
    }
    if (jc.joint.rfind("hip", 0) == 0) {
      EXPECT_NE(jc.source.find("Harrington 2007"), std::string::npos);
    }
  }
  EXPECT_EQ(found, 2);
  EXPECT_NEAR(sc.dims.hip_half_width, 0.5 * (want_l - want_r).norm(), 1e-12);
  // Everything but the pelvis width is a default; the trunk too (no trunk landmarks).
  EXPECT_EQ(sc.default_segments.size(), 16u);
  const auto generic = generic_dimensions(1.75, 70.0, Sex::Male);
  EXPECT_NEAR(sc.dims.thigh[0], generic.thigh[0], 1e-12);
  EXPECT_NEAR(sc.model.total_mass(), 70.0, 1e-12);
  // Markers of segments without a frame are reported, pelvis markers placed.
  EXPECT_EQ(sc.markers.size(), 4u);
}

TEST(Scaling, KneeCentreFromTheLateralMarkerAndTheMeasuredWidth) {
  auto person = synthetic_person(1.80, 80.0, Sex::Male);
  std::string lm = bodytwin::testing::kExactLandmarks;
  for (const char* medial : {"    knee_medial_l: LKNEM\n", "    knee_medial_r: RKNEM\n"})
    lm.erase(lm.find(medial), std::string(medial).size());
  // Lateral markers 5 cm from the centre: width + marker diameter = 10 cm.
  std::string yaml = synthetic_subject_yaml(1.80, 80.0, "male", lm, bodytwin::testing::kTemplateSegments);
  yaml += "measurements:\n  marker_diameter_m: 0.014\n  knee_width_m: 0.086\n";
  const ScaledSubject sc = scale_subject(subject_from(yaml), person.markers);
  EXPECT_NEAR(sc.dims.thigh[0], person.dims.thigh[0], 1e-9);
  EXPECT_NEAR(sc.dims.shank[1], person.dims.shank[1], 1e-9);
}

TEST(Scaling, WarnsAboutImplausibleBmiAndAsymmetry) {
  auto person = synthetic_person(1.80, 80.0, Sex::Male);
  // Move the right ankle markers down by 8 cm: right shank 8 cm longer.
  const Vector3d down = bodytwin::testing::to_lab(Vector3d(0, 0, -0.08)) - bodytwin::testing::to_lab(Vector3d::Zero());
  for (const char* m : {"RMALL", "RMALM"}) person.markers[m] += down;
  const auto subject = subject_from(synthetic_subject_yaml(1.80, 250.0, "male", bodytwin::testing::kExactLandmarks,
                                                           bodytwin::testing::kTemplateSegments));
  const ScaledSubject sc = scale_subject(subject, person.markers);
  bool bmi = false, shank = false;
  for (const auto& w : sc.warnings) {
    bmi = bmi || w.find("body-mass index") != std::string::npos;
    shank = shank || w.rfind("shank:", 0) == 0;
  }
  EXPECT_TRUE(bmi);
  EXPECT_TRUE(shank);
}

TEST(Scaling, UnknownOrInvisibleMarkersNameTheField) {
  auto person = synthetic_person();
  std::string lm = bodytwin::testing::kExactLandmarks;
  lm.replace(lm.find("asis_l: LASI"), 12, "asis_l: LASX");
  const auto s1 = subject_from(synthetic_subject_yaml(1.8, 80, "male", lm, bodytwin::testing::kTemplateSegments));
  const std::string m1 = message_of([&] { scale_subject(s1, person.markers); });
  EXPECT_NE(m1.find("subject.yaml: marker_set.landmarks.asis_l: marker 'LASX' is not in the static trial"),
            std::string::npos)
      << m1;
  person.markers["LTHI"] = Vector3d::Constant(std::nan(""));
  const auto s2 = subject_from(synthetic_subject_yaml(1.8, 80, "male", bodytwin::testing::kExactLandmarks,
                                                      bodytwin::testing::kTemplateSegments));
  const std::string m2 = message_of([&] { scale_subject(s2, person.markers); });
  EXPECT_NE(m2.find("subject.yaml: marker_set.segments.thigh_l[0]: marker 'LTHI' is never visible"), std::string::npos)
      << m2;
}

TEST(Scaling, MissingPelvisLandmarksNameTheField) {
  const auto person = synthetic_person();
  std::string lm = bodytwin::testing::kExactLandmarks;
  lm.erase(lm.find("    psis_l: LPSI\n"), 17);
  const auto s = subject_from(synthetic_subject_yaml(1.8, 80, "male", lm, bodytwin::testing::kTemplateSegments));
  const std::string m = message_of([&] { scale_subject(s, person.markers); });
  EXPECT_NE(m.find("subject.yaml: marker_set.landmarks: missing landmark 'psis_l'"), std::string::npos) << m;
  ScalingOptions bad;
  bad.max_asymmetry = 0;
  EXPECT_FALSE(bad.validate().empty());
  EXPECT_THROW(scale_subject(s, person.markers, {}, bad), InputError);
}

// A functional centre overrides the virtual marker, and its source is reported.
TEST(Scaling, KnownJointCentresTakePrecedence) {
  const auto person = synthetic_person();
  const auto subject = subject_from(synthetic_subject_yaml(1.80, 80.0, "male", bodytwin::testing::kExactLandmarks,
                                                           bodytwin::testing::kTemplateSegments));
  const Vector3d shift =
      bodytwin::testing::to_lab(Vector3d(0.0, 0.0, 0.02)) - bodytwin::testing::to_lab(Vector3d::Zero());
  const Vector3d hip = person.markers.at("LHJC") + shift;  // 2 cm higher
  const ScaledSubject sc = scale_subject(subject, person.markers, {{"hip_l", {hip, "functional SCoRE (test)"}}});
  EXPECT_NEAR(sc.dims.thigh[0], person.dims.thigh[0] + 0.02, 1e-9);
  bool reported = false;
  for (const auto& jc : sc.joint_centres)
    reported = reported || (jc.joint == "hip_l" && jc.source == "functional SCoRE (test)");
  EXPECT_TRUE(reported);
}
