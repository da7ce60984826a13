// End-to-end `bodytwin run` on a copy of the sample subject (data/sample_subject):
// every output exists and parses, a rerun is a cache hit, an edited input
// reruns exactly the dependent steps, a corrupt input stops with a one-line
// message and leaves earlier outputs intact, and the report's numbers are the
// JSON outputs' numbers.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "apps/pipeline/steps.hpp"
#include "model/urdf.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/pipeline_fixture.hpp"

namespace fs = std::filesystem;
using bodytwin::testing::run_bodytwin;
using bodytwin::testing::slurp;
using nlohmann::json;

namespace {

json run_json(const std::string& subject, const std::string& out, const std::string& extra = "") {
  const auto r = run_bodytwin("run '" + subject + "' -o '" + out + "' --json -q " + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? json::parse(r.out) : json();
}

std::map<std::string, std::string> status_of(const json& summary) {
  std::map<std::string, std::string> m;
  for (const auto& s : summary["steps"]) m[s["name"]] = s["status"];
  return m;
}

/// Steps whose status is `want`.
std::set<std::string> with_status(const json& summary, const std::string& want) {
  std::set<std::string> out;
  for (const auto& [name, st] : status_of(summary))
    if (st == want) out.insert(name);
  return out;
}

/// One run of the sample subject with its exoskeleton step (about 45 s under
/// the sanitizers), shared by the tests that only read its outputs and, last,
/// by the one that reruns it (ctest runs the suite as one process).
class PipelineRunExo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    subj_ = new bodytwin::testing::SubjectCopy(bodytwin::testing::copy_sample_subject("run_exo", true));
    first_ = new json(run_json(subj_->yaml, subj_->out));
  }
  static void TearDownTestSuite() {
    delete subj_;
    delete first_;
  }
  static bodytwin::testing::SubjectCopy* subj_;
  static json* first_;
};
bodytwin::testing::SubjectCopy* PipelineRunExo::subj_ = nullptr;
json* PipelineRunExo::first_ = nullptr;

}  // namespace

TEST_F(PipelineRunExo, EveryOutputExistsAndParses) {
  const auto& subj = *subj_;
  const json& s = *first_;
  ASSERT_TRUE(s.value("success", false));
  for (const auto& step : bodytwin::testing::sample_subject_steps(true)) EXPECT_EQ(status_of(s)[step], "ran") << step;
  const json manifest = json::parse(slurp(subj.out + "/manifest.json"));
  int files = 0;
  for (const auto& [step, entry] : manifest["steps"].items()) {
    ASSERT_EQ(entry["status"], "ok") << step;
    ASSERT_FALSE(entry["outputs"].empty()) << step;
    for (const auto& [name, digest] : entry["outputs"].items()) {
      const std::string path = subj.out + "/" + step + "/" + name;
      ASSERT_TRUE(fs::is_regular_file(path)) << path;
      const std::string text = slurp(path);
      const std::string ext = fs::path(name).extension().string();
      ++files;
      if (ext == ".json")
        EXPECT_TRUE(json::accept(text)) << path;
      else if (ext == ".urdf")
        EXPECT_EQ(bodytwin::load_urdf(path).nv(), 39) << path;
      else if (ext == ".svg")
        EXPECT_NE(text.find("</svg>"), std::string::npos) << path;
      else if (ext == ".html")
        EXPECT_NE(text.find("</html>"), std::string::npos) << path;
      else if (ext == ".csv")
        EXPECT_GT(std::count(text.begin(), text.end(), '\n'), 1) << path;
      else
        ADD_FAILURE() << "unexpected output type " << path;
    }
  }
  EXPECT_GE(files, 5);
  const auto model = bodytwin::load_urdf(subj.out + "/export/model.urdf");
  EXPECT_EQ(model.nv(), 39);
}

TEST(PipelineRun, ChangingOneInputRerunsExactlyTheDependentSteps) {
  const auto subj = bodytwin::testing::copy_sample_subject("run_dependents");
  run_json(subj.yaml, subj.out);
  for (const auto& change : bodytwin::testing::sample_subject_changes()) {
    change.apply(subj);
    const json s = run_json(subj.yaml, subj.out);
    EXPECT_EQ(with_status(s, "ran"), change.reruns) << change.what << ": " << s.dump();
  }
}

TEST(PipelineRun, CorruptInputStopsWithAClearMessageAndKeepsEarlierOutputs) {
  for (const auto& corrupt : bodytwin::testing::sample_subject_corruptions()) {
    const auto subj = bodytwin::testing::copy_sample_subject("run_corrupt");
    run_json(subj.yaml, subj.out);
    std::map<std::string, std::string> before;
    for (const auto& e : fs::recursive_directory_iterator(subj.out))
      if (e.is_regular_file() && e.path().filename() != "manifest.json" && e.path().filename() != "run.json")
        before[e.path().string()] = slurp(e.path().string());
    corrupt.apply(subj);
    const auto r = run_bodytwin("run '" + subj.yaml + "' -o '" + subj.out + "' -q");
    EXPECT_EQ(r.exit_code, 1) << corrupt.what;
    EXPECT_EQ(r.err_lines(), 1) << corrupt.what << ": " << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: "), std::string::npos) << r.err;
    for (const auto& needle : corrupt.message_names)
      EXPECT_NE(r.err.find(needle), std::string::npos) << corrupt.what << ": " << r.err;
    for (const auto& [path, text] : before) EXPECT_EQ(slurp(path), text) << corrupt.what << ": " << path << " changed";
  }
}

