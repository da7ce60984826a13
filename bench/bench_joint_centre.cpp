// Speed of the functional joint estimators on a 10 000-frame synthetic star
// trial (goals: SCoRE <= 5 ms, Ceres refinement <= 100 ms).
#include <benchmark/benchmark.h>

#include "calib/functional_joint.hpp"
#include "calib/joint_axis.hpp"
#include "calib/joint_centre.hpp"
#include "calib/joint_centre_refine.hpp"
#include "calib/joint_motion_sim.hpp"

namespace bc = bodytwin::calib;

namespace {

struct Fixture {
  bc::SimulatedJointTrial sim;
  bc::SegmentPoses parent, child;
  std::vector<Eigen::Matrix3Xd> points;
  Fixture() {
    bc::JointMotionOptions o;
    o.frames = 10000;
    sim = bc::simulate_joint_trial(o);
    parent = bc::fit_segment_poses(sim.parent_markers, sim.parent_geometry);
    child = bc::fit_segment_poses(sim.child_markers, sim.child_geometry);
    points = bc::markers_in_parent_frame(parent, sim.child_markers);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void BM_ScoreClosedForm(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(bc::score_fit(f.parent, f.child));
}
BENCHMARK(BM_ScoreClosedForm)->Unit(benchmark::kMillisecond);

void BM_PoseFitsAndScore(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    const auto p = bc::fit_segment_poses(f.sim.parent_markers, f.sim.parent_geometry);
    const auto c = bc::fit_segment_poses(f.sim.child_markers, f.sim.child_geometry);
    benchmark::DoNotOptimize(bc::score_fit(p, c));
  }
}
BENCHMARK(BM_PoseFitsAndScore)->Unit(benchmark::kMillisecond);

void BM_SphereFit(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(bc::sphere_fit(f.points));
}
BENCHMARK(BM_SphereFit)->Unit(benchmark::kMillisecond);

void BM_Sara(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(bc::sara_fit(f.parent, f.child));
}
BENCHMARK(BM_Sara)->Unit(benchmark::kMillisecond);

void BM_RefineScoreCeres(benchmark::State& state) {
  const Fixture& f = fixture();
  const bc::ScoreFit start = bc::score_fit(f.parent, f.child);
  for (auto _ : state) {
    Eigen::Vector3d cp = start.centre_parent, cd = start.centre_child;
    benchmark::DoNotOptimize(bc::refine_score(f.parent, f.child, cp, cd));
  }
}
BENCHMARK(BM_RefineScoreCeres)->Unit(benchmark::kMillisecond);

void BM_RefineSphereCeres(benchmark::State& state) {
  const Fixture& f = fixture();
  const bc::SphereFit start = bc::sphere_fit(f.points);
  for (auto _ : state) {
    Eigen::Vector3d c = start.center;
    Eigen::VectorXd r = start.radius;
    benchmark::DoNotOptimize(bc::refine_sphere(f.points, c, r));
  }
}
BENCHMARK(BM_RefineSphereCeres)->Unit(benchmark::kMillisecond);

void BM_FullScoreWithBootstrap200(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(bc::estimate_functional_joint(f.parent, f.child, f.sim.child_markers));
}
BENCHMARK(BM_FullScoreWithBootstrap200)->Unit(benchmark::kMillisecond);

}  // namespace
