// Identification through optimal control — tracking a
// lift with strength scales and back-spring parameters as global parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "core/error.hpp"
#include "devices/catalogue.hpp"
#include "model/fullbody_template.hpp"
#include "model/muscle_set.hpp"
#include "predict/lifting_tracking.hpp"

namespace bodytwin::predict {
using namespace devices;
using namespace ocp;
namespace {

constexpr std::array<int, 3> kGrid{6, 5, 6};
constexpr double kStrength = 1.25;  // synthetic truth: every muscle 25 % stronger than the template
constexpr double kNoise = 0.0044;   // [rad] (0.25°) SD of the noise added to the synthetic angles

SolverOptions tracking_solver() {
  SolverOptions so;
  so.hessian = HessianApproximation::GaussNewton;
  so.tolerance = 1e-8;
  so.max_iterations = 300;
  return so;
}

struct Synthetic {
  SagittalLifter body;
  Solution truth;       // the lifting task with the optimised spring
  MeasuredLift motion;  // its node angles plus noise
};

/// The study's subject (1.73 m, 81.68 kg), the lifting task solved with an
/// optimised spring and 25 % stronger muscles: a motion whose spring is known.
/// The catalogue's back spring (free stiffness and rest angle) on the lifter.
Exoskeleton back_spring(const SagittalLifter& body) {
  return build_exoskeleton({describe("back-spring")}, body.reduced.model, "lifting");
}

class LiftingTracking : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    FullBodyMuscleOptions mo;
    mo.mass_kg = 81.68;
    mo.height_m = 1.73;
    syn_ = std::make_unique<Synthetic>();
    syn_->body = make_sagittal_lifter(build_fullbody_model(generic_dimensions(1.73, 81.68)), fullbody_muscle_set(mo));
    SagittalLifter strong = syn_->body;
    for (auto& d : strong.drives) d.strength = DesignValue::fixed(kStrength);
    LiftingOptions o;
    o.intervals = kGrid;
    SolverOptions so;
    so.tolerance = 1e-8;
    so.constraint_tolerance = 1e-8;
    so.max_iterations = 600;
    const LiftingTask task = lifting_task(strong, o, back_spring(strong));
    syn_->truth = solve(task.problem, so, task.guess);
    std::mt19937 rng(20261213);
    std::normal_distribution<double> noise(0.0, kNoise);
    MeasuredLift& m = syn_->motion;
    m.source = "synthetic";
    for (size_t s = 0; s < syn_->truth.stages.size(); ++s) {
      const StageResult& st = syn_->truth.stages[s];
      for (size_t k = s == 0 ? 0 : 1; k < st.time.size(); ++k) {
        m.time.push_back(st.time[k]);
        m.q.push_back({st.states[k][0] + noise(rng), st.states[k][1] + noise(rng)});
      }
    }
  }
  static void TearDownTestSuite() { syn_.reset(); }

  /// Tracking options for the synthetic motion: its grid and stage times.
  static LiftingTrackingOptions synthetic_options() {
    LiftingTrackingOptions o;
    o.lifting.intervals = kGrid;
    o.phases = {1.0, 1.4};  // the lifting task's durations 1.0 / 0.4 / 1.0 s
    o.angle_sd = kNoise;    // the residual unit is the noise SD, so s² = 1
    return o;
  }
  static std::unique_ptr<Synthetic> syn_;
};
std::unique_ptr<Synthetic> LiftingTracking::syn_;

