// Real data: the BTKData functional left-hip trial (FunctionalLHip.c3d)
// against the hip centres a commercial system stored in FunctionalWalk.c3d of
// the same subject (data/functional/PROVENANCE.md).
//
// Pelvis frame of the comparison (the one SOURCES.md's figures are given in,
// checked below): origin mid-ASIS; Y from RASI to LASI; Z normal to the plane
// through both ASIS and the mid-PSIS, pointing up (Z = X₀ × Y with X₀ from
// mid-PSIS to mid-ASIS); X = Y × Z, anterior.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>

#include "calib/functional_joint.hpp"
#include "calib/recording.hpp"

namespace bc = bodytwin::calib;

namespace {

const std::string kDir = std::string(BODYTWIN_DATA_DIR) + "/functional/";

struct Frame {
  Eigen::Matrix3d R;  // columns X, Y, Z in the coordinates of the points given
  Eigen::Vector3d o;
};

Frame pelvis_frame(const Eigen::Vector3d& lasi, const Eigen::Vector3d& rasi, const Eigen::Vector3d& lpsi,
                   const Eigen::Vector3d& rpsi) {
  Frame f;
  f.o = 0.5 * (lasi + rasi);
  const Eigen::Vector3d y = (lasi - rasi).normalized();
  const Eigen::Vector3d z = (f.o - 0.5 * (lpsi + rpsi)).cross(y).normalized();
  f.R << y.cross(z), y, z;
  return f;
}

std::vector<bc::MarkerTrajectory> trajectories(const bc::Recording& r, const std::vector<std::string>& names) {
  std::vector<bc::MarkerTrajectory> out;
  for (const auto& n : names) out.emplace_back(r.marker(n).position.transpose().cast<double>());
  return out;
}

// Mean of a stored virtual point in the per-frame pelvis frame, mm.
Eigen::Vector3d stored_in_pelvis(const bc::Recording& walk, const std::string& name) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (Eigen::Index i = 0; i < walk.frames(); ++i) {
    const auto P = [&](const char* m) { return walk.marker(m).at(i); };
    const Eigen::Vector3d v = walk.marker(name).at(i);
    if (!v.allFinite() ||
        !(P("LASI").allFinite() && P("RASI").allFinite() && P("LPSI").allFinite() && P("RPSI").allFinite()))
      continue;
    const Frame f = pelvis_frame(P("LASI"), P("RASI"), P("LPSI"), P("RPSI"));
    sum += f.R.transpose() * (v - f.o);
    ++n;
  }
  return sum / n * 1e3;
}

const std::vector<std::string> kPelvis{"LASI", "RASI", "LPSI", "RPSI"};
const std::vector<std::string> kThigh{"LF01", "LF02", "LF03", "LF04", "LF05"};

}  // namespace

TEST(FunctionalReal, StoredHipCentresMatchSourcesInThePelvisFrame) {
  const bc::Recording walk = bc::read_recording(kDir + "FunctionalWalk.c3d");
  // SOURCES.md: Gamage (-67.1, 100.7, -79.5), SCoRE (-64.1, 92.0, -74.2), LFEP (-45.5, 85.8, -94.3) mm.
  EXPECT_LT((stored_in_pelvis(walk, "LeftHipCenterGamage") - Eigen::Vector3d(-67.1, 100.7, -79.5)).norm(), 0.2);
  EXPECT_LT((stored_in_pelvis(walk, "LeftHipCenterScore") - Eigen::Vector3d(-64.1, 92.0, -74.2)).norm(), 0.2);
  EXPECT_LT((stored_in_pelvis(walk, "LFEP") - Eigen::Vector3d(-45.5, 85.8, -94.3)).norm(), 0.2);
}

TEST(FunctionalReal, LeftHipCentreWithin10mmOfTheStoredGamageAndScoreEstimates) {
  const bc::Recording walk = bc::read_recording(kDir + "FunctionalWalk.c3d");
  const Eigen::Vector3d gamage = stored_in_pelvis(walk, "LeftHipCenterGamage");
  const Eigen::Vector3d score = stored_in_pelvis(walk, "LeftHipCenterScore");
  const Eigen::Vector3d lfep = stored_in_pelvis(walk, "LFEP");

  const bc::Recording hip = bc::read_recording(kDir + "FunctionalLHip.c3d");
  ASSERT_EQ(hip.frames(), 1577);
  const auto pm = trajectories(hip, kPelvis), cm = trajectories(hip, kThigh);
  const bc::SegmentGeometry pg = bc::geometry_from_first_frame(pm, kPelvis, "pelvis");
  const bc::SegmentPoses p = bc::fit_segment_poses(pm, pg);
  const bc::SegmentPoses c = bc::fit_segment_poses(cm, bc::geometry_from_first_frame(cm, kThigh, "thigh"));
  EXPECT_EQ(p.skipped + c.skipped, 0);
  // The pelvis frame built from the reference geometry (segment coordinates).
  const Frame f = pelvis_frame(pg.local.col(0), pg.local.col(1), pg.local.col(2), pg.local.col(3));

  struct Case {
    bc::JointMethod method;
    bool refine;
    const char* name;
  };
  for (const Case k : {Case{bc::JointMethod::Score, true, "SCoRE refined (CLI default)"},
                       Case{bc::JointMethod::Score, false, "SCoRE closed form"},
                       Case{bc::JointMethod::Sphere, false, "sphere closed form"},
                       Case{bc::JointMethod::Sphere, true, "sphere refined"}}) {
    bc::FunctionalJointOptions o;
    o.method = k.method;
    o.refine = k.refine;
    o.bootstrap_samples = 100;
    const bc::FunctionalJointSummary r = bc::estimate_functional_joint(p, c, cm, o);
    const Eigen::Vector3d mine = f.R.transpose() * (r.centre_parent - f.o) * 1e3;
    std::printf(
        "[ figures  ] %s: (%.1f, %.1f, %.1f) mm in the pelvis frame; %.1f mm from stored Gamage, %.1f mm from "
        "stored SCoRE, %.1f mm from LFEP; RMS residual %.2f mm, 95%% radius %.2f mm\n",
        k.name, mine.x(), mine.y(), mine.z(), (mine - gamage).norm(), (mine - score).norm(), (mine - lfep).norm(),
        r.rms_residual * 1e3, r.ci95.radius * 1e3);
    EXPECT_TRUE(r.warnings.empty());
    if (k.method == bc::JointMethod::Score) {
      EXPECT_LT((mine - gamage).norm(), 10.0) << k.name;
      EXPECT_LT((mine - score).norm(), 10.0) << k.name;
    } else if (!k.refine) {
      EXPECT_LT((mine - gamage).norm(), 10.0) << k.name;
    }
  }
}
