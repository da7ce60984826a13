// Black-box tests of `bodytwin inspect` and `bodytwin convert`.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/cli_run.hpp"

using bodytwin::testing::run_bodytwin;
using bodytwin::testing::scratch_dir;

namespace {
std::string data(const std::string& rel) { return "'" + std::string(BODYTWIN_DATA_DIR) + "/" + rel + "'"; }
}  // namespace

TEST(CliRecording, InspectJsonHasTheDocumentedKeys) {
  const auto r = run_bodytwin("inspect " + data("c3d/sample01_Eb015pi.c3d") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"points", "frames", "first_frame", "point_rate", "analog_channels", "analog_rate", "units",
                        "marker_names", "events", "force_plates", "missing_point_frames", "warnings"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["points"], 26);
  EXPECT_EQ(j["frames"], 450);
  EXPECT_EQ(j["first_frame"], 1);
  EXPECT_DOUBLE_EQ(j["point_rate"].get<double>(), 50.0);
  EXPECT_EQ(j["analog_channels"], 16);
  EXPECT_DOUBLE_EQ(j["analog_rate"].get<double>(), 200.0);
  EXPECT_EQ(j["units"], "mm");
  EXPECT_EQ(j["marker_names"][0], "RFT1");
  ASSERT_EQ(j["events"].size(), 3u);
  EXPECT_EQ(j["events"][0]["label"], "RIC");
  EXPECT_TRUE(j["events"][0].contains("context"));
  EXPECT_NEAR(j["events"][0]["time"].get<double>(), 2.72, 1e-4);
  EXPECT_EQ(j["force_plates"].size(), 2u);
  EXPECT_EQ(j["force_plates"][0]["type"], 2);
  EXPECT_GT(j["missing_point_frames"].get<int>(), 0);
}