TEST_F(LiftingTracking, RecoversTheSpringOfASyntheticLiftWithinItsStandardErrors) {
  ASSERT_EQ(syn_->truth.summary.status, Status::Optimal) << syn_->truth.summary.brief();
  const double k_true = syn_->truth.parameters[0], rest_true = syn_->truth.parameters[1];
  LiftingTrackingOptions o = synthetic_options();
  o.exo = back_spring(syn_->body);
  for (auto& s : o.strength) s = DesignValue::fixed(kStrength);  // known: the spring is what is identified
  const LiftingTrackingTask task = lifting_tracking_task(syn_->body, syn_->motion, o);
  ASSERT_EQ(task.problem.np(), 2);
  const TrackingSummary fit = fit_lifting_tracking(task, tracking_solver());
  const Solution& s = fit.solution;
  ASSERT_EQ(s.summary.status, Status::Optimal) << s.summary.brief() << "\n" << s.diagnosis.report();
  const ParameterUncertainty& u = fit.uncertainty;
  std::printf(
      "truth k = %.2f N·m/rad, rest %.4f rad; identified k = %.2f ± %.2f, rest %.4f ± %.4f rad; "
      "s² = %.3f; RMS %.4f / %.4f rad; %d iterations\n",
      k_true, rest_true, s.parameters[0], u.se[0], s.parameters[1], u.se[1], u.residual_variance, fit.rms[0],
      fit.rms[1], s.summary.iterations);
  ASSERT_TRUE(u.determined[0]) << u.reason[0];
  ASSERT_TRUE(u.determined[1]) << u.reason[1];
  // The reported standard errors cover the error (3 SE: a 99.7 % interval
  // if the linearisation holds; over seeds 1-5 and this one the errors were
  // 0.6-1.4 SE and the SEs about twice the spread of the estimates, so they
  // are conservative). The spring is pinned down only by the least-effort
  // assumption (the activations can absorb any spring moment), so its SE is
  // not small: 7 % of k and 0.09-0.15 rad of the rest angle at 0.25° noise on
  // 17 nodes. The bounds below are 2× the largest error over those seeds
  // (k: 5 %, rest: 0.13 rad); noise-free, the grid's effort quadrature
  // (trapezoid vs the lifting task's integral) alone moves them by 0.1 % and
  // 0.025 rad.
  EXPECT_NEAR(s.parameters[0], k_true, 3 * u.se[0]);
  EXPECT_NEAR(s.parameters[1], rest_true, 3 * u.se[1] + 0.025);
  EXPECT_NEAR(s.parameters[0], k_true, 0.1 * k_true);
  EXPECT_NEAR(s.parameters[1], rest_true, 0.25);
  EXPECT_LT(u.se[0], 0.2 * k_true);
  EXPECT_LT(u.se[1], 0.25);
  // The motion follows the data to within the noise.
  EXPECT_LT(fit.rms[0], 2 * kNoise);
  EXPECT_LT(fit.rms[1], 2 * kNoise);
}

TEST_F(LiftingTracking, StrengthScalesAreFlaggedUndetermined) {
  // Free strength with the activations free: a stronger muscle needs a smaller
  // activation, so the effort term drives an active muscle's scale to its
  // upper bound, and an unused one has no effect; neither gets a number.
  LiftingTrackingOptions o = synthetic_options();
  const LiftingTrackingTask task = lifting_tracking_task(syn_->body, syn_->motion, o);
  ASSERT_EQ(task.problem.np(), 4);
  const TrackingSummary fit = fit_lifting_tracking(task, tracking_solver());
  ASSERT_EQ(fit.solution.summary.status, Status::Optimal) << fit.solution.summary.brief();
  for (int c = 0; c < 4; ++c) {
    std::printf("%s = %.3f: %s\n", task.problem.parameter_names[c].c_str(), fit.solution.parameters[c],
                fit.uncertainty.reason[c].c_str());
    EXPECT_FALSE(fit.uncertainty.determined[c]) << task.problem.parameter_names[c];
    EXPECT_TRUE(std::isnan(fit.uncertainty.se[c]));
    EXPECT_FALSE(fit.uncertainty.reason[c].empty());
  }
  EXPECT_LT(fit.rms[0], 2 * kNoise);
}