TEST_F(PipelineRunExo, ReportNumbersEqualTheJsonOutputs) {
  const auto& subj = *subj_;
  const std::string html = slurp(subj.out + "/report/report.html");
  // A cell may show the value in another unit (m as mm): data-scale says by how much.
  const std::regex cell(
      "(?:data-scale=\"([^\"]+)\" )?data-src=\"([^\"#]+)#([^\"]+)\" data-value=\"([^\"]+)\">([^<]+)<");
  std::map<std::string, json> files;
  int checked = 0;
  std::set<std::string> sources;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), cell); it != std::sregex_iterator(); ++it) {
    const std::string file = (*it)[2], pointer = (*it)[3], shown = (*it)[5];
    const double scale = (*it)[1].matched ? std::stod((*it)[1]) : 1.0;
    if (!files.count(file)) files[file] = json::parse(slurp(subj.out + "/" + file));
    const double value = files[file].at(json::json_pointer(pointer)).get<double>(), truth = value * scale;
    EXPECT_EQ(std::stod((*it)[4]), value) << file << "#" << pointer;
    // The shown text is the value rounded to the shown decimals.
    const auto dot = shown.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(shown.size() - dot - 1);
    EXPECT_LE(std::abs(std::stod(shown) - truth), 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9))
        << file << "#" << pointer;
    sources.insert(file);
    ++checked;
  }
  EXPECT_GE(checked, 16 * 7);  // the segment table at least
  for (const auto& f : bodytwin::testing::sample_subject_report_sources(true)) EXPECT_TRUE(sources.count(f)) << f;
  // The sample's scan and dynamometer session are other people's: the
  // subject file's provenance notes stand beside those results.
  const auto mri = html.find("<p class=\"bad\">Data: DEMONSTRATION ONLY: another person");
  const auto dyn = html.find("<p class=\"bad\">Data: DEMONSTRATION ONLY: c3d.org sample 35");
  EXPECT_NE(mri, std::string::npos);
  EXPECT_NE(dyn, std::string::npos);
  EXPECT_LT(html.rfind("id=\"mri\"", mri), mri);
  EXPECT_LT(html.rfind("id=\"identification\"", dyn), dyn);
}

// Last of the suite: it reruns the shared folder (the same outputs: cached, then forced).
TEST_F(PipelineRunExo, SecondRunIsACacheHitAndForceRedoesAll) {
  const auto& subj = *subj_;
  const json& s1 = *first_;
  const std::string report = slurp(subj.out + "/report/report.html");
  const json s2 = run_json(subj.yaml, subj.out);
  EXPECT_TRUE(with_status(s2, "ran").empty()) << s2.dump();
  EXPECT_EQ(with_status(s2, "cached"), with_status(s1, "ran"));
  EXPECT_EQ(slurp(subj.out + "/report/report.html"), report);
  const json s3 = run_json(subj.yaml, subj.out, "--force");
  EXPECT_EQ(with_status(s3, "ran"), with_status(s1, "ran"));
}

