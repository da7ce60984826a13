// Accuracy of the joint-centre and axis estimators on 100 seeded synthetic
// trials with known truth (calib/joint_motion_sim.hpp: 4 markers per segment,
// 1 mm noise per coordinate, 1000 frames, the parent moving as well).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "calib/joint_axis.hpp"
#include "calib/joint_centre.hpp"
#include "calib/joint_centre_refine.hpp"
#include "calib/joint_motion_sim.hpp"

namespace bc = bodytwin::calib;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Trial {
  bc::SimulatedJointTrial sim;
  bc::SegmentPoses parent, child;
};

Trial make_trial(const bc::JointMotionOptions& o) {
  Trial t;
  t.sim = bc::simulate_joint_trial(o);
  t.parent = bc::fit_segment_poses(t.sim.parent_markers, t.sim.parent_geometry);
  t.child = bc::fit_segment_poses(t.sim.child_markers, t.sim.child_geometry);
  return t;
}

struct MeanErrors {
  double score = 0, score_uncompensated = 0, sphere = 0, sphere_uncompensated = 0, score_refined = 0,
         sphere_refined = 0;
};

// Mean centre error (metres, parent frame) over `trials` seeded trials.
MeanErrors mean_errors(double amplitude_deg, int trials, double soft_tissue = 0.0, bool refine = false) {
  MeanErrors e;
  for (int s = 0; s < trials; ++s) {
    bc::JointMotionOptions o;
    o.amplitude = amplitude_deg * kDeg;
    o.soft_tissue = soft_tissue;
    o.seed = 1000 + s;
    const Trial t = make_trial(o);
    const bc::ScoreFit score = bc::score_fit(t.parent, t.child);
    e.score += (score.centre_parent - t.sim.centre_parent).norm();
    e.score_uncompensated += (bc::score_fit(t.parent, t.child, {}, false).centre_parent - t.sim.centre_parent).norm();
    const auto pts = bc::markers_in_parent_frame(t.parent, t.sim.child_markers);
    const bc::SphereFit sphere = bc::sphere_fit(pts);
    e.sphere += (sphere.center - t.sim.centre_parent).norm();
    bc::SphereFitOptions raw;
    raw.bias_compensation = false;
    e.sphere_uncompensated += (bc::sphere_fit(pts, {}, raw).center - t.sim.centre_parent).norm();
    if (refine) {
      Eigen::Vector3d cp = score.centre_parent, cd = score.centre_child;
      EXPECT_TRUE(bc::refine_score(t.parent, t.child, cp, cd).usable());
      e.score_refined += (cp - t.sim.centre_parent).norm();
      Eigen::Vector3d c = sphere.center;
      Eigen::VectorXd r = sphere.radius;
      EXPECT_TRUE(bc::refine_sphere(pts, c, r).usable());
      e.sphere_refined += (c - t.sim.centre_parent).norm();
    }
  }
  for (double* v :
       {&e.score, &e.score_uncompensated, &e.sphere, &e.sphere_uncompensated, &e.score_refined, &e.sphere_refined})
    *v /= trials;
  return e;
}

void print(const char* what, const MeanErrors& e, bool refined = false) {
  std::printf("[ figures  ] %s: SCoRE %.2f mm (uncompensated %.2f mm), sphere %.2f mm (uncompensated %.2f mm)\n", what,
              e.score * 1e3, e.score_uncompensated * 1e3, e.sphere * 1e3, e.sphere_uncompensated * 1e3);
  if (refined)
    std::printf("[ figures  ] %s: refined SCoRE %.2f mm, refined sphere %.2f mm\n", what, e.score_refined * 1e3,
                e.sphere_refined * 1e3);
}

}  // namespace

TEST(JointAccuracy, CentreWithin1mmScoreAnd1_5mmSphereAtPlusMinus30Degrees) {
  const MeanErrors e = mean_errors(30.0, 100);
  print("star +-30 deg, 100 trials", e);
  EXPECT_LE(e.score, 1.0e-3);
  EXPECT_LE(e.score_uncompensated, 1.0e-3);  // Ehrig's plain SCoRE meets it too
  EXPECT_LE(e.sphere, 1.5e-3);
}

