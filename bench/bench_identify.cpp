// Fitting one torque-muscle pair (knee extensor + flexor) to a 10-repetition
// isokinetic session: the real c3d.org sample 35 (9 extension and 10 flexion
// repetitions, 29 s at 1250 Hz, kept at ≈ 100 Hz). Goal: ≤ 0.5 s per fit.
#include <benchmark/benchmark.h>

#include "identify/dynamometer_fit.hpp"
#include "identify/muscle_identification.hpp"
#include "model/torque_muscle_data.hpp"

namespace {

using namespace bodytwin;
using namespace bodytwin::identify;

const std::string kS35 = std::string(BODYTWIN_DATA_DIR) + "/dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d";

DynamometerChannels s35_channels() {
  DynamometerChannels ch;  // q = 90° − Angle, extension torque positive in the file (data/dynamometer/PROVENANCE.md)
  ch.angle_sign = -1;
  ch.angle_offset = -3.14159265358979323846 / 2;
  ch.torque_sign = -1;
  return ch;
}

std::array<TorqueMuscleParams, 2> anderson_knee() {
  return {muscle_from_data_set("anderson2007", "knee_extension", 75, 1.75),
          muscle_from_data_set("anderson2007", "knee_flexion", 75, 1.75)};
}

DynamometerFitOptions options() {
  calib::SubjectDescription subject;
  subject.mass_kg = 75;
  subject.stature_m = 1.75;
  DynamometerFitOptions o;
  const auto g = leg_gravity(subject, "knee", 0.0, +1);
  o.gravity_cos = g[0];
  o.gravity_sin = g[1];
  return o;
}

void BM_FitKneePairS35(benchmark::State& state) {
  const std::vector<SessionInput> sessions = {
      {read_dynamometer_session(kS35, s35_channels()), SessionKind::Isokinetic}};
  const auto start = anderson_knee();
  const auto o = options();
  for (auto _ : state) {
    const DynamometerFitSummary r = fit_dynamometer(start, sessions, o);
    benchmark::DoNotOptimize(r.rms_Nm);
    state.counters["iterations"] = r.summary.iterations;
    state.counters["samples"] = static_cast<double>(r.samples);
  }
}
BENCHMARK(BM_FitKneePairS35)->Unit(benchmark::kMillisecond);

void BM_ReadSegmentFitS35(benchmark::State& state) {
  const auto start = anderson_knee();
  const auto o = options();
  for (auto _ : state) {
    const std::vector<SessionInput> sessions = {
        {read_dynamometer_session(kS35, s35_channels()), SessionKind::Isokinetic}};
    const DynamometerFitSummary r = fit_dynamometer(start, sessions, o);
    benchmark::DoNotOptimize(r.rms_Nm);
  }
}
BENCHMARK(BM_ReadSegmentFitS35)->Unit(benchmark::kMillisecond);

}  // namespace
