// Scaling real recordings: OpenSim's walking5.c3d (virtual joint-centre
// markers) and the BTKData functional hip calibration (the sample subject).
#include <gtest/gtest.h>

#include <cstdio>

#include "calib/scale_inputs.hpp"
#include "model/deleva1996.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;
using Eigen::Vector3d;

namespace {
const std::string kData = BODYTWIN_DATA_DIR;

const JointCenterReport& joint(const ScaledSubject& sc, const std::string& name) {
  for (const auto& j : sc.joint_centers)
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
  EXPECT_EQ(sc.default_segments,
            (std::vector<std::string>{"head", "upper_arm_l", "forearm_l", "hand_l", "upper_arm_r", "forearm_r", "hand_r"}));
  EXPECT_EQ(sc.markers.size(), 34u);
  // The thigh frame runs from the hip centre to LKJC, which the lab placed at
  // the condyle markers' mid-point: in the model that mid-point is (0, 0, -thigh).
  const auto& m = sc.model;
  const Vector3d lfc = m.markers[m.marker_index("LLFC")].position, mfc = m.markers[m.marker_index("LMFC")].position;
  const Vector3d mid = 0.5 * (lfc + mfc);
  std::printf("walking5 left knee: condyle mid-point %.1f mm from LKJC\n", (mid - Vector3d(0, 0, -sc.dims.thigh[0])).norm() * 1000);
  EXPECT_LT((mid - Vector3d(0, 0, -sc.dims.thigh[0])).norm(), 1e-3);
  // Condyles on either side of the thigh axis: the lateral one on the left (+y).
  EXPECT_GT(lfc.y(), 0.02);
  EXPECT_LT(mfc.y(), -0.02);
}
