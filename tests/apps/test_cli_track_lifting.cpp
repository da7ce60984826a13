// Black-box test of `bodytwin track-lifting`: the real
// stoop1 lift tracked on a coarse grid, its files, IPOPT's own status, and
// one-line errors for bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/cli_run.hpp"

using bodytwin::testing::lifting2017_subject_dir;
using bodytwin::testing::run_bodytwin;
using bodytwin::testing::slurp;

namespace {

const std::string kMotion = std::string(BODYTWIN_DATA_DIR) + "/lifting2017/ik/qIK_stoop1_2D.csv";

std::string base_args(const std::string& dir) {
  return "track-lifting --model '" + dir + "/model.urdf' --muscles '" + dir + "/muscles.json' ";
}

TEST(CliTrackLifting, TracksStoop1WithTheSpringAndWritesTheIdentification) {
  const std::string dir = lifting2017_subject_dir("cli_track_ok");
  const auto r = run_bodytwin(base_args(dir) + "--motion '" + kMotion +
                              "' --exo back-spring --strength fixed --intervals 6,5,6 -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("status: optimal (IPOPT Solve_Succeeded"), std::string::npos) << r.out;
  for (const char* f : {"identified.json", "tracked.csv", "tracking.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  const auto j = nlohmann::json::parse(slurp(dir + "/out/identified.json"));
  EXPECT_EQ(j["ipopt_status"], "Solve_Succeeded");
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_GT(j["iterations"].get<int>(), 0);
  for (const char* dof : {"lumbar_flexion", "thoracic_flexion"}) {
    const double rad = j["tracking_rms"][dof]["rad"], deg = j["tracking_rms"][dof]["deg"];
    EXPECT_NEAR(deg, rad * 180 / M_PI, 1e-9) << dof;
    EXPECT_LT(deg, 2.0) << dof;
  }
  ASSERT_EQ(j["parameters"].size(), 2u);
  for (const auto& [name, p] : j["parameters"].items()) {
    // A number exactly when determined.
    EXPECT_EQ(p["standard_error"].is_number(), p["determined"].get<bool>()) << name;
    EXPECT_EQ(p["reason"].get<std::string>().empty(), p["determined"].get<bool>()) << name;
  }
  // Header plus one row per node per stage (boundaries twice): 7 + 6 + 7.
  std::ifstream csv(dir + "/out/tracked.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) rows += !line.empty();
  EXPECT_EQ(rows, 1 + 7 + 6 + 7);
}

// A solve IPOPT does not finish (here cut at 2 iterations) exits 1 with
// IPOPT's status, and prints no parameters or tracking error that would
// read as a fit.
TEST(CliTrackLifting, AnUnfinishedSolvePrintsNoFit) {
  const std::string dir = lifting2017_subject_dir("cli_track_unfinished");
  const auto r = run_bodytwin(base_args(dir) + "--motion '" + kMotion +
                              "' --strength fixed --intervals 6,5,6 --max-iterations 2 -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out.find("tracking RMS"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("IPOPT did not report success (max_iterations"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("holds its last iterate, not a fit"), std::string::npos) << r.err;
}

TEST(CliTrackLifting, BadInputIsOneLineAndNonZero) {
  const std::string dir = lifting2017_subject_dir("cli_track_err");
  {
    std::ofstream(dir + "/short.csv") << "0,1,2,3\n0.02,1,2,3\n";
    const auto r = run_bodytwin(base_args(dir) + "--motion '" + dir + "/short.csv' -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("short.csv"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("is missing"), std::string::npos) << r.err;
  }
  {
    const auto r = run_bodytwin(base_args(dir) + "--motion '" + kMotion + "' --phases 2.0,1.0 -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: --phases"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/identified.json"));
}

}  // namespace

// -o naming a file: refused in one line before the model is read or the
// solve starts (it was an internal filesystem error after a 12 s solve), and
// the same for optimize-exo.
TEST(CliTrackLifting, AnOutputThatIsAFileIsRefusedBeforeTheSolve) {
  const std::string dir = bodytwin::testing::scratch_dir("track_out_file");
  const std::string file = dir + "/taken";
  std::ofstream(file) << "x";
  const std::string arm = std::string(BODYTWIN_DATA_DIR) + "/urdf/two_link_arm.urdf";
  for (const std::string& cmd :
       {"track-lifting --model '" + arm + "' --muscles '" + arm + "' --motion '" + kMotion + "'",
        "optimize-exo --model '" + arm + "' --muscles '" + arm + "'"}) {
    const auto r = run_bodytwin(cmd + " -o '" + file + "'");
    EXPECT_EQ(r.exit_code, 1) << cmd;
    EXPECT_EQ(r.err,
              "bodytwin: error: " + file + ": exists and is not a folder; give an output folder (created if missing)\n")
        << cmd;
    EXPECT_EQ(slurp(file), "x");
  }
}
