// Gap report, gap filling, zero-lag Butterworth and resampling.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "calib/c3d.hpp"
#include "calib/filter.hpp"
#include "calib/gaps.hpp"
#include "core/error.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;

namespace {

Recording walking5() { return read_c3d(std::string(BODYTWIN_DATA_DIR) + "/c3d/walking5.c3d"); }

// A rigid body of 4 markers rotating about z and translating: exact for rigid fill.
Recording rigid_body(Eigen::Index frames) {
  Recording r;
  r.point_rate = 100;
  r.allocate_markers({"A", "B", "C", "D"}, frames, true);
  const Eigen::Vector3d local[4] = {{0.1, 0, 0}, {0, 0.12, 0}, {-0.08, -0.05, 0.02}, {0.02, 0.03, 0.15}};
  for (Eigen::Index f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / 100.0;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(1.5 * t, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
    const Eigen::Vector3d p(0.5 * t, 0.1 * std::sin(3 * t), 0.9);
    for (int k = 0; k < 4; ++k) {
      r.markers[static_cast<std::size_t>(k)].position.col(f) = (R * local[k] + p).cast<float>();
      r.markers[static_cast<std::size_t>(k)].residual[f] = 0.001;
    }
  }
  return r;
}

double amplitude_after_filter(double freq, double rate, const ButterworthOptions& o) {
  const Eigen::Index n = 4000;
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i) x[i] = std::sin(2 * M_PI * freq * static_cast<double>(i) / rate);
  butterworth_zero_lag(x, rate, o);
  return x.segment(1000, 2000).cwiseAbs().maxCoeff();  // away from the ends
}

}  // namespace

TEST(Gaps, ReportListsEveryRun) {
  Recording r = rigid_body(50);
  for (Eigen::Index f : {0, 1, 10, 11, 12, 49}) r.markers[1].position.col(f).setConstant(NAN);
  const GapReport g = gap_report(r);
  EXPECT_EQ(g.frames, 50);
  EXPECT_EQ(g.missing_samples, 6);
  ASSERT_EQ(g.markers[1].gaps.size(), 3u);
  EXPECT_EQ(g.markers[1].gaps[0].first, 0);
  EXPECT_EQ(g.markers[1].gaps[0].length, 2);
  EXPECT_EQ(g.markers[1].gaps[1].first, 10);
  EXPECT_EQ(g.markers[1].gaps[1].length, 3);
  EXPECT_EQ(g.markers[1].longest, 3);
  EXPECT_TRUE(g.markers[0].gaps.empty());
}