TEST(JointAccuracy, CentreWithin2_5mmAtPlusMinus20Degrees) {
  const MeanErrors e = mean_errors(20.0, 100);
  print("star +-20 deg, 100 trials", e);
  EXPECT_LE(e.score, 2.5e-3);
  EXPECT_LE(e.sphere, 2.5e-3);
  // The noise-bias compensations matter at small ranges: they must beat the plain fits.
  EXPECT_LT(e.sphere, e.sphere_uncompensated);
  EXPECT_LT(e.score, e.score_uncompensated);
}

TEST(JointAccuracy, RobustRefinementKeepsTheAccuracyOnCleanData) {
  const MeanErrors e = mean_errors(30.0, 20, 0.0, true);
  print("star +-30 deg, 20 trials", e, true);
  EXPECT_LE(e.score_refined, 1.0e-3);
  EXPECT_LE(e.sphere_refined, 1.5e-3);
}

TEST(JointAccuracy, RobustRefinementRejectsFramesWithAClusterJump) {
  // 5 % of the frames have the thigh cluster shifted by 40 mm (a marker
  // re-labelled or a skin jump): least squares is dragged, Huber is not.
  double closed = 0, refined = 0;
  int downweighted = 0;
  for (int s = 0; s < 20; ++s) {
    bc::JointMotionOptions o;
    o.seed = 500 + s;
    bc::SimulatedJointTrial sim = bc::simulate_joint_trial(o);
    for (int i = 7; i < o.frames; i += 20)
      for (auto& m : sim.child_markers) m.row(i) += Eigen::RowVector3d(0.0, 0.04, 0.0);
    const auto p = bc::fit_segment_poses(sim.parent_markers, sim.parent_geometry);
    const auto c = bc::fit_segment_poses(sim.child_markers, sim.child_geometry);
    const bc::ScoreFit f = bc::score_fit(p, c);
    closed += (f.centre_parent - sim.centre_parent).norm();
    Eigen::Vector3d cp = f.centre_parent, cd = f.centre_child;
    const bc::RefineSummary r = bc::refine_score(p, c, cp, cd);
    ASSERT_TRUE(r.usable()) << r.message;
    refined += (cp - sim.centre_parent).norm();
    downweighted += r.downweighted_frames;
  }
  std::printf(
      "[ figures  ] 5%% frames with a 40 mm jump: SCoRE %.2f mm, refined %.2f mm, %.0f frames down-weighted per "
      "trial\n",
      closed / 20 * 1e3, refined / 20 * 1e3, downweighted / 20.0);
  EXPECT_LT(refined, 0.5 * closed);
  EXPECT_LE(refined / 20, 1.5e-3);
  EXPECT_GE(downweighted / 20, 50);  // at least the 50 corrupted frames
}

TEST(JointAccuracy, SaraAxisWithin1DegreeAt60DegreesFlexion) {
  double angle = 0, point = 0;
  const int trials = 100;
  for (int s = 0; s < trials; ++s) {
    bc::JointMotionOptions o;
    o.hinge = true;
    o.amplitude = 60.0 * kDeg;
    o.rays = 5;  // flexion cycles
    o.seed = 2000 + s;
    const Trial t = make_trial(o);
    const bc::SaraFit f = bc::sara_fit(t.parent, t.child);
    angle += std::acos(std::min(1.0, std::abs(f.axis_parent.dot(t.sim.axis_parent))));
    // The true centre lies on the true axis: its distance from the fitted axis line.
    const Eigen::Vector3d d = t.sim.centre_parent - f.point_parent;
    point += (d - f.axis_parent * f.axis_parent.dot(d)).norm();
    EXPECT_NEAR(std::abs(f.axis_child.dot(t.sim.axis_child)), 1.0, 1e-3);
  }
  std::printf("[ figures  ] SARA hinge 0-60 deg, 100 trials: axis error %.3f deg, axis-to-centre distance %.2f mm\n",
              angle / trials / kDeg, point / trials * 1e3);
  EXPECT_LE(angle / trials, 1.0 * kDeg);
  EXPECT_LE(point / trials, 3e-3);
}

TEST(JointAccuracy, SoftTissueArtefactErrorsAreReported) {
  // A 5 mm cluster slide proportional to the joint angle is a systematic error
  // no estimator can remove; the test records how far each method goes and
  // fails if any goes far beyond the displacement scale.
  const MeanErrors e = mean_errors(30.0, 100, 0.005, true);
  print("star +-30 deg with 5 mm soft-tissue artefact, 100 trials", e, true);
  for (double v : {e.score, e.sphere, e.score_refined, e.sphere_refined}) EXPECT_LT(v, 0.05);
}
