// Black-box tests of `bodytwin identify-muscles --inverse-dynamics`: the
// documented CSV built from the real lifting2017 stoop lifts
// (data/lifting2017/PROVENANCE.md: column 6 = right hip, extension positive,
// so read with --angle-sign -1 --torque-sign -1; column 7 = right knee;
// column 12 = lumbar, flexion positive).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../support/cli_run.hpp"
#include "identify/inverse_dynamics_fit.hpp"
#include "model/muscle_set.hpp"

namespace bodytwin {
namespace {

using testing::run_bodytwin;
using testing::scratch_dir;
using testing::slurp;

const std::string kData = BODYTWIN_DATA_DIR;
const std::string kSubject = kData + "/sample_subject/subject.yaml";
constexpr int kHip = 6, kKnee = 7, kLumbar = 12;

/// Writes column `col` of trial `name` as the documented CSV for DoF `dof`
/// (as stored, no sign change); `edit(row, cells)` may change a row's text cells.
std::string write_csv(const std::string& dir, const std::string& name, const std::string& dof, int col,
                      const std::function<void(long, std::vector<std::string>&)>& edit = {}, long rows = -1) {
  const identify::MotionTrial t = identify::read_lifting2017_trial(kData + "/lifting2017/id", name);
  const std::string path = dir + "/" + name + "_" + dof + ".csv";
  std::ofstream f(path);
  f << "time,q_" << dof << ",qdot_" << dof << ",tau_" << dof << ",tau_lumbar\n";
  const long n = rows < 0 ? static_cast<long>(t.time.size()) : rows;
  for (long k = 0; k < n; ++k) {
    std::vector<std::string> c;
    for (double v : {t.time[k], t.q(k, col), t.qdot(k, col), t.tau(k, col), t.tau(k, 12)}) {
      std::ostringstream s;
      s.precision(17);
      s << v;
      c.push_back(s.str());
    }
    if (edit) edit(k, c);
    f << c[0] << "," << c[1] << "," << c[2] << "," << c[3] << "," << c[4] << "\n";
  }
  return path;
}

std::string motion_args(const std::string& joint, const std::string& files, const std::string& out) {
  return "identify-muscles --subject '" + kSubject + "' --joint " + joint + " --side right --inverse-dynamics " +
         files + " -o '" + out + "'";
}

/// The largest activation the pair `dof` of the written muscle set needs over
/// the three stoops' column `col` (sign: the column's direction vs flexion-
/// positive q), recomputed independently of the fit's bookkeeping.
double worst_activation(const std::string& muscles_json, const std::string& dof, int col, int sign) {
  const MuscleSet set = load_muscle_set(muscles_json);
  const std::array<TorqueMuscle, 2> pair = {set.muscles[set.index(dof + ".extensor")],
                                            set.muscles[set.index(dof + ".flexor")]};
  double worst = -1;
  for (const char* n : {"stoop1", "stoop2", "stoop3"}) {
    const auto t = identify::read_lifting2017_trial(kData + "/lifting2017/id", n);
    for (Eigen::Index k = 0; k < t.q.rows(); ++k)
      worst = std::max(
          worst, identify::required_activation(pair, sign * t.q(k, col), sign * t.qdot(k, col), sign * t.tau(k, col)));
  }
  return worst;
}

TEST(IdentifyMotionCli, StoopLiftsGiveActivationsWithinBoundsAndStandardErrors) {
  const std::string dir = scratch_dir("identify_motion");
  std::string files;
  for (const char* n : {"stoop1", "stoop2", "stoop3"}) files += " '" + write_csv(dir, n, "hip_flexion_r", kHip) + "'";
  const auto r = run_bodytwin(motion_args("hip", files, dir + "/out") + " --angle-sign -1 --torque-sign -1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::cout << r.out;
  const auto j = nlohmann::json::parse(slurp(dir + "/out/muscles.json"));
  const auto& id = j["identification"];
  EXPECT_EQ(id["method"], "inverse_dynamics");
  EXPECT_EQ(id["samples"].get<long>(), 181 + 196 + 200);
  EXPECT_EQ(id["unreachable_samples"].get<long>(), 0);
  EXPECT_LE(id["max_activation"].get<double>(), 1.0 + 1e-9);
  EXPECT_GE(id["min_activation"].get<double>(), -1e-6);
  EXPECT_GE(id["binding_samples"].get<long>(), 1);
  EXPECT_NE(id["data_source"].get<std::string>().find("stoop3_hip_flexion_r.csv"), std::string::npos);

  // Every fitted value has its posterior SE (data + prior) and names the
  // identifiability test that decided its source: a value the data leave
  // undetermined may still move (with the parameters it trades off with), so
  // it is labelled by that test, not by where it ended. The hip extensors
  // work at capacity in the lifts, so their τiso is determined by the data.
  int identified = 0;
  for (const auto& m : j["muscles"]) {
    if (!m.contains("identification")) continue;
    ++identified;
    EXPECT_EQ(m["dof"], "hip_flexion_r");
    for (const auto& [key, v] : m["identification"]["values"].items()) {
      if (v["source"] == "fixed") continue;
      ASSERT_TRUE(v["se"].is_number()) << m["name"] << "." << key;
      EXPECT_GT(v["se"].get<double>(), 0.0) << m["name"] << "." << key;
      const std::string test = v["identifiability"];
      EXPECT_EQ(test.rfind("rank-deficient: ", 0) == 0, !v["identifiable"].get<bool>()) << test;
      EXPECT_EQ(test.rfind("determined by the data: ", 0) == 0, v["source"] == "fit") << test;
    }
  }
  EXPECT_EQ(identified, 2);
  for (const auto& m : j["muscles"])
    if (m["name"] == "hip_flexion_r.extensor") {
      const auto& tau = m["identification"]["values"]["tau_iso_Nm"];
      EXPECT_TRUE(tau["identifiable"].get<bool>());
      EXPECT_EQ(tau["source"], "fit");
      EXPECT_GT(tau["value"].get<double>(), tau["start"].get<double>());     // the population strength is too small
      EXPECT_LT(tau["se"].get<double>(), 0.3 * tau["start"].get<double>());  // the data narrowed the 30 % prior
    }

  const double worst = worst_activation(dir + "/out/muscles.json", "hip_flexion_r", kHip, -1);
  EXPECT_LE(worst, 1.0 + 1e-6);
  EXPECT_GT(worst, 0.9);  // the smallest strength that suffices: some sample works near capacity
  const std::string svg = slurp(dir + "/out/inverse_dynamics.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("a_max"), std::string::npos);
}

// The trunk: the lumbar pair (no side) from the same lifts, start values and
// priors from the Gymnast set. The lifts need about 200 N·m of lumbar
// extension (PROVENANCE.md) from an extensor of ≈ 690 N·m: no sample is near
// capacity, so motion data (a lower bound on strength) identify nothing and
// the command must say so rather than report fitted values.
TEST(IdentifyMotionCli, LumbarPairFromTheStoopLifts) {
  const std::string dir = scratch_dir("identify_motion_lumbar");
  std::string files;
  for (const char* n : {"stoop1", "stoop2", "stoop3"})
    files += " '" + write_csv(dir, n, "lumbar_flexion", kLumbar) + "'";
  const auto r = run_bodytwin("identify-muscles --subject '" + kSubject + "' --joint lumbar --inverse-dynamics " +
                              files + " -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(dir + "/out/muscles.json"));
  EXPECT_EQ(j["identification"]["samples"].get<long>(), 181 + 196 + 200);
  EXPECT_LE(j["identification"]["max_activation"].get<double>(), 1.0 + 1e-9);
  int identified = 0;
  for (const auto& m : j["muscles"])
    if (m.contains("identification")) {
      ++identified;
      EXPECT_EQ(m["dof"], "lumbar_flexion");
      for (const auto& [key, v] : m["identification"]["values"].items()) {
        EXPECT_FALSE(v["identifiable"].get<bool>()) << m["name"] << "." << key;
        EXPECT_EQ(v["source"], "prior") << m["name"] << "." << key;
        EXPECT_EQ(v["identifiability"].get<std::string>().rfind("rank-deficient: ", 0), 0u) << v["identifiability"];
        EXPECT_TRUE(v["se"].is_number()) << m["name"] << "." << key;  // the prior's, as no datum narrows it
      }
    }
  EXPECT_EQ(identified, 2);
  EXPECT_EQ(j["identification"]["binding_samples"].get<long>(), 0);
  EXPECT_NE(r.err.find("warning: not separately identifiable from the motion data"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("prior (rank-deficient: "), std::string::npos) << r.out;
  const double worst = worst_activation(dir + "/out/muscles.json", "lumbar_flexion", kLumbar, 1);
  EXPECT_LE(worst, 1.0 + 1e-6);
  EXPECT_GT(worst, 0.2);  // the lifts do load the extensor (≈ 200 of ≈ 690 N·m)
}

struct BadCase {
  const char* name;
  std::function<void(long, std::vector<std::string>&)> edit;
  long rows;
  const char* message;
};

TEST(IdentifyMotionCli, BadInputIsAOneLineErrorNamingFileAndColumn) {
  const std::string dir = scratch_dir("identify_motion_bad");
  const std::vector<BadCase> cases = {
      {"nan",
       [](long k, auto& c) {
         if (k == 40) c[3] = "NaN";
       },
       -1, "line 42: column 'tau_knee_flexion_r' is NaN"},
      {"blank",
       [](long k, auto& c) {
         if (k == 7) c[2] = "";
       },
       -1, "line 9: column 'qdot_knee_flexion_r' is not a number"},
      {"few", {}, 12, "12 samples; the fit needs at least 20"},
      {"constant", [](long, auto& c) { c[1] = "0.5"; }, -1, "column 'q_knee_flexion_r' is constant"},
  };
  for (const auto& c : cases) {
    const std::string path = write_csv(dir, "stoop1", "knee_flexion_r", kKnee, c.edit, c.rows);
    const auto r = run_bodytwin(motion_args("knee", "'" + path + "'", dir + "/out"));
    EXPECT_EQ(r.exit_code, 1) << c.name;
    EXPECT_EQ(r.err_lines(), 2) << c.name << ": " << r.err;  // "reading FILE" progress, then the error
    EXPECT_NE(r.err.find("bodytwin: error: " + path + ": "), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
  }
  // A missing column names the columns the DoF needs.
  const std::string path = write_csv(dir, "stoop2", "knee_flexion_r", kKnee);
  const auto r = run_bodytwin("identify-muscles --subject '" + kSubject + "' --joint hip --inverse-dynamics '" + path +
                              "' -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(path + ": no column 'q_hip_flexion_r'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tau_hip_flexion_r [N*m]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(dir + "/out/muscles.json").good());
}

TEST(IdentifyMotionCli, HelpDocumentsTheCsvColumnsAndUnits) {
  const auto r = run_bodytwin("identify-muscles --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--inverse-dynamics"), std::string::npos);
  EXPECT_NE(r.out.find("q_DOF [rad], qdot_DOF [rad/s], tau_DOF [N*m]"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace bodytwin
