// Stoop lifting of a 15 kg box with and without a
// back-support exoskeleton, on a coarse grid (the study's is 15/12/15).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "model/fullbody_template.hpp"
#include "model/muscle_set.hpp"
#include "model/rnea.hpp"
#include "predict/lifting.hpp"

namespace bodytwin::predict {
using namespace devices;
using namespace ocp;
namespace {

/// Peak lumbar extension moment of a real stoop lift: −min of column 12 of
/// lifting2017 id/tau_stoopK.csv (data/lifting2017/PROVENANCE.md) [N·m].
double measured_peak(int k) {
  std::ifstream in(std::string(BODYTWIN_DATA_DIR) + "/lifting2017/id/tau_stoop" + std::to_string(k) + ".csv");
  EXPECT_TRUE(in.good());
  double lo = 0;
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (int c = 0; c <= 12 && std::getline(ss, cell, ','); ++c)
      if (c == 12) lo = std::min(lo, std::stod(cell));
    ++rows;
  }
  EXPECT_GT(rows, 100);
  return -lo;
}

struct Lifts {
  SagittalLifter body;
  LiftingTask plain, exo;
  Solution plain_sol, exo_sol;
};

/// One solve per case for the whole suite (the solves are what costs; IPOPT
/// is not thread-safe, so they run one after the other), both from the task's
/// default guess. (Starting the exo solve from the no-exo optimum took more
/// iterations, 166 vs 121: the spring changes the activations a lot.)
class OcpLifting : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The study's subject: 1.73 m, 81.68 kg (lifting2017 SOURCES entry).
    FullBodyMuscleOptions mo;
    mo.mass_kg = 81.68;
    mo.height_m = 1.73;
    lifts_ = std::make_unique<Lifts>();
    lifts_->body = make_sagittal_lifter(build_fullbody_model(generic_dimensions(1.73, 81.68)), fullbody_muscle_set(mo));
    LiftingOptions o;
    o.intervals = kGrid;
    SolverOptions so;
    so.tolerance = 1e-6;
    so.constraint_tolerance = 1e-6;
    so.max_iterations = 400;
    lifts_->plain = lifting_task(lifts_->body, o);
    lifts_->plain_sol = solve(lifts_->plain.problem, so, lifts_->plain.guess);
    lifts_->exo = lifting_task(lifts_->body, o,
                               build_exoskeleton({describe("back-spring")}, lifts_->body.reduced.model, "lifting"));
    lifts_->exo_sol = solve(lifts_->exo.problem, so, lifts_->exo.guess);
  }
  static void TearDownTestSuite() { lifts_.reset(); }
  /// Coarse, but fine enough for the peak: on 4/3/4 the lift's first interval
  /// is a quarter second and its peak 32 % above the data (215 N·m here, 6/5/6).
  static constexpr std::array<int, 3> kGrid{6, 5, 6};
  static std::unique_ptr<Lifts> lifts_;
};
std::unique_ptr<Lifts> OcpLifting::lifts_;

TEST(OcpLiftingOptions, ValidateNamesTheOptionAsTheCallerCallsItAndWhatToDo) {
  LiftingOptions o;
  EXPECT_EQ(o.validate(), "");
  o.box_mass = -3;
  EXPECT_EQ(o.validate(), "box_mass: -3 kg is outside [0, 100]; give the box's mass in kg");
  EXPECT_EQ(o.validate({{"box_mass", "--box-mass"}}),
            "--box-mass: -3 kg is outside [0, 100]; give the box's mass in kg");
  o = LiftingOptions();
  o.intervals[1] = 0;
  EXPECT_EQ(o.validate({{"intervals", "exoskeleton.intervals"}}),
            "exoskeleton.intervals: 0 is out of range; give 3 whole numbers from 1 to 1000 (bend, pause, lift), e.g. "
            "15,12,15");
  o = LiftingOptions();
  o.durations[2] = 0;
  EXPECT_NE(o.validate().find("durations: 0 s;"), std::string::npos) << o.validate();
  // lifting_task refuses what validate refuses, with its message.
  o.box_mass = 200;
  try {
    lifting_task(SagittalLifter(), o);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lifting task: box_mass: 200 kg is outside [0, 100]; give the box's mass in kg");
  }

  std::array<int, 3> iv{0, 0, 0};
  EXPECT_EQ(lifting_intervals({6, 5, 6}, iv), "");
  EXPECT_EQ(iv, (std::array<int, 3>{6, 5, 6}));
  EXPECT_EQ(lifting_intervals({6, 5}, iv),
            "got 2 numbers; give 3 whole numbers from 1 to 1000 (bend, pause, lift), e.g. 15,12,15");
  EXPECT_EQ(lifting_intervals({6, 2.5, 6}, iv).substr(0, 13), "entry 2 is 2.");
  EXPECT_EQ(lifting_intervals({6, 5, NAN}, iv).substr(0, 25), "entry 3 is not a number; ");
  EXPECT_EQ(lifting_intervals({6, 5, 1001}, iv).substr(0, 16), "entry 3 is 1001;");
  EXPECT_EQ(iv, (std::array<int, 3>{6, 5, 6}));  // untouched by a refused list
}

