// Black-box tests of `bodytwin joint-centre`: the real BTKData functional hip
// trial (C3D), synthetic TRC and CSV trials with known truth, --static, -o
// outputs and one-line errors.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "calib/joint_motion_sim.hpp"
#include "calib/recording.hpp"
#include "tests/support/cli_run.hpp"

namespace bc = bodytwin::calib;
using bodytwin::testing::run_bodytwin;
using bodytwin::testing::scratch_dir;

namespace {

const std::string kHip = std::string(BODYTWIN_DATA_DIR) + "/functional/FunctionalLHip.c3d";
const std::string kPelvis = "--parent LASI,RASI,LPSI,RPSI";
const std::string kThigh = "--child LF01,LF02,LF03,LF04,LF05";

// The lines of stderr that report an error (progress lines come before them).
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> out;
  std::istringstream s(err);
  for (std::string l; std::getline(s, l);)
    if (l.rfind("bodytwin: error: ", 0) == 0) out.push_back(l);
  return out;
}

Eigen::Vector3d vec(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// A synthetic trial written as a recording file (.trc or .csv); returns the
// truth: the mean lab centre in mm.
Eigen::Vector3d write_synthetic(const std::string& path, const bc::JointMotionOptions& o, bool static_pose = false) {
  const bc::SimulatedJointTrial s = bc::simulate_joint_trial(o);
  bc::Recording rec;
  rec.point_rate = 100;
  std::vector<std::string> names = s.parent_geometry.marker_names;
  names.insert(names.end(), s.child_geometry.marker_names.begin(), s.child_geometry.marker_names.end());
  const Eigen::Index n = static_pose ? 10 : o.frames;
  rec.allocate_markers(names, n, false);
  for (int k = 0; k < 4; ++k)
    for (Eigen::Index i = 0; i < n; ++i) {
      rec.markers[k].position.col(i) =
          (static_pose ? Eigen::Vector3d(s.parent_geometry.local.col(k) + s.parent_geometry.origin_lab)
                       : Eigen::Vector3d(s.parent_markers[k].row(i).transpose()))
              .cast<float>();
      rec.markers[4 + k].position.col(i) =
          (static_pose ? Eigen::Vector3d(s.child_geometry.local.col(k) + s.child_geometry.origin_lab)
                       : Eigen::Vector3d(s.child_markers[k].row(i).transpose()))
              .cast<float>();
    }
  bc::write_recording(rec, path);
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& c : s.centre_lab) m += c;
  return m / static_cast<double>(s.centre_lab.size()) * 1e3;
}

}  // namespace

