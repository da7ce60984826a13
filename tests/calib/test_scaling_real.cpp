// Scaling real recordings: OpenSim's walking5.c3d (virtual joint-centre
// markers) and the BTKData functional hip calibration (the sample subject).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "calib/recording.hpp"
#include "calib/scale_inputs.hpp"
#include "calib/scaling_export.hpp"
#include "model/deleva1996.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;
using Eigen::Vector3d;

namespace {
const std::string kData = BODYTWIN_DATA_DIR;

const JointCentreReport& joint(const ScaledSubject& sc, const std::string& name) {
  for (const auto& j : sc.joint_centres)
    if (j.joint == name) return j;
  throw std::runtime_error("no joint centre " + name);
}
}  // namespace

TEST(ScalingReal, Walking5ThighAndShankArePlausibleForItsStature) {
  const auto subject = load_subject(kData + "/subjects/walking5.yaml");
  const ScaledSubject sc = scale_subject_files(subject);
  const double k = subject.stature_m / deleva1996_reference(Sex::Male).stature_m;
  const double thigh_ref = deleva1996_row(Sex::Male, "thigh").length_mm / 1000 * k;
  const double shank_ref = deleva1996_row(Sex::Male, "shank", "KJC-AJC").length_mm / 1000 * k;
  for (int s = 0; s < 2; ++s) {
    std::printf("walking5 %s: thigh %.1f mm (De Leva %.1f), shank %.1f mm (De Leva %.1f)\n", s ? "right" : "left",
                sc.dims.thigh[s] * 1000, thigh_ref * 1000, sc.dims.shank[s] * 1000, shank_ref * 1000);
    EXPECT_NEAR(sc.dims.thigh[s] / thigh_ref, 1.0, 0.15);
    EXPECT_NEAR(sc.dims.shank[s] / shank_ref, 1.0, 0.15);
  }
  // The lab's virtual joint-centre markers were used, not the condyle mid-points.
  EXPECT_EQ(joint(sc, "hip_l").source, "virtual marker LHJC (hip_center_l)");
  EXPECT_EQ(joint(sc, "knee_r").source, "virtual marker RKJC (knee_center_r)");
  EXPECT_NEAR(sc.model.total_mass(), 75.0, 1e-12);
  // No arm or head markers: exactly those segments are reported as defaults.
  EXPECT_EQ(sc.default_segments, (std::vector<std::string>{"head", "upper_arm_l", "forearm_l", "hand_l", "upper_arm_r",
                                                           "forearm_r", "hand_r"}));
  EXPECT_EQ(sc.markers.size(), 34u);
  // The thigh frame runs from the hip centre to LKJC, which the lab placed at
  // the condyle markers' mid-point: in the model that mid-point is (0, 0, -thigh).
  const auto& m = sc.model;
  const Vector3d lfc = m.markers[m.marker_index("LLFC")].position, mfc = m.markers[m.marker_index("LMFC")].position;
  const Vector3d mid = 0.5 * (lfc + mfc);
  std::printf("walking5 left knee: condyle mid-point %.1f mm from LKJC\n",
              (mid - Vector3d(0, 0, -sc.dims.thigh[0])).norm() * 1000);
  EXPECT_LT((mid - Vector3d(0, 0, -sc.dims.thigh[0])).norm(), 1e-3);
  // Condyles on either side of the thigh axis: the lateral one on the left (+y).
  EXPECT_GT(lfc.y(), 0.02);
  EXPECT_LT(mfc.y(), -0.02);
}