TEST(LiftingTrackingData, TracksTheRealStoop1Lift) {
  const MeasuredLift m = read_lifting_ik(std::string(BODYTWIN_DATA_DIR) + "/lifting2017/ik/qIK_stoop1_2D.csv");
  ASSERT_EQ(m.time.size(), 181u);
  FullBodyMuscleOptions mo;
  mo.mass_kg = 81.68;
  mo.height_m = 1.73;
  const SagittalLifter body =
      make_sagittal_lifter(build_fullbody_model(generic_dimensions(1.73, 81.68)), fullbody_muscle_set(mo));
  LiftingTrackingOptions o;
  o.lifting.intervals = kGrid;
  // The template's strength and the spring: without the spring the bent
  // pauses need more than full activation of the template's lumbar
  // extensors (IPOPT does not converge); free strength scales need a finer
  // grid (they converge on 10/8/10 and 15/12/15, not on 6/5/6).
  o.exo = back_spring(body);
  for (auto& v : o.strength) v = DesignValue::fixed(1.0);
  const LiftingTrackingTask task = lifting_tracking_task(body, m, o);
  // Detected phases: the lower trunk reaches its plateau at ~1.45 s and leaves
  // it when the box rises (2.2 s: id/q_stoop1.csv's box height).
  EXPECT_NEAR(task.durations[0], 1.45, 0.2);
  EXPECT_NEAR(task.durations[0] + task.durations[1], 2.2, 0.15);
  const TrackingSummary fit = fit_lifting_tracking(task, tracking_solver());
  const Solution& s = fit.solution;
  ASSERT_EQ(s.summary.status, Status::Optimal) << s.summary.brief() << "\n" << s.diagnosis.report();
  std::printf(
      "stoop1: k = %.1f ± %.1f N·m/rad, rest %.3f ± %.3f rad; RMS lumbar %.5f rad, thoracic %.5f rad, "
      "%d iterations, %.2f s\n",
      s.parameters[0], fit.uncertainty.se[0], s.parameters[1], fit.uncertainty.se[1], fit.rms[0], fit.rms[1],
      s.summary.iterations, s.summary.wall_time);
  // Within 0.5° at the nodes: with 4 activations per node the model passes
  // through the measured node angles (0.004° here); the bound leaves room for
  // the effort term pulling it off a hard-to-reach sample.
  EXPECT_LT(fit.rms[0], 0.0087);
  EXPECT_LT(fit.rms[1], 0.0087);
  EXPECT_TRUE(fit.uncertainty.determined[0]) << fit.uncertainty.reason[0];
}

TEST(LiftingTrackingData, BadMotionFilesAreOneLineErrors) {
  std::string good;
  for (int k = 0; k < 12; ++k) {
    good += std::to_string(0.02 * k);
    for (int c = 1; c <= 18; ++c) good += ",0.1";
    good += "\n";
  }
  EXPECT_EQ(parse_lifting_ik(good, "ok.csv").time.size(), 12u);
  auto message = [](const std::string& text) {
    try {
      parse_lifting_ik(text, "bad.csv");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string short_row = good.substr(0, good.find('\n') + 1) + "0.02,0.1,0.1,0.1\n";
  EXPECT_NE(message(short_row).find("column 4"), std::string::npos) << message(short_row);
  std::string nan = good;
  nan.replace(nan.find("0.1"), 3, "nan");
  EXPECT_NE(message(nan).find("not a finite number"), std::string::npos) << message(nan);
  EXPECT_NE(message(good.substr(0, good.find('\n') + 1)).find("at least 10"), std::string::npos);
  std::string back = good;
  back.replace(back.find("0.040000"), 8, "0.010000");
  EXPECT_NE(message(back).find("does not increase"), std::string::npos) << message(back);
  for (const std::string& m : {message(short_row), message(nan), message(back)}) {
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind("bad.csv", 0), 0u) << m;
  }
}

}  // namespace
}  // namespace bodytwin::predict