TEST(JointCentreCli, RealHipTrialGivesJsonWithEveryKey) {
  const auto r = run_bodytwin("joint-centre --trial '" + kHip + "' " + kPelvis + " " + kThigh + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"centre_parent_mm", "centre_child_mm", "centre_lab_mm", "rms_residual_mm",
                          "range_of_motion_deg", "ci95_mm", "conditioning", "frames", "refinement", "warnings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "score");
  EXPECT_EQ(j["frames"]["total"], 1577);
  EXPECT_EQ(j["frames"]["used"], 1577);
  EXPECT_FALSE(j.contains("axis_parent"));
  // Both segment frames are lab-aligned at the reference (the first frame), so
  // centre + frame origin is the centre's lab position in that frame, from
  // either segment; the two must agree to within the joint residual.
  const Eigen::Vector3d lab_from_parent = vec(j["centre_parent_mm"]) + vec(j["segment_frames"]["parent_origin_lab_mm"]);
  const Eigen::Vector3d lab_from_child = vec(j["centre_child_mm"]) + vec(j["segment_frames"]["child_origin_lab_mm"]);
  EXPECT_LT((lab_from_parent - lab_from_child).norm(), 10.0);
  EXPECT_GT(j["rms_residual_mm"].get<double>(), 1.0);
  EXPECT_LT(j["rms_residual_mm"].get<double>(), 10.0);
  EXPECT_GT(j["ci95_mm"]["radius"].get<double>(), 0.1);
  EXPECT_GT(j["range_of_motion_deg"]["y"].get<double>(), 40.0);
  // Progress goes to stderr, the result alone to stdout.
  EXPECT_NE(r.err.find("reading"), std::string::npos);
}

TEST(JointCentreCli, TextSummaryAndOutputDirectory) {
  const std::string dir = scratch_dir("jc_out");
  const auto r = run_bodytwin("joint-centre --trial '" + kHip + "' " + kPelvis + " " + kThigh +
                              " --method sphere --bootstrap 50 -o '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("joint centre by sphere"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("RMS residual"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(bodytwin::testing::slurp(dir + "/joint_centre.json"));
  EXPECT_EQ(j["method"], "sphere");
  EXPECT_EQ(j["ci95_mm"]["samples"], 50);
  const std::string svg = bodytwin::testing::slurp(dir + "/joint_centre_residuals.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("joint model residual"), std::string::npos);
}

TEST(JointCentreCli, TheEarlierSpellingJointCenterStillRunsTheCommand) {
  const auto centre = run_bodytwin("joint-centre --trial '" + kHip + "' " + kPelvis + " " + kThigh + " --json");
  const auto center = run_bodytwin("joint-center --trial '" + kHip + "' " + kPelvis + " " + kThigh + " --json");
  ASSERT_EQ(center.exit_code, 0) << center.err;
  EXPECT_EQ(center.out, centre.out);
}

TEST(JointCentreCli, TrcAndCsvTrialsRecoverTheSimulatedCentre) {
  const std::string dir = scratch_dir("jc_formats");
  bc::JointMotionOptions o;
  o.frames = 600;
  for (const std::string ext : {".trc", ".csv"}) {
    const Eigen::Vector3d truth = write_synthetic(dir + "/star" + ext, o);
    const auto r = run_bodytwin("joint-centre --trial '" + dir + "/star" + ext +
                                "' --parent LASI,RASI,LPSI,RPSI --child LF01,LF02,LF03,LF04 --json --bootstrap 20");
    ASSERT_EQ(r.exit_code, 0) << ext << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_LT((vec(j["centre_lab_mm"]) - truth).norm(), 1.5) << ext;
  }
}

TEST(JointCentreCli, StaticTrialDefinesTheSegmentFrames) {
  const std::string dir = scratch_dir("jc_static");
  bc::JointMotionOptions o;
  o.frames = 600;
  write_synthetic(dir + "/star.trc", o);
  write_synthetic(dir + "/static.trc", o, true);
  const auto r = run_bodytwin("joint-centre --trial '" + dir + "/star.trc' --static '" + dir +
                              "/static.trc' --parent LASI,RASI,LPSI,RPSI --child LF01,LF02,LF03,LF04 --json "
                              "--bootstrap 20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const bc::SimulatedJointTrial s = bc::simulate_joint_trial(o);
  EXPECT_LT((vec(j["centre_parent_mm"]) - s.centre_parent * 1e3).norm(), 1.5);
  EXPECT_LT((vec(j["centre_child_mm"]) - s.centre_child * 1e3).norm(), 2.0);
}

TEST(JointCentreCli, SaraReportsTheAxis) {
  const std::string dir = scratch_dir("jc_sara");
  bc::JointMotionOptions o;
  o.hinge = true;
  o.amplitude = 60 * 3.14159265358979323846 / 180;
  o.rays = 4;
  o.frames = 600;
  o.parent_rotation = 0;  // the first frame's parent axes are then the neutral ones the truth is given in
  write_synthetic(dir + "/knee.csv", o);
  const auto r = run_bodytwin("joint-centre --trial '" + dir +
                              "/knee.csv' --parent LASI,RASI,LPSI,RPSI --child LF01,LF02,LF03,LF04 --method sara "
                              "--json --bootstrap 20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"axis_parent", "axis_child", "axis_point_lab_mm", "ci95_axis_deg"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(std::abs(vec(j["axis_parent"]).dot(o.hinge_axis.normalized())),
            std::cos(1.0 * 3.14159265358979323846 / 180));
  // The same hinge trial with a centre method is refused, pointing to SARA.
  const auto bad = run_bodytwin("joint-centre --trial '" + dir +
                                "/knee.csv' --parent LASI,RASI,LPSI,RPSI --child LF01,LF02,LF03,LF04");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(error_lines(bad.err).size(), 1u) << bad.err;
  EXPECT_NE(bad.err.find("--method sara"), std::string::npos) << bad.err;
}

TEST(JointCentreCli, ErrorsAreOneLineAndNameTheProblem) {
  auto r = run_bodytwin("joint-centre --trial '" + kHip + "' " + kPelvis + " --child LF01,LF02,LF09");
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(error_lines(r.err).size(), 1u) << r.err;
  EXPECT_NE(error_lines(r.err)[0].find("marker 'LF09' is not in"), std::string::npos) << r.err;
  r = run_bodytwin("joint-centre --trial '" + kHip + "' " + kPelvis + " --child LF01,LF02");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("at least 3 markers"), std::string::npos) << r.err;
  r = run_bodytwin("joint-centre --trial '" + kHip + "' " + kPelvis + " " + kThigh + " --method pivot");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--method: 'pivot'"), std::string::npos) << r.err;
  r = run_bodytwin("joint-centre --trial /nonexistent.c3d " + kPelvis + " " + kThigh);
  EXPECT_NE(r.exit_code, 0);
  r = run_bodytwin("joint-centre --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Example"), std::string::npos);
}