TEST(Gaps, RigidClusterFillIsExactForARigidBody) {
  const Recording truth = rigid_body(200);
  Recording r = truth;
  for (Eigen::Index f = 40; f < 140; ++f)
    r.markers[0].position.col(f).setConstant(NAN);  // 100 frames: too long for splines
  GapFillOptions o;
  o.clusters = {{"A", "B", "C", "D", "NOT_THERE"}};
  const GapFillSummary s = fill_gaps(r, o);
  EXPECT_EQ(s.filled_rigid, 100);
  EXPECT_EQ(s.filled_spline, 0);
  EXPECT_EQ(s.still_missing, 0);
  // 1 um: samples are floats (0.06 um steps near 1 m), so the cluster is rigid only to
  // that; the fit from four markers a few cm apart amplifies it about tenfold.
  EXPECT_LT((r.markers[0].position - truth.markers[0].position).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_EQ(r.markers[0].residual[50], 0.0) << "filled samples are flagged as interpolated";
}

TEST(Gaps, RigidFillNeedsThreeVisibleClusterMarkers) {
  Recording r = rigid_body(60);
  for (Eigen::Index f = 20; f < 30; ++f) {
    r.markers[0].position.col(f).setConstant(NAN);
    r.markers[1].position.col(f).setConstant(NAN);
  }
  GapFillOptions o;
  o.clusters = {{"A", "B", "C", "D"}};
  o.max_gap = 0;  // no splines
  const GapFillSummary s = fill_gaps(r, o);
  EXPECT_EQ(s.filled_rigid, 0) << "only C and D remain visible";
  EXPECT_EQ(s.still_missing, 20);
}

TEST(Gaps, SplineFillOnRealGaitIsWithinAMillimetre) {
  const Recording truth = walking5();
  Recording r = truth;
  const int m = r.find_marker("RASI");
  ASSERT_GE(m, 0);
  Eigen::Index start = 400;
  while (!truth.markers[static_cast<std::size_t>(m)].position.middleCols(start - 10, 30).allFinite()) ++start;
  for (Eigen::Index f = start; f < start + 8; ++f)
    r.markers[static_cast<std::size_t>(m)].position.col(f).setConstant(NAN);
  GapFillOptions o;
  o.max_gap = 10;
  const Eigen::Index before = r.missing_samples();
  const GapFillSummary s = fill_gaps(r, o);
  EXPECT_GE(s.filled_spline, 8);
  EXPECT_LE(s.still_missing, before - 8);
  const double err = (r.markers[static_cast<std::size_t>(m)].position.middleCols(start, 8) -
                      truth.markers[static_cast<std::size_t>(m)].position.middleCols(start, 8))
                         .cwiseAbs()
                         .maxCoeff();
  EXPECT_LT(err, 1e-3) << "m over 8 frames (32 ms) of walking";
}

TEST(Gaps, LongAndEdgeGapsAreLeftAlone) {
  Recording r = rigid_body(100);
  for (Eigen::Index f = 0; f < 3; ++f) r.markers[2].position.col(f).setConstant(NAN);    // leading
  for (Eigen::Index f = 30; f < 60; ++f) r.markers[2].position.col(f).setConstant(NAN);  // 30 > max_gap
  GapFillOptions o;
  o.max_gap = 10;
  EXPECT_EQ(fill_gaps(r, o).still_missing, 33);
  o.max_gap = -1;
  EXPECT_THROW(fill_gaps(r, o), InputError);
}

TEST(Butterworth, ResponseIsMinus3dBAtTheCutoffAndZeroLag) {
  ButterworthOptions o;  // 4th order, 6 Hz
  EXPECT_NEAR(amplitude_after_filter(6.0, 250.0, o), std::sqrt(0.5), 0.01);
  EXPECT_NEAR(amplitude_after_filter(1.0, 250.0, o), 1.0, 0.01);
  EXPECT_LT(amplitude_after_filter(30.0, 250.0, o), 0.01);
  o.order = 8;
  o.cutoff_hz = 10;
  EXPECT_NEAR(amplitude_after_filter(10.0, 1000.0, o), std::sqrt(0.5), 0.01);
  // Zero lag: a 2 Hz sine keeps its phase (peak at the same sample).
  Eigen::VectorXd x(1000);
  for (Eigen::Index i = 0; i < 1000; ++i) x[i] = std::sin(2 * M_PI * 2.0 * static_cast<double>(i) / 250.0);
  const Eigen::VectorXd raw = x;
  butterworth_zero_lag(x, 250.0, ButterworthOptions{});
  Eigen::Index ir, ix;
  raw.segment(300, 125).maxCoeff(&ir);
  x.segment(300, 125).maxCoeff(&ix);
  EXPECT_EQ(ir, ix);
  // A straight line passes unchanged, ends included (odd reflection + steady-state start).
  for (Eigen::Index i = 0; i < 1000; ++i) x[i] = 0.3 + 0.002 * static_cast<double>(i);
  const Eigen::VectorXd line = x;
  butterworth_zero_lag(x, 250.0, ButterworthOptions{});
  EXPECT_LT((x - line).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Butterworth, OptionsAreValidated) {
  ButterworthOptions o;
  o.order = 3;
  EXPECT_FALSE(o.validate(100).empty());
  o.order = 4;
  o.cutoff_hz = 60;
  EXPECT_FALSE(o.validate(100).empty());
  o.cutoff_hz = 6;
  EXPECT_TRUE(o.validate(100).empty());
}

TEST(Butterworth, FilteringWalking5KeepsGapsAndSmooths) {
  const Recording raw = walking5();
  Recording r = raw;
  filter_recording(r, ButterworthOptions{});
  EXPECT_EQ(r.missing_samples(), raw.missing_samples());
  const Marker& a = raw.marker("RASI");
  const Marker& b = r.marker("RASI");
  double diff = 0, rough_a = 0, rough_b = 0;
  for (Eigen::Index f = 1; f + 1 < raw.frames(); ++f) {
    if (!a.visible(f - 1) || !a.visible(f) || !a.visible(f + 1)) continue;
    diff = std::max(diff, (a.at(f) - b.at(f)).norm());
    rough_a += (a.at(f + 1) - 2 * a.at(f) + a.at(f - 1)).squaredNorm();
    rough_b += (b.at(f + 1) - 2 * b.at(f) + b.at(f - 1)).squaredNorm();
  }
  EXPECT_LT(diff, 0.005) << "m: 6 Hz keeps the gait signal";
  EXPECT_LT(rough_b, rough_a) << "second differences (noise) shrink";
}

TEST(Resample, Walking5To100HzMatchesTheOriginalAtCommonTimes) {
  const Recording raw = walking5();
  const Recording r = resample(raw, 100.0);
  EXPECT_DOUBLE_EQ(r.point_rate, 100.0);
  EXPECT_EQ(r.frames(), 441);  // 0 .. 4.40 s of 0 .. 4.408 s
  EXPECT_DOUBLE_EQ(r.analog_rate, 800.0) << "8 samples per frame kept";
  EXPECT_EQ(r.analog_samples(), 441 * 8);
  int compared = 0;
  for (Eigen::Index i = 0; i < r.frames(); i += 2) {  // every 20 ms = every 5th original frame
    const Eigen::Index f = i * 5 / 2;
    for (std::size_t m = 0; m < raw.markers.size(); ++m) {
      if (!raw.markers[m].visible(f)) continue;
      ASSERT_TRUE(r.markers[m].visible(i));
      ASSERT_LT((r.markers[m].position.col(i) - raw.markers[m].position.col(f)).norm(), 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 4000);
  EXPECT_THROW(resample(raw, 0.0), InputError);
}

// --resample 1e7 on walking5 (4.4 s) asked for 44 million frames and grew
// until the machine ran out of memory; it is refused before allocating.
TEST(Resample, ARateBeyondTheMemoryLimitIsRefusedWithTheHighestRateThatFits) {
  const Recording raw = walking5();
  try {
    resample(raw, 1e7);
    FAIL() << "44 million frames of 40 markers and 8 analog samples each";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("--resample 1e+07 Hz: the 4.408 s recording would have 44080001 frames of 40 markers", 0), 0u)
        << what;
    EXPECT_NE(what.find("GB (the limit is 8 GB); choose a rate of at most "), std::string::npos) << what;
  }
  EXPECT_EQ(resample(raw, 1000.0).frames(), 4409) << "a high but sensible rate still works";
}