// The sample subject: static trial + left-hip star movement (BTKData). The
// fitted hip centre replaces the regression and lands where independent fits
// put it; lengths agree with the Plug-in-Gait values stored in the file.
TEST(ScalingReal, SampleSubjectUsesTheFunctionallyFittedHipCentre) {
  const auto subject = load_subject(kData + "/sample_subject/subject.yaml");
  const ScaledSubject sc = scale_subject_files(subject);
  const auto& hip = joint(sc, "hip_l");
  EXPECT_EQ(hip.source.rfind("functional score from", 0), 0u) << hip.source;
  EXPECT_EQ(joint(sc, "hip_r").source.rfind("Harrington 2007", 0), 0u);
  // Pelvis frame of SOURCES.md: origin mid-ASIS, Y RASI->LASI, Z = X0 x Y (up), X = Y x Z.
  const Recording st = read_recording(subject.static_trial.file);
  const auto m = static_marker_means(st, {}, "static");
  const Vector3d lasi = m.at("LASI"), rasi = m.at("RASI"), mpsi = 0.5 * (m.at("LPSI") + m.at("RPSI"));
  const Vector3d o = 0.5 * (lasi + rasi), Y = (lasi - rasi).normalized();
  const Vector3d Z = (o - mpsi).cross(Y).normalized(), X = Y.cross(Z);
  const Vector3d local = Eigen::Matrix3d((Eigen::Matrix3d() << X, Y, Z).finished()).transpose() * (hip.lab - o) * 1000;
  const Vector3d gamage(-64.8, 99.8, -87.0), score(-64.1, 92.0, -74.2);
  std::printf(
      "sample01 left hip in the pelvis frame: (%.1f, %.1f, %.1f) mm; %.1f mm from the independent "
      "Gamage-Lasenby fit, %.1f mm from the stored SCoRE point\n",
      local.x(), local.y(), local.z(), (local - gamage).norm(), (local - score).norm());
  EXPECT_LT((local - gamage).norm(), 15.0);
  EXPECT_LT((local - score).norm(), 15.0);
  // The functional centre keeps the Harrington 2007 estimate it replaced, for the report's distance
  // column: recomputed here from the single-variable equations in the same pelvis frame.
  const double PW = (lasi - rasi).norm(), PD = (o - mpsi).norm();
  const Vector3d harrington = o + X * (-0.24 * PD - 0.0099) + Z * (-0.30 * PW - 0.0109) + Y * (0.33 * PW + 0.0073);
  ASSERT_TRUE(hip.has_regression);
  EXPECT_EQ(hip.regression_source.rfind("Harrington 2007", 0), 0u) << hip.regression_source;
  EXPECT_LT((hip.regression_lab - harrington).norm(), 1e-9);
  std::printf("sample01 left hip: functional centre %.1f mm from the Harrington 2007 estimate\n",
              (hip.lab - hip.regression_lab).norm() * 1000);
  const auto& hip_r = joint(sc, "hip_r");
  EXPECT_EQ(hip_r.regression_lab, hip_r.lab);  // the regression itself was used
  // Plug-in-Gait's own femur/tibia lengths (PROCESSING group of the static trial) and knee/ankle centres.
  const double pig_femur = 0.3922906, pig_tibia_l = 0.3987205;
  std::printf("sample01 left thigh %.1f mm (Plug-in-Gait femur %.1f), shank %.1f mm (Plug-in-Gait tibia %.1f)\n",
              sc.dims.thigh[0] * 1000, pig_femur * 1000, sc.dims.shank[0] * 1000, pig_tibia_l * 1000);
  EXPECT_NEAR(sc.dims.thigh[0], pig_femur, 0.05 * pig_femur);
  EXPECT_NEAR(sc.dims.shank[0], pig_tibia_l, 0.05 * pig_tibia_l);
  for (const auto& [jc, pig] : std::vector<std::pair<std::string, std::string>>{
           {"knee_l", "LFEO"}, {"ankle_l", "LTIO"}, {"knee_r", "RFEO"}, {"ankle_r", "RTIO"}}) {
    const double d = (joint(sc, jc).lab - m.at(pig)).norm();
    std::printf("sample01 %s: %.1f mm from Plug-in-Gait's %s\n", jc.c_str(), d * 1000, pig.c_str());
    // Plug-in-Gait places the ankle with its chord function and static tibial
    // torsion, not along the pelvis medio-lateral axis: allow 2 cm.
    EXPECT_LT(d, 0.020) << jc;
  }
  EXPECT_NEAR(sc.model.total_mass(), 60.0, 1e-12);
  // The upper body was not recorded: its lengths are defaults, and the report says so.
  EXPECT_EQ(sc.default_segments.size(), 10u);
}

TEST(ScalingReal, AFunctionalTrialFrameRangePastTheFileNamesTheTrialsFramesKey) {
  auto subject = load_subject(kData + "/sample_subject/subject.yaml");
  ASSERT_FALSE(subject.functional_trials.empty());
  subject.functional_trials[0].frames.last = 99999;
  try {
    scale_subject_files(subject);
    FAIL() << "a range past the end of the trial must be refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("functional_trials[0].frames: ["), std::string::npos) << m;
    EXPECT_EQ(m.find("markers.frames"), std::string::npos) << "the key is the trial's, not its marker list's: " << m;
  }
}

// The front view (model.svg) spans the whole person: from the soles to the
// vertex, not from the ankles to the neck (the head, hands and feet are drawn
// their own length past their origin). 5 % of stature: the head segment ends
// at De Leva's vertex and the sole at the foot's length below the ankle.
TEST(ScalingReal, TheFrontViewReachesFromTheSolesToTheVertex) {
  const auto subject = load_subject(kData + "/sample_subject/subject.yaml");
  const ScaledSubject sc = scale_subject_files(subject);
  const FrontView v = model_front_view(sc);
  double top = -INFINITY, bottom = INFINITY;
  for (double z : v.line_z)
    if (std::isfinite(z)) top = std::max(top, z), bottom = std::min(bottom, z);
  std::printf("sample01 front view: %.3f m to %.3f m for a %.3f m person\n", bottom, top, subject.stature_m);
  EXPECT_NEAR(top - bottom, subject.stature_m, 0.05 * subject.stature_m);
  EXPECT_NEAR(bottom, 0.0, 0.05 * subject.stature_m);
  EXPECT_FALSE(v.marker_z.empty());
}
