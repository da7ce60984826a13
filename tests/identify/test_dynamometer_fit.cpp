// Dynamometer identification on synthetic sessions from known parameters.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "identify/dynamometer_fit.hpp"
#include "model/torque_muscle_data.hpp"
#include "synthetic_session.hpp"

namespace bodytwin::identify {
namespace {

using testing::knee_sessions;
using testing::SyntheticRig;

// Start = population values (Gymnast knee pair, which has passive curves on
// both sides); truth = a different person.
std::array<TorqueMuscleParams, 2> gymnast_knee() {
  return {muscle_from_data_set("gymnast", "knee_extension", 75, 1.75),
          muscle_from_data_set("gymnast", "knee_flexion", 75, 1.75)};
}

SyntheticRig person() {
  SyntheticRig rig;
  rig.truth = gymnast_knee();
  auto& e = rig.truth[0];
  auto& f = rig.truth[1];
  e.tau_iso *= 1.12;
  e.omega_max *= 0.85;
  e.angle_offset = 0.08;  // peak 0.08 rad later in q than the population's
  e.active_angle_scale = 1.15;
  e.passive_angle_shift = -0.06;
  f.tau_iso *= 0.9;
  f.omega_max *= 1.1;
  f.angle_offset = -0.06;
  f.active_angle_scale = 0.9;
  f.passive_angle_shift = 0.05;
  rig.gravity_cos = 10.0;  // shank + foot, horizontal at q = 0, pulls towards flexion
  return rig;
}

const FittedValue& value(const DynamometerFitSummary& r, const std::string& muscle, const std::string& name) {
  for (const auto& v : r.values)
    if (v.muscle == muscle && v.name == name) return v;
  throw std::runtime_error("no value " + muscle + "." + name);
}

void expect_recovered(const DynamometerFitSummary& r, const SyntheticRig& rig) {
  for (int m = 0; m < 2; ++m) {
    const auto& t = rig.truth[m];
    const auto& f = r.muscles[m];
    SCOPED_TRACE(t.name);
    EXPECT_NEAR(f.tau_iso / t.tau_iso, 1.0, 0.03);
    EXPECT_NEAR(f.omega_max / t.omega_max, 1.0, 0.03);
    // Truth's offset q0 moved its curves by q0; the fit keeps q0 and moves θpeak and ΔP.
    EXPECT_NEAR(f.theta_peak, t.theta_peak + t.angle_offset, 0.03);
    EXPECT_NEAR(f.passive_angle_shift, t.passive_angle_shift + t.angle_offset, 0.03);
    EXPECT_NEAR(f.active_angle_scale / t.active_angle_scale, 1.0, 0.03);
    EXPECT_EQ(value(r, t.name, "tau_iso").source, "fit");
    EXPECT_EQ(value(r, t.name, "omega_max").source, "fit");
    EXPECT_EQ(value(r, t.name, "active_blend").source, "fixed");
    EXPECT_GT(value(r, t.name, "tau_iso").se, 0.0);
  }
  EXPECT_TRUE(r.summary.converged) << r.summary.brief;
  EXPECT_GT(r.summary.iterations, 0);
  EXPECT_LT(r.summary.final_cost, r.summary.initial_cost);
}

TEST(DynamometerFit, RecoversKnownParametersWithFittedGravity) {
  const SyntheticRig rig = person();
  const auto sessions = knee_sessions(rig, {30, 90, 150, 210, 270});
  DynamometerFitOptions o;
  o.gravity = GravitySource::Fit;
  const DynamometerFitSummary r = fit_dynamometer(gymnast_knee(), sessions, o);
  expect_recovered(r, rig);
  EXPECT_NEAR(r.gravity_cos, rig.gravity_cos, 1.0);
  EXPECT_NEAR(r.gravity_sin, rig.gravity_sin, 1.0);
  // Filtered 2 N·m noise: the residual is at most the noise level.
  EXPECT_LT(r.rms_Nm, 2.0);
  // 5 speeds × 4 isokinetic repetitions + 12 holds + 2 passive sweeps.
  EXPECT_EQ(r.repetitions.size(), 5u * 4u + 12u + 2u);
}

TEST(DynamometerFit, RecoversKnownParametersWithLimbGravity) {
  const SyntheticRig rig = person();
  const auto sessions = knee_sessions(rig, {60, 180, 300});
  DynamometerFitOptions o;
  const auto g = limb_gravity(4.08, 0.25, 0.0, +1);
  o.gravity_cos = g[0];
  o.gravity_sin = g[1];
  EXPECT_NEAR(g[0], 10.0, 0.01);
  const DynamometerFitSummary r = fit_dynamometer(gymnast_knee(), sessions, o);
  expect_recovered(r, rig);
  EXPECT_EQ(value(r, "gravity", "gravity_cos").source, "fixed");
}

TEST(DynamometerFit, OneSpeedLeavesOmegaMaxToThePrior) {
  // A single isokinetic speed cannot separate τiso from ωmax (τ ∝ τiso·tV(ω/ωmax)).
  const SyntheticRig rig = person();
  std::vector<SessionInput> one = {knee_sessions(rig, {60}).front()};
  DynamometerFitOptions o;
  o.gravity_cos = rig.gravity_cos;
  const DynamometerFitSummary r = fit_dynamometer(gymnast_knee(), one, o);
  EXPECT_EQ(value(r, rig.truth[0].name, "omega_max").source, "prior");
  ASSERT_FALSE(r.warnings.empty());
  // Without priors the same data are rejected instead of returning a number.
  o.prior_weight = 0;
  try {
    fit_dynamometer(gymnast_knee(), one, o);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("omega_max"), std::string::npos) << e.what();
  }
}

TEST(DynamometerFit, RejectsBadOptionsAndPairs) {
  const SyntheticRig rig = person();
  const auto sessions = knee_sessions(rig, {60});
  DynamometerFitOptions o;
  o.torque_sd = 0;
  EXPECT_THROW(fit_dynamometer(gymnast_knee(), sessions, o), InputError);
  auto same = gymnast_knee();
  same[1].torque_sign = same[0].torque_sign;
  EXPECT_THROW(fit_dynamometer(same, sessions), InputError);
}

}  // namespace
}  // namespace bodytwin::identify
