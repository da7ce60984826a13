// Speed of inverse kinematics (calib/inverse_kinematics.hpp): frames per
// second for the 39-DoF template seen through 40 markers with 1 mm noise,
// each frame warm-started from the previous one as in a real trial.
#include <benchmark/benchmark.h>

#include "calib/inverse_kinematics.hpp"
#include "tests/support/ik_synthetic.hpp"

namespace {

void BM_InverseKinematics40Markers(benchmark::State& state) {
  using namespace bodytwin;
  Model m = testing::observed_model(1);  // the template's 25 markers and one per segment...
  m.markers.resize(40);                  // ... of which the first 40
  const int frames = 200;
  const Eigen::MatrixXd truth = testing::truth_motion(m, frames, 100);
  const calib::Recording trial = testing::observe(m, truth, 100, 1e-3);
  double median_rms = 0;
  for (auto _ : state) {
    const calib::IkSummary s = calib::inverse_kinematics(m, trial);
    median_rms = s.median_rms;
    benchmark::DoNotOptimize(s.q.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames) * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["median_rms_mm"] = 1e3 * median_rms;
}
BENCHMARK(BM_InverseKinematics40Markers)->Unit(benchmark::kMillisecond);

}  // namespace
