// Segment pose fitting (calib/segment_pose.hpp): exact recovery, missing
// markers, skipped frames and the reference-geometry errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "calib/segment_pose.hpp"
#include "core/error.hpp"
#include "model/spatial.hpp"

namespace bc = bodytwin::calib;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Four non-coplanar markers (m) and N frames of a known rigid motion.
struct Motion {
  Eigen::Matrix3Xd lab0;
  std::vector<bc::MarkerTrajectory> markers;
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> t;
};

Motion make_motion(int n) {
  Motion m;
  m.lab0.resize(3, 4);
  m.lab0 << 0.1, -0.05, 0.02, 0.0,  //
      0.2, 0.25, 0.32, 0.18,        //
      1.0, 1.02, 0.95, 0.9;
  const Eigen::Vector3d centroid = m.lab0.rowwise().mean();
  m.markers.assign(4, bc::MarkerTrajectory(n, 3));
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix3d R =
        bodytwin::rotation_about_axis<double>(Eigen::Vector3d(0.3, -0.5, 0.8).normalized(), 0.02 * i);
    const Eigen::Vector3d t = centroid + Eigen::Vector3d(0.01 * i, -0.002 * i, 0.001 * i);
    m.R.push_back(R);
    m.t.push_back(t);
    for (int k = 0; k < 4; ++k) m.markers[k].row(i) = (R * (m.lab0.col(k) - centroid) + t).transpose();
  }
  return m;
}

}  // namespace

TEST(SegmentPose, RecoversAKnownRigidMotionExactly) {
  const Motion m = make_motion(50);
  const bc::SegmentGeometry g = bc::geometry_from_first_frame(m.markers, {"A", "B", "C", "D"}, "test");
  EXPECT_NEAR((g.origin_lab - m.lab0.rowwise().mean()).norm(), 0.0, 1e-12);
  const bc::SegmentPoses p = bc::fit_segment_poses(m.markers, g);
  ASSERT_EQ(p.frames(), 50);
  EXPECT_EQ(p.skipped, 0);
  for (int i = 0; i < 50; ++i) {
    EXPECT_NEAR((p.R[i] - m.R[i]).norm(), 0.0, 1e-10) << i;
    EXPECT_NEAR((p.t[i] - m.t[i]).norm(), 0.0, 1e-10) << i;
    EXPECT_NEAR(p.residual(i), 0.0, 1e-10);
    EXPECT_NEAR(p.R[i].determinant(), 1.0, 1e-12);
  }
}

TEST(SegmentPose, ResidualIsTheRmsMarkerDistanceOfTheFit) {
  Motion m = make_motion(3);
  const bc::SegmentGeometry g = bc::geometry_from_first_frame(m.markers, {}, "test");
  // Moving one marker of frame 2 by 4 mm along the centroid direction cannot be
  // absorbed by a rigid motion; the residual must be of that order but smaller.
  m.markers[0](2, 0) += 0.004;
  const bc::SegmentPoses p = bc::fit_segment_poses(m.markers, g);
  EXPECT_GT(p.residual(2), 0.0005);
  EXPECT_LT(p.residual(2), 0.004);
  EXPECT_NEAR(p.residual(1), 0.0, 1e-10);
}

TEST(SegmentPose, UsesThreeVisibleMarkersAndSkipsFramesWithFewer) {
  Motion m = make_motion(10);
  const bc::SegmentGeometry g = bc::geometry_from_first_frame(m.markers, {}, "test");
  m.markers[1].row(4).setConstant(kNaN);  // 3 visible: pose still exact
  m.markers[1].row(6).setConstant(kNaN);  // 2 visible: skipped
  m.markers[2].row(6).setConstant(kNaN);
  m.markers[0].row(8).setConstant(kNaN);  // 1 visible: skipped
  m.markers[1].row(8).setConstant(kNaN);
  m.markers[2].row(8).setConstant(kNaN);
  const bc::SegmentPoses p = bc::fit_segment_poses(m.markers, g);
  EXPECT_EQ(p.skipped, 2);
  EXPECT_EQ(p.valid_frames(), 8);
  EXPECT_TRUE(p.valid[4]);
  EXPECT_NEAR((p.R[4] - m.R[4]).norm(), 0.0, 1e-10);
  EXPECT_FALSE(p.valid[6]);
  EXPECT_FALSE(p.valid[8]);
  EXPECT_TRUE(std::isnan(p.residual(6)));
  bc::PoseFitOptions strict;
  strict.min_markers = 4;
  EXPECT_EQ(bc::fit_segment_poses(m.markers, g, strict).skipped, 3);
}

TEST(SegmentPose, StaticGeometryIsTheMeanOfVisibleSamples) {
  Motion m = make_motion(1);
  std::vector<bc::MarkerTrajectory> st(4, bc::MarkerTrajectory(3, 3));
  for (int k = 0; k < 4; ++k) {
    st[k].row(0) = m.lab0.col(k).transpose() + Eigen::RowVector3d(0.001, 0, 0);
    st[k].row(1) = m.lab0.col(k).transpose() - Eigen::RowVector3d(0.001, 0, 0);
    st[k].row(2).setConstant(kNaN);
  }
  const bc::SegmentGeometry g = bc::geometry_from_static(st, {}, "static");
  EXPECT_NEAR((g.local.colwise() + g.origin_lab - m.lab0).norm(), 0.0, 1e-12);
}

TEST(SegmentPose, ReferenceGeometryErrorsNameTheProblem) {
  Motion m = make_motion(5);
  std::vector<bc::MarkerTrajectory> st = m.markers;
  st[2].setConstant(kNaN);
  try {
    bc::geometry_from_static(st, {"LASI", "RASI", "LPSI", "RPSI"}, "--static s.c3d");
    FAIL() << "expected InputError";
  } catch (const bodytwin::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'LPSI' is never visible"), std::string::npos) << e.what();
  }
  for (int i = 0; i < 5; ++i) m.markers[i % 4].row(i).setConstant(kNaN);
  EXPECT_THROW(bc::geometry_from_first_frame(m.markers, {}, "trial"), bodytwin::InputError);
  std::vector<bc::MarkerTrajectory> line(3, bc::MarkerTrajectory(1, 3));
  for (int k = 0; k < 3; ++k) line[k] << 0.1 * k, 0.0, 1.0;
  EXPECT_THROW(bc::geometry_from_first_frame(line, {}, "trial"), bodytwin::InputError);
  EXPECT_THROW(bc::fit_segment_poses(line, bc::geometry_from_first_frame(make_motion(1).markers, {}, "x")),
               bodytwin::InputError);
}