TEST(CliRecording, InspectTextAndWarningsOnStderr) {
  const auto r = run_bodytwin("inspect " + data("c3d/s16_basketball.c3d"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("markers: 22"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("warning"), std::string::npos);
}

TEST(CliRecording, ConvertC3DToTrcWithFillAndFilter) {
  const std::string dir = scratch_dir("cli_convert");
  const auto r = run_bodytwin("convert " + data("c3d/walking5.c3d") + " '" + dir + "/w.trc' --fill-gaps 10 --filter 6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("filled"), std::string::npos);
  const auto j = nlohmann::json::parse(run_bodytwin("inspect '" + dir + "/w.trc' --json").out);
  EXPECT_EQ(j["points"], 40);
  EXPECT_EQ(j["frames"], 1103);
  EXPECT_EQ(j["units"], "mm");
  const auto c = run_bodytwin("convert '" + dir + "/w.trc' '" + dir + "/w.c3d' --resample 100");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto k = nlohmann::json::parse(run_bodytwin("inspect '" + dir + "/w.c3d' --json").out);
  EXPECT_EQ(k["frames"], 441);
  EXPECT_DOUBLE_EQ(k["point_rate"].get<double>(), 100.0);
  const auto v = run_bodytwin("convert '" + dir + "/w.c3d' '" + dir + "/w.csv'");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(nlohmann::json::parse(run_bodytwin("inspect '" + dir + "/w.csv' --json").out)["points"], 40);
}

TEST(CliRecording, ErrorsAreOneLineWithExitCode1) {
  const std::string dir = scratch_dir("cli_convert_err");
  auto r = run_bodytwin("convert " + data("trc/Knee.trc") + " '" + dir + "/x.xyz'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("bodytwin: error:"), std::string::npos);
  r = run_bodytwin("convert " + data("trc/Knee.trc") + " '" + dir + "/x.trc' --filter 150");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  r = run_bodytwin("convert " + data("trc/Knee.trc") + " '" + dir + "/x.trc' --cluster A,B");
  EXPECT_EQ(r.exit_code, 1);
  r = run_bodytwin("inspect " + data("trc/PROVENANCE.md"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
}

TEST(CliRecording, GroundReactionsToOpenSimAndTablesInspected) {
  const std::string dir = scratch_dir("cli_convert_opensim");
  // walking5 (z-up lab) into OpenSim's y-up ground: the vertical force becomes ground_force_vy.
  const auto r = run_bodytwin("convert " + data("c3d/walking5.c3d") + " '" + dir + "/grf.mot' --rotate x:-90");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("OpenSim external-loads layout"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(run_bodytwin("inspect '" + dir + "/grf.mot' --json").out);
  EXPECT_EQ(j["format"], "opensim");
  EXPECT_EQ(j["rows"], 8824);  // every analog sample at 2000 Hz
  ASSERT_EQ(j["columns"].size(), 18u);
  EXPECT_EQ(j["columns"][1], "ground_force_vy");
  EXPECT_EQ(j["in_degrees"], "yes");
  // An old SIMM IK file upgraded to OpenSim 4's header, and the text summary.
  const auto c = run_bodytwin("convert " + data("opensim/subject01_walk1_ik.mot") + " '" + dir + "/ik.sto'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.err.find("columns appear twice"), std::string::npos) << c.err;  // the old file's repeated GRF labels
  const auto t = run_bodytwin("inspect '" + dir + "/ik.sto'");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("rows: 73 from 0.4000 to 1.6000 s"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("knee_angle_r"), std::string::npos);
  // Bad requests: one line each, nothing written.
  for (const auto& [args, what] : std::vector<std::pair<std::string, std::string>>{
           {"convert " + data("c3d/walking5.c3d") + " '" + dir + "/bad.mot' --rotate x90", "--rotate: 'x90'"},
           {"convert " + data("c3d/sample01_Eb015pi.c3d") + " '" + dir + "/bad.trc' --rotate q:1", "--rotate: 'q:1'"},
           {"convert " + data("opensim/subject01_walk1_ik.mot") + " '" + dir + "/bad.trc'", "converts to .mot or .sto"},
           {"convert " + data("trc/exampleFormat.trc") + " '" + dir + "/bad.mot'", "no force plates"}}) {
    const auto b = run_bodytwin(args);
    EXPECT_EQ(b.exit_code, 1) << args;
    EXPECT_EQ(b.err_lines(), 1) << b.err;
    EXPECT_NE(b.err.find(what), std::string::npos) << b.err;
  }
  for (const char* f : {"bad.mot", "bad.trc"}) EXPECT_FALSE(std::filesystem::exists(dir + "/" + f)) << f;
}

// A C3D whose parameter section has no groups (c3d.org sample 20) is read
// from its header: `inspect` succeeds and warns that the markers are unnamed.
TEST(CliRecording, InspectReadsAC3DWithoutParameterGroups) {
  const std::string dir = scratch_dir("cli_no_parameters");
  std::ifstream in(std::string(BODYTWIN_DATA_DIR) + "/c3d/sample02_pc_real.c3d", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1024u);
  const std::size_t pblock = static_cast<unsigned char>(bytes[0]);
  const std::size_t dblock = static_cast<unsigned char>(bytes[16]) | static_cast<unsigned char>(bytes[17]) << 8;
  ASSERT_GT(dblock, pblock);
  ASSERT_GE(pblock, 2u);
  std::fill(bytes.begin() + static_cast<long>((pblock - 1) * 512),
            bytes.begin() + static_cast<long>((dblock - 1) * 512), '\0');
  std::ofstream(dir + "/blank.c3d", std::ios::binary) << bytes;
  const auto r = run_bodytwin("inspect '" + dir + "/blank.c3d'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + dir + "/blank.c3d: the parameter section (byte 512) has no groups"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("markers are unnamed (M001, M002, ...)"), std::string::npos) << r.err;
  const auto original =
      nlohmann::json::parse(run_bodytwin("inspect " + data("c3d/sample02_pc_real.c3d") + " --json").out);
  const auto j = nlohmann::json::parse(run_bodytwin("inspect '" + dir + "/blank.c3d' --json").out);
  EXPECT_EQ(j["points"], original["points"]);
  EXPECT_EQ(j["frames"], original["frames"]);
  EXPECT_EQ(j["point_rate"], original["point_rate"]);
  EXPECT_EQ(j["marker_names"][0], "M001");
  EXPECT_EQ(j["units"], "mm");
  EXPECT_TRUE(j["force_plates"].empty());
}

// In a y-up lab the peak vertical force is along each plate's normal: walking5
// turned into a y-up lab reports the same peaks as the z-up original.
TEST(CliRecording, InspectPeakVerticalForceInAYUpLab) {
  const std::string dir = scratch_dir("cli_y_up");
  const auto c = run_bodytwin("convert " + data("c3d/walking5.c3d") + " '" + dir + "/y_up.c3d' --rotate x:-90");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto o = nlohmann::json::parse(run_bodytwin("inspect " + data("c3d/walking5.c3d") + " --json").out);
  const auto y = nlohmann::json::parse(run_bodytwin("inspect '" + dir + "/y_up.c3d' --json").out);
  ASSERT_EQ(o["force_plates"].size(), 2u);
  ASSERT_EQ(y["force_plates"].size(), 2u);
  for (int p = 0; p < 2; ++p) {
    const double peak = o["force_plates"][p]["peak_vertical_force_N"].get<double>();
    EXPECT_GT(peak, 500.0) << "plate " << p + 1;
    EXPECT_NEAR(y["force_plates"][p]["peak_vertical_force_N"].get<double>(), peak, 1e-6 * peak) << "plate " << p + 1;
    EXPECT_NEAR(o["force_plates"][p]["normal"][2].get<double>(), 1.0, 1e-6);
    EXPECT_NEAR(y["force_plates"][p]["normal"][1].get<double>(), 1.0, 1e-6);
  }
  const auto t = run_bodytwin("inspect '" + dir + "/y_up.c3d'");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("peak vertical force"), std::string::npos) << t.out;
}