// The scaling step is `bodytwin scale`'s code path: the same static trial,
// landmarks and functional centre give the same model and marker placement.
TEST(PipelineRun, ScalingIsTheSameAsBodytwinScale) {
  const auto subj = bodytwin::testing::copy_sample_subject("run_vs_scale");
  run_json(subj.yaml, subj.out);
  const auto r = run_bodytwin("scale '" + subj.yaml + "' -o '" + subj.out + "/by_scale'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string a = subj.out + "/scaling/", b = subj.out + "/by_scale/";
  EXPECT_EQ(slurp(a + "markers.csv"), slurp(b + "markers.csv"));
  EXPECT_EQ(slurp(a + "model.svg"), slurp(b + "model.svg"));
  // The URDF differs only in the robot's name (the pipeline leaves identity to the report).
  std::string urdf = slurp(b + "model.urdf");
  const std::string named = "name=\"bodytwin_sample01\"";
  ASSERT_NE(urdf.find(named), std::string::npos);
  urdf.replace(urdf.find(named), named.size(), "name=\"bodytwin_fullbody\"");
  EXPECT_EQ(slurp(a + "model.urdf"), urdf);
  const json ja = json::parse(slurp(a + "scaling.json")), jb = json::parse(slurp(b + "scaling.json"));
  EXPECT_EQ(ja["lengths"], jb["lengths"]);
  ASSERT_EQ(ja["joint_centres"].size(), jb["joint_centres"].size());
  for (size_t i = 0; i < ja["joint_centres"].size(); ++i)
    EXPECT_EQ(ja["joint_centres"][i]["lab_m"], jb["joint_centres"][i]["lab_m"]) << i;
  // The left hip came from the functional trial, as reported by the joint-centre step.
  const json jc = json::parse(slurp(subj.out + "/joint_centres/joint_centres.json"));
  ASSERT_EQ(jc["trials"].size(), 1u);
  EXPECT_EQ(jc["trials"][0]["joint"], "hip_l");
  bool hip = false;
  for (const auto& c : ja["joint_centres"])
    if (c["joint"] == "hip_l") {
      hip = true;
      EXPECT_EQ(c["lab_m"], jc["trials"][0]["centre_lab_m"]);
      // The report's distance column: functional centre to the Harrington estimate it replaced.
      ASSERT_TRUE(c.contains("distance_from_regression_m")) << c;
      const Eigen::Vector3d lab(c["lab_m"][0], c["lab_m"][1], c["lab_m"][2]),
          reg(c["regression_lab_m"][0], c["regression_lab_m"][1], c["regression_lab_m"][2]);
      EXPECT_DOUBLE_EQ(c["distance_from_regression_m"].get<double>(), (lab - reg).norm());
      EXPECT_GT((lab - reg).norm(), 0.0);
      EXPECT_LT((lab - reg).norm(), 0.05);
      EXPECT_NE(c["source"].get<std::string>().find("functional score from ../functional/FunctionalLHip.c3d"),
                std::string::npos)
          << c["source"];
    }
  EXPECT_TRUE(hip);
  EXPECT_EQ(jc["trials"][0]["residual_m"].size(), jc["trials"][0]["frames"].get<size_t>());
  EXPECT_GT(jc["trials"][0]["rms_residual_m"].get<double>(), 0.0);
  EXPECT_LT(jc["trials"][0]["rms_residual_m"].get<double>(), 0.02);
}

TEST(PipelineRun, ReportShowsResidualAndTorquePlotsInline) {
  const auto subj = bodytwin::testing::copy_sample_subject("run_plots");
  run_json(subj.yaml, subj.out);
  const std::string html = slurp(subj.out + "/report/report.html");
  for (const char* fig : {"joint_centres/residuals_0_hip_l.svg", "muscles/torque_knee_flexion_r.svg",
                          "muscles/curves_knee_flexion_r.extensor.svg", "scaling/model.svg"}) {
    const auto at = html.find(std::string("<figure data-src=\"") + fig + "\"><svg");
    EXPECT_NE(at, std::string::npos) << fig;
    // Inline, not linked: the figure holds the step's SVG itself.
    std::string svg = slurp(subj.out + "/" + fig);
    if (svg.rfind("<?xml", 0) == 0) svg.erase(0, svg.find("<svg"));
    if (at != std::string::npos) {
      EXPECT_EQ(html.compare(at + std::string("<figure data-src=\"").size() + std::strlen(fig) + 2, svg.size(), svg), 0)
          << fig;
    }
  }
  EXPECT_EQ(html.find("<?xml"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_NE(html.find("id=\"joint-centres\""), std::string::npos);
  EXPECT_NE(html.find("id=\"muscles\""), std::string::npos);
  // The functional hip's distance from the regression estimate, from the scaling's JSON.
  EXPECT_NE(html.find("data-src=\"scaling/scaling.json#/joint_centres/"), std::string::npos);
  EXPECT_NE(html.find("/distance_from_regression_m\""), std::string::npos);
}

TEST(PipelineRun, HelpAndUsageErrors) {
  const auto h = run_bodytwin("run --help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("Example"), std::string::npos);
  const auto r = run_bodytwin("run '" + std::string(BODYTWIN_DATA_DIR) + "/sample_subject/subject.yaml'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("--output-dir"), std::string::npos) << r.err;
}

namespace {

TEST(PipelineRun, HelpListsEveryStepInOrderWithWhatTurnsItOn) {
  const auto h = run_bodytwin("run --help");
  ASSERT_EQ(h.exit_code, 0) << h.err;
  const std::size_t begin = h.out.find("Steps: ");
  ASSERT_NE(begin, std::string::npos) << h.out;
  const std::string steps = h.out.substr(begin, h.out.find('.', begin) - begin);
  std::size_t at = 0;
  for (const auto& step : bodytwin::pipeline::standard_steps()) {
    // A step the subject file turns on says which key does; the others run always.
    EXPECT_EQ(step.wanted_key.empty(), !step.wanted) << step.name;
    const std::string label = step.wanted_key.empty() ? step.name : step.name + " (with " + step.wanted_key + ")";
    const std::size_t found = steps.find(label, at);
    EXPECT_NE(found, std::string::npos) << label << " missing or out of order in:\n" << steps;
    if (found != std::string::npos) at = found + label.size();
  }
  EXPECT_NE(steps.find("exoskeleton (with exoskeleton)"), std::string::npos) << steps;
}

}  // namespace
