// Speed of motion analysis: inverse kinematics (calib/inverse_kinematics.hpp),
// frames per second for the 39-DoF template seen through 40 markers with 1 mm
// noise, each frame warm-started from the previous one as in a real trial;
// and inverse dynamics (calib/inverse_dynamics.hpp) of that motion with one
// force plate, filtering and differentiation included.
#include <benchmark/benchmark.h>

#include "calib/inverse_dynamics.hpp"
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

void BM_InverseDynamicsOnePlate(benchmark::State& state) {
  using namespace bodytwin;
  const Model m = testing::observed_model(0);
  const int frames = 1000;
  const double rate = 250;
  const Eigen::MatrixXd q = testing::truth_motion(m, frames, rate);
  std::vector<double> time;
  for (int f = 0; f < frames; ++f) time.push_back(f / rate);
  // A plate at 1 kHz under the right heel: a constant 700 N upward.
  calib::Recording plates;
  plates.analog_rate = 1000;
  plates.time = Eigen::VectorXd::Zero(1);
  calib::ForcePlate fp;
  const int samples = frames * 4;
  fp.force = Eigen::Matrix3Xd::Zero(3, samples);
  fp.force.row(2).setConstant(700);
  fp.moment = Eigen::Matrix3Xd::Zero(3, samples);
  fp.cop = Eigen::Matrix3Xd::Zero(3, samples);
  fp.cop.row(0).setConstant(2.0);
  fp.cop.row(1).setConstant(0.3);
  plates.force_plates.push_back(fp);
  for (auto _ : state) {
    const calib::IdSummary s = calib::inverse_dynamics(m, time, q, plates);
    benchmark::DoNotOptimize(s.tau.data());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InverseDynamicsOnePlate)->Unit(benchmark::kMillisecond);

}  // namespace
