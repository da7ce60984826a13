// Motion-based fitting on the three real stoop lifts of the lifting2017 study
// (data/lifting2017/PROVENANCE.md): the fitted strength must make every
// required activation <= 1 and the passive torque never exceed the required torque.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/error.hpp"
#include "identify/inverse_dynamics_fit.hpp"
#include "model/torque_muscle_data.hpp"

namespace bodytwin::identify {
namespace {

const std::string kDir = std::string(BODYTWIN_DATA_DIR) + "/lifting2017/id";

std::vector<MotionTrial> stoops() {
  return {read_lifting2017_trial(kDir, "stoop1"), read_lifting2017_trial(kDir, "stoop2"),
          read_lifting2017_trial(kDir, "stoop3")};
}

struct PairCase {
  const char* joint;  // Gymnast muscles <joint>_extension/_flexion
  int column;         // qIdx of the lifting model
  int angle_sign;     // lifting q vs Anderson's flexion-positive angle
};

std::array<TorqueMuscleParams, 2> gymnast_pair(const PairCase& c) {
  std::array<TorqueMuscleParams, 2> p = {
      muscle_from_data_set("gymnast", std::string(c.joint) + "_extension", 81.68, 1.73),
      muscle_from_data_set("gymnast", std::string(c.joint) + "_flexion", 81.68, 1.73)};
  for (auto& m : p) {
    m.angle_sign = c.angle_sign;
    m.torque_sign *= c.angle_sign;
  }
  return p;
}

class StoopLifts : public ::testing::TestWithParam<PairCase> {};

TEST_P(StoopLifts, FittedStrengthKeepsActivationsWithinBounds) {
  const PairCase c = GetParam();
  const auto trials = stoops();
  const auto start = gymnast_pair(c);
  const InverseDynamicsFitSummary r = fit_inverse_dynamics(start, trials, c.column);
  std::cout << c.joint << ": " << r.summary.brief << " rounds " << r.rounds << "\n";
  for (const auto& v : r.values)
    std::cout << "  " << v.muscle << "." << v.name << " " << v.start << " -> " << v.value << " (se " << v.se
              << ", data-only " << v.data_se << ", " << v.source << ": " << v.test << ")\n";
  std::cout << "  activation " << r.min_activation << " .. " << r.max_activation << ", unreachable " << r.unreachable
            << "\n";
  for (const auto& w : r.warnings) std::cout << "  warning: " << w << "\n";
  EXPECT_EQ(r.samples, 181 + 196 + 200);
  EXPECT_EQ(r.unreachable, 0);
  EXPECT_LE(r.max_activation, 1.0 + 1e-9);
  EXPECT_GE(r.min_activation, -1e-6);
  // Every sample of every trial, recomputed independently of the fit's bookkeeping.
  const std::array<TorqueMuscle, 2> fitted = {TorqueMuscle(r.muscles[0]), TorqueMuscle(r.muscles[1])};
  double worst = 0;
  for (const auto& t : trials)
    for (Eigen::Index k = 0; k < t.q.rows(); ++k)
      worst = std::max(worst, required_activation(fitted, t.q(k, c.column), t.qdot(k, c.column), t.tau(k, c.column)));
  EXPECT_LE(worst, 1.0 + 1e-9);
  // Standard errors: the posterior one (data + prior) for every value, and
  // the test that decided its source; with no sample near capacity nothing
  // is identifiable.
  for (const auto& v : r.values) {
    if (v.source == "fixed") continue;
    EXPECT_TRUE(std::isfinite(v.se) && v.se > 0) << v.muscle << "." << v.name;
    EXPECT_EQ(v.test.rfind("rank-deficient: ", 0) == 0, !v.identifiable) << v.test;
    EXPECT_EQ(v.source == "fit", v.test.rfind("determined by the data: ", 0) == 0) << v.test;
    if (r.binding_samples == 0) {
      EXPECT_FALSE(v.identifiable) << v.muscle << "." << v.name;
    }
  }
  // The hip extensors work at capacity in the lifts: their strength is identified.
  if (std::string(c.joint) == "hip") {
    EXPECT_GE(r.binding_samples, 1);
    EXPECT_TRUE(r.values[0].identifiable && r.values[0].name == "tau_iso") << r.values[0].name;
    EXPECT_LT(r.values[0].se, 0.3 * r.values[0].start);
  }
  // Regularised: strengths stay within a factor 3 of the population values.
  for (int m = 0; m < 2; ++m) {
    EXPECT_GT(r.muscles[m].tau_iso, start[m].tau_iso / 3) << start[m].name;
    EXPECT_LT(r.muscles[m].tau_iso, start[m].tau_iso * 3) << start[m].name;
  }
}

// qIdx 6 right hip (extension positive in the lifting model), 7 right knee, 12 lumbar.
INSTANTIATE_TEST_SUITE_P(Lifting2017, StoopLifts,
                         ::testing::Values(PairCase{"hip", 6, -1}, PairCase{"knee", 7, 1}, PairCase{"lumbar", 12, 1}),
                         [](const auto& info) { return std::string(info.param.joint); });

TEST(InverseDynamicsInput, MismatchedFilesAreRejected) {
  EXPECT_THROW(read_lifting2017_trial(kDir, "no_such_trial"), InputError);
  EXPECT_THROW(fit_inverse_dynamics(gymnast_pair({"knee", 7, 1}), stoops(), 40), InputError);
}

}  // namespace
}  // namespace bodytwin::identify
