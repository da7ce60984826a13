// The real isokinetic knee test of c3d.org sample 35 (data/dynamometer/PROVENANCE.md).
#include <gtest/gtest.h>

#include <iostream>

#include "identify/dynamometer_fit.hpp"
#include "identify/muscle_identification.hpp"
#include "model/torque_muscle_data.hpp"

namespace bodytwin::identify {
namespace {

const std::string kS35 = std::string(BODYTWIN_DATA_DIR) + "/dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d";
constexpr double kPi = 3.14159265358979323846;

// The file's Angle is knee extension from 90° flexion (q = 90° − Angle) and its
// Torque is positive in extension: see PROVENANCE.md for why.
DynamometerChannels s35_channels() {
  DynamometerChannels ch;
  ch.angle_sign = -1;
  ch.angle_offset = -kPi / 2;
  ch.torque_sign = -1;
  return ch;
}

TEST(DynamometerReal, S35RepetitionsAreFoundAutomatically) {
  const DynamometerSession s = read_dynamometer_session(kS35, s35_channels());
  EXPECT_NEAR(s.rate_hz, 1250.0 / 13, 1e-9);  // 1250 Hz, every 13th sample kept (≈ 100 Hz)
  const auto reps = segment_repetitions(s);
  int extension = 0, flexion = 0;
  for (const auto& r : reps) {
    if (r.direction < 0) ++extension;
    if (r.direction > 0) ++flexion;
    if (r.direction != 0) {
      EXPECT_GT(r.speed * 180 / kPi, 55.0);
      EXPECT_LT(r.speed * 180 / kPi, 75.0);
      EXPECT_GT(r.q_max - r.q_min, 40 * kPi / 180);  // most of the ≈ 80° range, ramps cut off
    }
  }
  EXPECT_GE(extension, 9);
  EXPECT_GE(flexion, 9);
}

TEST(DynamometerReal, S35ExtensorAndFlexorIdentified) {
  std::vector<SessionInput> sessions = {{read_dynamometer_session(kS35, s35_channels()), SessionKind::Isokinetic}};
  // The subject is unknown: an assumed 75 kg, 1.75 m man for the Anderson
  // prior and the shank + foot gravity (horizontal shank at q = 0).
  calib::SubjectDescription subject;
  subject.mass_kg = 75;
  subject.stature_m = 1.75;
  std::array<TorqueMuscleParams, 2> start = {muscle_from_data_set("anderson2007", "knee_extension", 75, 1.75),
                                             muscle_from_data_set("anderson2007", "knee_flexion", 75, 1.75)};
  DynamometerFitOptions o;
  // One test speed (≈ 64 °/s) cannot separate τiso from ωmax (τ ∝ τiso·tV(ω/ωmax)):
  // ωmax stays at the population value, and τiso is the fit given it.
  o.fit[TorqueMuscle::kOmegaMax] = false;
  const auto g = leg_gravity(subject, "knee", 0.0, +1);
  o.gravity_cos = g[0];
  o.gravity_sin = g[1];
  const DynamometerFitSummary r = fit_dynamometer(start, sessions, o);
  std::cout << "s35: " << r.summary.brief << "\n";
  std::cout << "s35: RMS " << r.rms_Nm << " N*m = " << 100 * r.rms_relative() << " % of peak " << r.peak_torque_Nm
            << " N*m; extensor " << r.rms_by_muscle[0] << " N*m of " << r.peak_by_muscle[0] << ", flexor "
            << r.rms_by_muscle[1] << " of " << r.peak_by_muscle[1] << "\n";
  for (const auto& v : r.values)
    if (v.source != "fixed")
      std::cout << "s35: " << v.muscle << "." << v.name << " " << v.start << " -> " << v.value << " ± " << v.se << " ("
                << v.source << ")\n";
  EXPECT_TRUE(r.summary.converged) << r.summary.brief;
  EXPECT_LE(r.rms_relative(), 0.10);
  for (int m = 0; m < 2; ++m) {
    const auto& v = r.values[m * TorqueMuscle::kNumParams + TorqueMuscle::kTauIso];
    EXPECT_EQ(v.source, "fit") << v.muscle;
    EXPECT_GT(v.value, 30.0);
    EXPECT_LT(v.value, 400.0);
    EXPECT_LT(v.se, 0.2 * v.value);
  }
  // Both muscles' repetitions were used, and the stronger side is the extensor.
  EXPECT_GT(r.peak_by_muscle[0], r.peak_by_muscle[1]);
  EXPECT_EQ(r.values[TorqueMuscle::kOmegaMax].source, "fixed");
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("one speed") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace bodytwin::identify
