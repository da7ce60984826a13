// The functional calibration entry point (calib/functional_joint.hpp):
// results in all three frames, diagnostics, bootstrap region and the errors
// for unusable motion or missing markers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "calib/functional_joint.hpp"
#include "calib/joint_motion_sim.hpp"
#include "core/error.hpp"

namespace bc = bodytwin::calib;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct JointRun {
  bc::SimulatedJointTrial sim;
  bc::FunctionalJointSummary result;
};

JointRun run(const bc::JointMotionOptions& mo, const bc::FunctionalJointOptions& fo = {}) {
  JointRun r;
  r.sim = bc::simulate_joint_trial(mo);
  const auto p = bc::fit_segment_poses(r.sim.parent_markers, r.sim.parent_geometry);
  const auto c = bc::fit_segment_poses(r.sim.child_markers, r.sim.child_geometry);
  r.result = bc::estimate_functional_joint(p, c, r.sim.child_markers, fo);
  return r;
}

Eigen::Vector3d mean_lab(const bc::SimulatedJointTrial& s) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& c : s.centre_lab) m += c;
  return m / static_cast<double>(s.centre_lab.size());
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const bodytwin::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FunctionalJoint, ScoreGivesTheCentreInBothSegmentsAndTheLabWithDiagnostics) {
  const JointRun r = run({});
  const auto& j = r.result;
  EXPECT_EQ(j.method, bc::JointMethod::Score);
  EXPECT_TRUE(j.refined);
  EXPECT_TRUE(j.refinement.usable()) << j.refinement.message;
  EXPECT_LT((j.centre_parent - r.sim.centre_parent).norm(), 1.5e-3);
  EXPECT_LT((j.centre_child - r.sim.centre_child).norm(), 2.0e-3);
  EXPECT_LT((j.centre_lab - mean_lab(r.sim)).norm(), 1.5e-3);
  EXPECT_EQ(j.frames, 1000);
  EXPECT_EQ(j.frames_used, 1000);
  EXPECT_EQ(j.parent_skipped + j.child_skipped, 0);
  // 1 mm noise per coordinate on both clusters: a residual of a few mm, not 0.
  EXPECT_GT(j.rms_residual, 0.5e-3);
  EXPECT_LT(j.rms_residual, 5e-3);
  EXPECT_GT(j.parent_fit_rms, 0.3e-3);
  EXPECT_LT(j.parent_fit_rms, 2e-3);
  // ±30° rays in 8 directions about horizontal axes, ±5° axial rotation.
  EXPECT_NEAR(j.range_of_motion.x(), 60 * kDeg, 6 * kDeg);
  EXPECT_NEAR(j.range_of_motion.y(), 60 * kDeg, 6 * kDeg);
  EXPECT_NEAR(j.range_of_motion.z(), 10 * kDeg, 4 * kDeg);
  EXPECT_GT(j.conditioning, 0.05);
  EXPECT_TRUE(j.warnings.empty());
  EXPECT_EQ(j.ci95.samples, 200);
  EXPECT_GT(j.ci95.radius, 0.05e-3);
  EXPECT_LT(j.ci95.radius, 3e-3);
  EXPECT_LE(j.ci95.semi_axes(0), j.ci95.semi_axes(2));
}

TEST(FunctionalJoint, SphereAndSaraThroughTheSameEntryPoint) {
  bc::FunctionalJointOptions fo;
  fo.method = bc::JointMethod::Sphere;
  const JointRun s = run({}, fo);
  EXPECT_LT((s.result.centre_parent - s.sim.centre_parent).norm(), 1.5e-3);
  EXPECT_LT((s.result.centre_child - s.sim.centre_child).norm(), 2.0e-3);
  EXPECT_FALSE(s.result.has_axis);

  bc::JointMotionOptions hinge;
  hinge.hinge = true;
  hinge.amplitude = 60 * kDeg;
  hinge.rays = 5;
  fo.method = bc::JointMethod::Sara;
  const JointRun a = run(hinge, fo);
  ASSERT_TRUE(a.result.has_axis);
  EXPECT_GT(std::abs(a.result.axis_parent.dot(a.sim.axis_parent)), std::cos(1 * kDeg));
  EXPECT_GT(std::abs(a.result.axis_child.dot(a.sim.axis_child)), std::cos(1 * kDeg));
  EXPECT_NEAR(a.result.axis_lab.norm(), 1.0, 1e-12);
  const Eigen::Vector3d d = a.sim.centre_parent - a.result.centre_parent;
  EXPECT_LT((d - a.result.axis_parent * a.result.axis_parent.dot(d)).norm(), 2e-3);
  EXPECT_GT(a.result.ci95.axis_angle, 0.0);
  EXPECT_LT(a.result.ci95.axis_angle, 2 * kDeg);
  EXPECT_TRUE(a.result.warnings.empty());
}

