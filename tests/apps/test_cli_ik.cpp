// `bodytwin ik` on a real trial: OpenSim's walking5.c3d, on the model that
// `bodytwin run` scales from the same file's standing frames
// (data/subjects/walking5.yaml).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "calib/opensim_table.hpp"
#include "tests/support/cli_run.hpp"

using bodytwin::testing::run_bodytwin;
using bodytwin::testing::scratch_dir;

namespace {

std::string data(const std::string& rel) { return "'" + std::string(BODYTWIN_DATA_DIR) + "/" + rel + "'"; }

// Frames 600-679 (0-based; 0.32 s of walking in the capture volume, where the
// whole marker set is seen): every frame's marker RMS within 2 cm, the goal
// for IK of a lab's gait trial. (The whole trial's median is 11.1 mm and its
// worst frame 15.2 mm: bench/results/ik.md.) A window keeps the test to
// seconds under ASan.
TEST(CliIk, Walking5MarkersFitWithin2cmAndTheMotionIsOpenSimReadable) {
  const std::string dir = scratch_dir("cli_ik");
  const auto scaled = run_bodytwin("run " + data("subjects/walking5.yaml") + " -o '" + dir + "/subject' -q");
  ASSERT_EQ(scaled.exit_code, 0) << scaled.err;
  const auto r = run_bodytwin("ik --model '" + dir + "/subject/scaling/model.urdf' --trial " +
                              data("c3d/walking5.c3d") + " --frames 600,679 -q -o '" + dir + "/ik'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 80);
  EXPECT_EQ(j["solved"], 80);
  EXPECT_EQ(j["converged"], 80);
  EXPECT_LT(j["worst_rms_m"].get<double>(), 0.02);
  std::printf("walking5 frames 600-679: median marker RMS %.1f mm, worst %.1f mm\n",
              1e3 * j["median_rms_m"].get<double>(), 1e3 * j["worst_rms_m"].get<double>());
  const bodytwin::calib::OpenSimTable mot = bodytwin::calib::read_opensim_table(dir + "/ik/ik.mot");
  ASSERT_TRUE(mot.in_degrees.has_value());
  EXPECT_TRUE(*mot.in_degrees);
  EXPECT_EQ(mot.labels.size(), 39u);
  EXPECT_EQ(mot.time.size(), 80u);
  const int knee = mot.column("knee_flexion_r");
  ASSERT_GE(knee, 0);
  const double knee_peak = mot.values.col(knee).maxCoeff();
  EXPECT_GT(knee_peak, 10.0);  // degrees: a walking knee bends
  EXPECT_LT(knee_peak, 80.0);
  std::ifstream errors(dir + "/ik/marker_errors.csv");
  std::string header;
  std::getline(errors, header);
  EXPECT_EQ(header, "time,solved,markers,rms_m,max_m,worst_marker,iterations,converged");
  // A trial whose markers the model does not have: one line, exit 1, nothing written.
  const auto bad = run_bodytwin("ik --model '" + dir + "/subject/scaling/model.urdf' --trial " +
                                data("trc/exampleFormat.trc") + " -o '" + dir + "/bad'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(bad.err_lines(), 1) << bad.err;
  EXPECT_NE(bad.err.find("exampleFormat.trc: only 0 of the model's markers"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad/ik.mot"));
}

}  // namespace
