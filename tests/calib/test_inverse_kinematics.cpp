// Inverse kinematics (calib/inverse_kinematics.hpp) against synthetic truth:
// a known motion of the 39-DoF template seen through its markers with 1 mm
// noise (fixed seed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "calib/inverse_kinematics.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"
#include "tests/support/ik_synthetic.hpp"

namespace bodytwin::calib {
namespace {

using testing::observe;
using testing::observed_model;
using testing::truth_motion;

/// Worst and RMS angle error [deg] (and its DoF), worst translation error [mm].
struct Errors {
  double worst_deg = 0, rms_deg = 0, worst_mm = 0;
  std::string worst_dof;
};
Errors errors(const Model& m, const Eigen::MatrixXd& truth, const Eigen::MatrixXd& q) {
  Errors e;
  double ss = 0;
  int n = 0;
  for (Eigen::Index f = 0; f < truth.rows(); ++f)
    for (int j = 0; j < m.nv(); ++j) {
      const double d = std::abs(q(f, j) - truth(f, j));
      if (m.joint_type[j] == JointType::Prismatic) {
        e.worst_mm = std::max(e.worst_mm, 1e3 * d);
        continue;
      }
      const double deg = 180 / M_PI * d;
      ss += deg * deg;
      ++n;
      if (deg > e.worst_deg) {
        e.worst_deg = deg;
        e.worst_dof = m.dof_name[j];
      }
    }
  e.rms_deg = std::sqrt(ss / n);
  return e;
}

TEST(InverseKinematics, RecoversASyntheticMotionExactlyAndWithin1DegreeRmsUnder1mmNoise) {
  const Model m = observed_model();
  const double rate = 100;
  const Eigen::MatrixXd truth = truth_motion(m, 40, rate);
  const IkSummary exact = inverse_kinematics(m, observe(m, truth, rate, 0.0));
  ASSERT_EQ(exact.solved, 40);
  const Errors e0 = errors(m, truth, exact.q);
  EXPECT_LT(e0.worst_deg, 1e-3) << e0.worst_dof;  // float marker storage: ~1e-7 m
  EXPECT_LT(e0.worst_mm, 1e-3);

  Recording trial = observe(m, truth, rate, 1e-3);
  trial.markers[5].position.col(10).setConstant(NAN);  // a marker missing in one frame is skipped there
  const IkSummary s = inverse_kinematics(m, trial);
  ASSERT_EQ(s.solved, 40);
  EXPECT_EQ(s.converged, 40);
  const Errors e = errors(m, truth, s.q);
  std::printf(
      "IK on 40 frames, %zu markers, 1 mm noise: angle error RMS %.3f deg, worst %.3f deg (%s); root "
      "%.2f mm; median marker RMS %.3f mm\n",
      m.markers.size(), e.rms_deg, e.worst_deg, e.worst_dof.c_str(), e.worst_mm, 1e3 * s.median_rms);
  EXPECT_LT(e.rms_deg, 0.5);
  EXPECT_LT(e.worst_deg, 1.5) << e.worst_dof;
  EXPECT_LT(e.worst_mm, 5.0);
  EXPECT_LT(s.median_rms, 1e-3 * std::sqrt(3.0));  // below the noise (√3 mm per marker): the fit absorbs some
  EXPECT_EQ(s.frames[10].markers, static_cast<int>(m.markers.size()) - 1);
}

TEST(InverseKinematics, TooFewMarkersAreNamedAndFramesWithoutThemAreNotSolved) {
  const Model m = observed_model();
  const Eigen::MatrixXd truth = truth_motion(m, 5, 100);
  Recording trial = observe(m, truth, 100, 0);
  for (auto& mk : trial.markers) mk.position.col(2).setConstant(NAN);  // frame 2: nothing seen
  const IkSummary s = inverse_kinematics(m, trial);
  EXPECT_EQ(s.solved, 4);
  EXPECT_FALSE(s.frames[2].solved);
  EXPECT_TRUE(std::isnan(s.q(2, 0)));
  ASSERT_FALSE(s.warnings.empty());
  EXPECT_NE(s.warnings.back().find("1 frames had too few markers"), std::string::npos) << s.warnings.back();
  Recording strangers = trial;
  for (auto& mk : strangers.markers) mk.name = "X" + mk.name;
  try {
    inverse_kinematics(m, strangers);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("synthetic.trc: only 0 of the model's markers (LASI, RASI", 0), 0u)
        << e.what();
  }
  IkOptions bad;
  bad.weights["LASI"] = -1;
  EXPECT_THROW(inverse_kinematics(m, trial, bad), InputError);
}

// A 2-D trial: the same kind of motion kept in the sagittal plane (every DoF
// that leaves it held at 0), its markers projected onto y = 0, so left and
// right coincide. The sagittal fit recovers the planar motion exactly, keeps
// the other DoFs at 0, and marker placement on a model whose markers are
// 2 cm off makes its standing frame fit exactly.
TEST(InverseKinematics, SagittalFitOfAProjectedPlanarMotionAndMarkerPlacement) {
  const Model m = observed_model();
  const std::vector<int> out = out_of_plane_dofs(m);
  EXPECT_EQ(out.size(), 21u);  // 39 DoFs: 18 planar (tx, tz, tilt, 15 flexions)
  Eigen::MatrixXd truth = truth_motion(m, 20, 100);
  for (const int j : out) truth.col(j).setZero();
  Recording trial = observe(m, truth, 100, 0.0);
  for (auto& mk : trial.markers) mk.position.row(1).setZero();
  IkOptions o;
  o.sagittal = true;
  const IkSummary s = inverse_kinematics(m, trial, o);
  ASSERT_EQ(s.solved, 20);
  EXPECT_EQ(s.held.size(), out.size());
  const Errors e = errors(m, truth, s.q);
  EXPECT_LT(e.worst_deg, 1e-3) << e.worst_dof;  // float marker storage: ~1e-7 m
  EXPECT_LT(e.worst_mm, 1e-3);
  for (const int j : out) EXPECT_EQ(s.q.col(j).cwiseAbs().maxCoeff(), 0.0) << m.dof_name[j];
  // The same fit in 3-D pulls left and right markers together: it cannot hold.
  const IkSummary full = inverse_kinematics(m, trial);
  EXPECT_GT(full.median_rms, 1e-3);
  Model off = m;
  for (auto& mk : off.markers) mk.position += Eigen::Vector3d(0.02, 0, -0.01);
  const MarkerPlacement p = place_markers(off, trial, 0, o);
  EXPECT_GT(p.before.rms, 1e-3);
  EXPECT_EQ(p.moved, static_cast<int>(trial.markers.size()));
  o.last_frame = 0;
  EXPECT_LT(inverse_kinematics(p.model, trial, o).frames[0].rms, 1e-5);
  // A frame with too few markers is named as bodytwin counts it and as Nexus shows it.
  for (auto& mk : trial.markers) mk.position.col(3).setConstant(NAN);
  try {
    place_markers(off, trial, 3, o);
    ADD_FAILURE() << "no error for a frame without markers";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3 (0-based; 4 in Nexus) has too few markers"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(frame_text(599), "frame 599 (0-based; 600 in Nexus)");
}

}  // namespace
}  // namespace bodytwin::calib