TEST(FunctionalJoint, BootstrapIsReproducibleAndItsRegionCoversTheTruth) {
  int covered = 0;
  const int trials = 20;
  for (int s = 0; s < trials; ++s) {
    bc::JointMotionOptions mo;
    mo.seed = 300 + s;
    const JointRun r = run(mo);
    covered += (r.result.centre_parent - r.sim.centre_parent).norm() <= r.result.ci95.radius;
    if (s == 0) {
      const JointRun again = run(mo);
      EXPECT_EQ(again.result.ci95.radius, r.result.ci95.radius);
      EXPECT_EQ(again.result.centre_parent, r.result.centre_parent);
    }
  }
  std::printf("[ figures  ] 95%% bootstrap region covered the true centre in %d of %d trials\n", covered, trials);
  EXPECT_GE(covered, 16);
}

TEST(FunctionalJoint, SingularOrTooSmallMotionIsAClearError) {
  bc::JointMotionOptions hinge;
  hinge.hinge = true;
  hinge.amplitude = 60 * kDeg;
  const std::string single = message_of([&] { run(hinge); });
  EXPECT_NE(single.find("singular or too small"), std::string::npos) << single;
  EXPECT_NE(single.find("--method sara"), std::string::npos) << single;
  EXPECT_THROW(run(hinge), bodytwin::NumericalError);

  bc::JointMotionOptions still;
  still.amplitude = 0;
  still.axial_rotation = 0;
  still.parent_rotation = 0;
  for (auto m : {bc::JointMethod::Score, bc::JointMethod::Sphere, bc::JointMethod::Sara}) {
    bc::FunctionalJointOptions fo;
    fo.method = m;
    EXPECT_THROW(run(still, fo), bodytwin::NumericalError) << bc::to_string(m);
  }
}

TEST(FunctionalJoint, SmallMotionWarns) {
  bc::JointMotionOptions mo;
  mo.amplitude = 8 * kDeg;
  const JointRun r = run(mo);
  ASSERT_EQ(r.result.warnings.size(), 1u);
  EXPECT_NE(r.result.warnings[0].find("insufficient motion"), std::string::npos) << r.result.warnings[0];
  EXPECT_TRUE(run({}).result.warnings.empty());
}

TEST(FunctionalJoint, MissingMarkersAreSkippedCountedAndTooManyAreAnError) {
  bc::JointMotionOptions mo;
  mo.missing_fraction = 0.3;
  const JointRun r = run(mo);
  // P(frame has < 3 of 4 visible) = 1 − 0.7⁴ − 4·0.3·0.7³ ≈ 0.348 per segment.
  EXPECT_NEAR(r.result.parent_skipped / 1000.0, 0.348, 0.05);
  EXPECT_NEAR(r.result.child_skipped / 1000.0, 0.348, 0.05);
  EXPECT_LT(r.result.frames_used, 1000 - r.result.parent_skipped);
  EXPECT_LT((r.result.centre_parent - r.sim.centre_parent).norm(), 2e-3);
  EXPECT_TRUE(r.result.residual.hasNaN());  // unused frames are marked

  mo.missing_fraction = 0.97;
  const std::string msg = message_of([&] { run(mo); });
  EXPECT_NE(msg.find("frames have poses of both segments"), std::string::npos) << msg;
  EXPECT_THROW(run(mo), bodytwin::InputError);
}

TEST(FunctionalJoint, OptionsAreValidatedAndMethodsParsed) {
  bc::FunctionalJointOptions fo;
  EXPECT_EQ(fo.validate(), "");
  fo.bootstrap_block = 0;
  EXPECT_NE(fo.validate(), "");
  fo.bootstrap_block = 10;
  fo.bootstrap_samples = 2000000000;  // --bootstrap 2e9 ran for days while its memory grew
  EXPECT_EQ(fo.validate(), "bootstrap_samples is 2000000000; at most 100000 (200 gives the 95 % region to about 2 %)");
  EXPECT_EQ(bc::parse_joint_method("sara", "--method"), bc::JointMethod::Sara);
  EXPECT_THROW(bc::parse_joint_method("pivot", "--method"), bodytwin::InputError);
}