TEST_F(OcpLifting, WithoutExoConvergesWithinThirtyPercentOfTheMeasuredLumbarPeaks) {
  const Solution& s = lifts_->plain_sol;
  ASSERT_EQ(s.summary.status, Status::Optimal) << s.summary.brief() << "\n" << s.diagnosis.report();
  const LiftingReport r = lifting_report(lifts_->plain, s);
  std::printf("no exo: objective %.4f s, peak lumbar extension %.1f N·m, cumulative %.1f N·m·s, %d iterations\n",
              r.objective, r.peak_lumbar_extension, r.cumulative_lumbar_extension, s.summary.iterations);
  for (int k = 1; k <= 3; ++k) {
    const double peak = measured_peak(k);
    EXPECT_NEAR(r.peak_lumbar_extension, peak, 0.3 * peak) << "stoop" << k;
  }
  EXPECT_EQ(r.peak_interaction_force, 0.0);
}

TEST_F(OcpLifting, OptimisedSpringNeverIncreasesTheObjective) {
  const Solution& s = lifts_->exo_sol;
  ASSERT_EQ(s.summary.status, Status::Optimal) << s.summary.brief() << "\n" << s.diagnosis.report();
  ASSERT_EQ(s.parameters.size(), 2u);  // back_spring.stiffness, back_spring.rest_angle
  const LiftingReport plain = lifting_report(lifts_->plain, lifts_->plain_sol);
  const LiftingReport exo = lifting_report(lifts_->exo, s);
  std::printf(
      "exo: k = %.1f N·m/rad, rest %.3f rad; objective %.4f s (without %.4f), peak lumbar %.1f N·m "
      "(without %.1f), cumulative %.1f N·m·s, peak interaction %.1f N, %d iterations\n",
      s.parameters[0], s.parameters[1], exo.objective, plain.objective, exo.peak_lumbar_extension,
      plain.peak_lumbar_extension, exo.cumulative_lumbar_extension, exo.peak_interaction_force, s.summary.iterations);
  EXPECT_LE(exo.objective, plain.objective * (1 + 1e-6));
  EXPECT_GT(exo.peak_exo_torque, 0.0);
  EXPECT_GT(exo.peak_interaction_force, 0.0);
  // The outputs and peaks carry the device's part names.
  ASSERT_EQ(exo.device_peaks.size(), 1u);
  EXPECT_EQ(exo.device_peaks[0].first, "back_spring_torque_Nm");
  EXPECT_EQ(exo.device_peaks[0].second, exo.peak_exo_torque);
  const auto& names = lifts_->exo.output_names;
  for (const char* col :
       {"back_spring_torque_Nm", "exo_trunk_frame_fx_N", "exo_trunk_frame_fz_N", "exo_trunk_frame_my_Nm"})
    EXPECT_NE(std::find(names.begin(), names.end(), col), names.end()) << col;
}

TEST_F(OcpLifting, InteractionForcesBalanceTheHumanEquations) {
  // At every node of the exo solution: the human alone (no exo mass), driven by
  // its muscle moments and loaded by the exo's interaction wrench, has the
  // accelerations of the coupled model (rigid attachment).
  const LiftingTask& task = lifts_->exo;
  const Solution& s = lifts_->exo_sol;
  const SagittalLifter& b = lifts_->body;
  const auto& names = task.output_names;
  auto col = [&](const char* n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  const double* p = s.parameters.data();
  int checked = 0;
  for (size_t k = 0; k < s.stages.size(); ++k) {
    Model human = b.reduced.model;
    if (k == 2)  // lift: the box in the hand, as lifting_task adds it
      human.I[b.hand_body] +=
          SpatialInertia<double>::from_com(15.0, b.grip, Mat3<double>::Identity() * 15.0 * 0.09 / 6);
    Data d(human);
    const StageResult& st = s.stages[k];
    for (size_t n = 0; n < st.time.size(); ++n) {
      const std::vector<double>& x = st.states[n];
      std::vector<double> xdot(4);
      task.problem.stages[k].dynamics(st.time[n] - st.start_time, x.data(), st.controls[n].data(), p, xdot.data());
      VecX<double> q(2), qd(2), qdd(2);
      for (int i = 0; i < 2; ++i) {
        q[i] = x[i];
        qd[i] = x[2 + i];
        qdd[i] = xdot[2 + i];
      }
      forward_kinematics(human, d, q, qd, qdd);
      const auto w = interaction_wrenches(task.exo, human, d, p, nullptr, q, qd);
      std::vector<Vec6<double>> f_ext(2, Vec6<double>::Zero());
      f_ext[b.trunk_body] = w[0];
      const VecX<double> tau = rnea(human, d, q, qd, qdd, f_ext);
      const double scale = 1 + std::abs(st.outputs[n][col("lumbar_moment_Nm")]);
      EXPECT_NEAR(tau[b.thoracic], st.outputs[n][col("thoracic_moment_Nm")], 1e-8 * scale);
      EXPECT_NEAR(tau[b.lumbar], st.outputs[n][col("lumbar_moment_Nm")], 1e-8 * scale);
      ++checked;
    }
  }
  EXPECT_EQ(checked, (kGrid[0] + 1) + (kGrid[1] + 1) + (kGrid[2] + 1));
}

}  // namespace
}  // namespace bodytwin::predict
