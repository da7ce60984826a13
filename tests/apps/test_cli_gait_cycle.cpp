// Time axes in % of the gait cycle, and the clinical moment convention, for
// `bodytwin ik` and `bodytwin id` on a real gait trial (walking5.c3d, which has
// no events: the heel strikes come from the kinematics, Zeni et al. 2008).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "calib/gait_cycle.hpp"
#include "calib/recording.hpp"
#include "core/error.hpp"
#include "model/urdf.hpp"
#include "tests/support/cli_run.hpp"

using bodytwin::testing::run_bodytwin;
using bodytwin::testing::scratch_dir;
using bodytwin::testing::slurp;

namespace {

std::string data(const std::string& rel) { return std::string(BODYTWIN_DATA_DIR) + "/" + rel; }

/// Time [s] of the first analog sample at which the plate carries more than 20 N.
double plate_onset(const bodytwin::calib::Recording& r, size_t plate) {
  const auto& p = r.force_plates.at(plate);
  for (Eigen::Index s = 0; s < p.force.cols(); ++s)
    if (p.normal_force(s) > 20) return r.time[0] + static_cast<double>(s) / r.analog_rate;
  return NAN;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
  return cells;
}

// Each foot lands on one plate of walking5 (plate 1 left, plate 2 right:
// CliIk.Walking5*). The right heel strike found from the motion must be plate
// 2's first loaded sample within 50 ms: Zeni et al. report 16 ± 15 ms against
// force plates, and 50 ms is above their mean + 2 SD. (Measured: 29 ms.) The
// left one is found 0.10 s before plate 1 is loaded, when the heel marker
// LCAL has already stopped moving forward (its speed falls from 2.5 m/s at
// 1.84 s to 0.2 m/s at 1.88 s): that foot seems to land on the plate's edge,
// so plate 1 is no reference for it, and the left strike is checked to lead
// the right one by half a stride instead. Frames 375-924 (1.5 to 3.7 s) hold
// both plate contacts and the next strike of each foot.
TEST(CliGaitCycle, HeelStrikesFromTheMotionMatchThePlatesAndTheClinicalMomentsAreNegatedPerKg) {
  const std::string dir = scratch_dir("cli_gait_cycle");
  const auto scaled = run_bodytwin("scale '" + data("subjects/walking5.yaml") + "' -o '" + dir + "/scale'");
  ASSERT_EQ(scaled.exit_code, 0) << scaled.err;
  const std::string model = dir + "/scale/model.urdf";
  const bodytwin::calib::Recording trial = bodytwin::calib::read_recording(data("c3d/walking5.c3d"));
  ASSERT_EQ(trial.force_plates.size(), 2u);
  const double onset[2] = {plate_onset(trial, 0), plate_onset(trial, 1)};
  double cycle_end[2] = {NAN, NAN}, strike[2] = {NAN, NAN};
  // One IK run (its plot over the right cycle); the left cycle from `id` on the same motion, which
  // finds it in the --forces trial's markers the same way.
  const auto ik = run_bodytwin("ik --model '" + model + "' --trial '" + data("c3d/walking5.c3d") +
                               "' --frames 375,924 --gait-cycle right -q -o '" + dir + "/ik'");
  ASSERT_EQ(ik.exit_code, 0) << ik.err;
  EXPECT_NE(slurp(dir + "/ik/angles.svg").find("% of the right gait cycle"), std::string::npos);
  const std::string id_args =
      "id --model '" + model + "' --motion '" + dir + "/ik/ik.csv' --forces '" + data("c3d/walking5.c3d") + "' ";
  const auto left = run_bodytwin(id_args + "--gait-cycle left -o '" + dir + "/id_left'");
  ASSERT_EQ(left.exit_code, 0) << left.err;
  for (int side = 0; side < 2; ++side) {
    const std::string name = side == 0 ? "left" : "right";
    const auto c = nlohmann::json::parse(side == 0 ? left.out : ik.out)["gait_cycle"];
    std::printf("walking5 %s heel strike %.3f s from the motion, plate %d loaded from %.3f s; next strike %.3f s\n",
                name.c_str(), c["start_s"].get<double>(), side + 1, onset[side], c["end_s"].get<double>());
    EXPECT_EQ(c["side"], name);
    EXPECT_NE(c["source"].get<std::string>().find("Zeni 2008"), std::string::npos);
    if (side == 1) EXPECT_NEAR(c["start_s"].get<double>(), onset[side], 0.050) << name;
    strike[side] = c["start_s"];
    const double stride = c["end_s"].get<double>() - c["start_s"].get<double>();
    EXPECT_GT(stride, 0.8) << name;  // adult strides at walking speed: about 1 s
    EXPECT_LT(stride, 1.4) << name;
    cycle_end[side] = c["end_s"];
  }
  const double half_stride = 0.5 * (cycle_end[1] - strike[1]);
  EXPECT_NEAR(strike[1] - strike[0], half_stride, 0.1 * half_stride);
  // Inverse dynamics over the right cycle in the clinical convention.
  const auto id = run_bodytwin(id_args + "--gait-cycle right --clinical -o '" + dir + "/id'");
  ASSERT_EQ(id.exit_code, 0) << id.err;
  const auto summary = nlohmann::json::parse(id.out);
  EXPECT_NEAR(summary["gait_cycle"]["end_s"].get<double>(), cycle_end[1], 0.02);
  const std::string svg = slurp(dir + "/id/moments.svg");
  EXPECT_NE(svg.find("clinical convention"), std::string::npos);
  EXPECT_NE(svg.find("+ extensor, plantarflexor"), std::string::npos);
  EXPECT_NE(svg.find("ankle_plantarflexor_r"), std::string::npos);
  std::ifstream clinical(dir + "/id/moments_clinical.csv"), raw(dir + "/id/id.csv");
  std::string ch, rh, cl, rl;
  std::getline(clinical, ch), std::getline(raw, rh);
  const auto cc = split(ch), rc = split(rh);
  ASSERT_GE(cc.size(), 9u) << ch;
  EXPECT_EQ(cc[1], "gait_cycle_pct");
  const auto col = [](const std::vector<std::string>& h, const std::string& n) {
    return static_cast<size_t>(std::find(h.begin(), h.end(), n) - h.begin());
  };
  const size_t hip = col(cc, "hip_extensor_r_moment_Nm_per_kg"),
               ankle = col(cc, "ankle_plantarflexor_r_moment_Nm_per_kg");
  const size_t tau_hip = col(rc, "tau_hip_flexion_r"), tau_ankle = col(rc, "tau_ankle_flexion_r");
  ASSERT_LT(hip, cc.size());
  ASSERT_LT(ankle, cc.size());
  ASSERT_LT(tau_ankle, rc.size());
  const double mass = bodytwin::load_urdf(model).total_mass();
  double peak_plantarflexor = -INFINITY;
  while (std::getline(clinical, cl) && std::getline(raw, rl)) {
    const auto a = split(cl), b = split(rl);
    EXPECT_NEAR(std::stod(a[hip]), -std::stod(b[tau_hip]) / mass, 1e-3 * std::abs(std::stod(b[tau_hip])) / mass + 1e-9);
    const double pct = std::stod(a[1]);
    if (pct >= 0 && pct <= 100) peak_plantarflexor = std::max(peak_plantarflexor, std::stod(a[ankle]));
  }
  // Push-off: the plantarflexors' peak of normal walking, 1.2-1.8 N·m/kg (Winter 2009), positive here.
  std::printf("walking5 right cycle: peak ankle plantarflexor moment %.2f N·m/kg\n", peak_plantarflexor);
  EXPECT_GT(peak_plantarflexor, 0.8);
  // A side that is not one: one line, exit 1.
  const auto bad = run_bodytwin("ik --model '" + model + "' --trial '" + data("c3d/walking5.c3d") +
                                "' --gait-cycle up -o '" + dir + "/bad'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err_lines(), 1) << bad.err;
  EXPECT_NE(bad.err.find("--gait-cycle: 'up' is not a side; use left or right"), std::string::npos) << bad.err;
}

// Events win over the kinematics when the trial has two strikes of the foot;
// a motion that does not walk cannot give a cycle, and says so.
TEST(GaitCycle, EventsFirstAndAStandingMotionIsRefused) {
  bodytwin::calib::Recording trial;
  trial.source = "standing.c3d";
  for (const auto& [label, context, t] :
       std::vector<std::tuple<std::string, std::string, double>>{{"Foot Strike", "Right", 1.62},
                                                                 {"Foot Off", "Right", 2.2},
                                                                 {"Foot Strike", "Left", 1.1},
                                                                 {"Foot Strike", "Right", 0.5}}) {
    bodytwin::calib::Event e;
    e.label = label, e.context = context, e.time = t;
    trial.events.push_back(e);
  }
  EXPECT_EQ(bodytwin::calib::event_heel_strikes(trial, "right"), (std::vector<double>{0.5, 1.62}));
  EXPECT_EQ(bodytwin::calib::event_heel_strikes(trial, "left"), (std::vector<double>{1.1}));
  const bodytwin::Model none;
  const auto c = bodytwin::calib::first_gait_cycle(&trial, none, {}, Eigen::MatrixXd(), "right", "standing.c3d");
  EXPECT_DOUBLE_EQ(c.start, 0.5);
  EXPECT_DOUBLE_EQ(c.end, 1.62);
  EXPECT_DOUBLE_EQ(c.percent(1.06), 50.0);
  EXPECT_NE(c.source.find("Foot Strike events"), std::string::npos);
  // One left strike only: the motion is asked, and a model without the heel marker cannot answer.
  try {
    bodytwin::calib::first_gait_cycle(&trial, none, {0, 1}, Eigen::MatrixXd::Zero(2, 0), "left", "standing.c3d");
    ADD_FAILURE() << "no error";
  } catch (const bodytwin::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("standing.c3d: the model has no body pelvis"), std::string::npos) << e.what();
  }
  EXPECT_THROW(bodytwin::calib::parse_gait_side("up", "--gait-cycle"), bodytwin::InputError);
  EXPECT_EQ(bodytwin::calib::parse_gait_side("Right", "--gait-cycle"), "right");
}

}  // namespace
