// `bodytwin batch` on three copies of the sample subject: locally with two
// processes and through a local single-node Slurm (scripts/slurm-local) the
// results are identical file by file; a failing subject is reported in the
// summary; bad cohort lists give one-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "tests/support/cli_run.hpp"
#include "tests/support/pipeline_fixture.hpp"

namespace fs = std::filesystem;
using bodytwin::testing::run_bodytwin;
using bodytwin::testing::slurp;
using nlohmann::json;

namespace {

struct Cohort {
  std::string dir, csv;
  std::vector<std::string> ids = {"copy1", "copy2", "copy3"};
};

Cohort make_cohort(const std::string& name) {
  Cohort c;
  c.dir = bodytwin::testing::scratch_dir(name);
  std::ofstream csv(c.dir + "/cohort.csv");
  csv << "# three copies of data/sample_subject\nid,subject\n";
  for (const auto& id : c.ids) {
    bodytwin::testing::copy_sample_subject_to(c.dir + "/" + id);
    // Without the exoskeleton study: its outputs hold the solvers' wall
    // times (never identical between runs) and it would cost 12 IPOPT solves.
    bodytwin::testing::remove_yaml_section(c.dir + "/" + id + "/subject.yaml", "exoskeleton");
    csv << id << "," << id << "/subject.yaml\n";
  }
  c.csv = c.dir + "/cohort.csv";
  return c;
}

/// Every result file of one subject's output folder (not the run logs, which
/// hold timings and paths), relative name -> content.
std::map<std::string, std::string> results(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).generic_string();
    if (e.is_regular_file() && name != "manifest.json" && name != "run.json") out[name] = slurp(e.path().string());
  }
  return out;
}

void expect_identical(const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b,
                      const std::string& what) {
  ASSERT_FALSE(a.empty()) << what;
  ASSERT_EQ(a.size(), b.size()) << what;
  for (const auto& [name, text] : a) {
    ASSERT_TRUE(b.count(name)) << what << ": " << name << " missing";
    EXPECT_TRUE(b.at(name) == text) << what << ": " << name << " differs";
  }
}

/// Starts the local Slurm if needed; "" when it runs, else why it cannot.
std::string ensure_local_slurm(std::string* conf) {
  const char* env = std::getenv("SLURM_CONF");
  *conf = env && *env ? env : "/tmp/bodytwin-slurm/slurm.conf";
  const std::string script = std::string(BODYTWIN_DATA_DIR) + "/../scripts/slurm-local";
  const std::string log = std::string(BODYTWIN_TEST_TMP) + "/slurm-local.log";
  const int rc = std::system(("timeout 120 '" + script + "' >'" + log + "' 2>&1").c_str());
  const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  if (code == 0) return "";
  if (code == 77) return "skip: " + slurp(log);
  return "error: scripts/slurm-local failed (exit " + std::to_string(code) + "): " + slurp(log);
}

}  // namespace

TEST(Batch, LocalRunOfThreeCopiesGivesIdenticalResultsAndASummary) {
  const Cohort c = make_cohort("batch_local");
  const auto r = run_bodytwin("batch '" + c.csv + "' -o '" + c.dir + "/out' -j 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 of 3 subjects ok"), std::string::npos) << r.out;
  for (const auto& id : c.ids) EXPECT_NE(r.out.find(id), std::string::npos) << r.out;
  const auto first = results(c.dir + "/out/copy1");
  for (const auto& id : c.ids) expect_identical(first, results(c.dir + "/out/" + id), id);
  const json sum = json::parse(slurp(c.dir + "/out/batch.json"));
  ASSERT_EQ(sum["subjects"].size(), 3u);
  for (const auto& s : sum["subjects"]) {
    EXPECT_TRUE(s["success"].get<bool>()) << s.dump();
    EXPECT_EQ(s["steps_ran"].get<int>(), static_cast<int>(bodytwin::testing::sample_subject_steps().size()));
    EXPECT_EQ(s["total_mass_kg"], sum["subjects"][0]["total_mass_kg"]);
    EXPECT_GT(s["total_mass_kg"].get<double>(), 40.0);
  }
  // A second batch is all cache hits.
  const auto again = run_bodytwin("batch '" + c.csv + "' -o '" + c.dir + "/out' -j 2");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const json summary = json::parse(slurp(c.dir + "/out/batch.json"));  // named: see steps.cpp's export step
  for (const auto& s : summary["subjects"]) EXPECT_EQ(s["steps_ran"], 0);
}

TEST(Batch, AFailingSubjectIsReportedAndTheOthersFinish) {
  const Cohort c = make_cohort("batch_fail");
  bodytwin::testing::edit_file(c.dir + "/copy2/subject.yaml", "mass_kg: 60.0", "mass_kg: heavy");
  const auto r = run_bodytwin("batch '" + c.csv + "' -o '" + c.dir + "/out' -j 3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("1 of 3 subjects failed"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mass_kg"), std::string::npos) << r.out;
  const json sum = json::parse(slurp(c.dir + "/out/batch.json"));
  EXPECT_TRUE(sum["subjects"][0]["success"].get<bool>());
  EXPECT_FALSE(sum["subjects"][1]["success"].get<bool>());
  EXPECT_TRUE(sum["subjects"][2]["success"].get<bool>());
}

TEST(Batch, BadCohortListsGiveOneLineErrors) {
  const std::string dir = bodytwin::testing::scratch_dir("batch_csv");
  bodytwin::testing::copy_sample_subject_to(dir + "/s");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"id,file\na,s/subject.yaml\n", "needs a 'subject' column"},
      {"id,subject\na,s/subject.yaml\na,s/subject.yaml\n", "line 3: id 'a' appears twice"},
      {"id,subject\na,nowhere.yaml\n", "line 2: subject file"},
      {"id,subject\n", "no subjects"},
      {"id,subject\n../x,s/subject.yaml\n", "cannot name a folder"},
      {"id,subject\nbatch.csv,s/subject.yaml\n", "id 'batch.csv' cannot name a folder"},  // the summary's name
  };
  for (const auto& [csv, needle] : cases) {
    std::ofstream(dir + "/c.csv") << csv;
    const auto r = run_bodytwin("batch '" + dir + "/c.csv' -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1) << csv;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << csv << " -> " << r.err;
  }
  const auto h = run_bodytwin("batch --help");
  EXPECT_NE(h.out.find("Example"), std::string::npos);
}

TEST(Batch, SlurmArrayJobGivesTheSameResultsAsTheLocalRun) {
  std::string conf;
  const std::string why = ensure_local_slurm(&conf);
  if (why.rfind("skip: ", 0) == 0) GTEST_SKIP() << "slurmctld cannot run in this environment: " << why.substr(6);
  ASSERT_EQ(why, "");
  const Cohort c = make_cohort("batch_slurm");
  const auto local = run_bodytwin("batch '" + c.csv + "' -o '" + c.dir + "/local' -j 2");
  ASSERT_EQ(local.exit_code, 0) << local.err;
  // Bounded: sbatch --wait returns when the array ends; timeout guards a stuck queue.
  const std::string cmd = "SLURM_CONF='" + conf + "' timeout -k 10 600 '" + std::string(BODYTWIN_EXE) + "' batch '" +
                          c.csv + "' -o '" + c.dir + "/slurm' --slurm --wait >'" + c.dir + "/slurm.out' 2>'" + c.dir +
                          "/slurm.err'";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(c.dir + "/slurm.err") << slurp(c.dir + "/slurm.out");
  EXPECT_NE(slurp(c.dir + "/slurm.out").find("3 of 3 subjects ok"), std::string::npos);
  const std::string job = slurp(c.dir + "/slurm/slurm/job.sh");
  EXPECT_NE(job.find("#SBATCH --array=0-2"), std::string::npos) << job;
  EXPECT_NE(job.find("#SBATCH --mem="), std::string::npos) << job;
  const auto reference = results(c.dir + "/local/copy1");
  for (const auto& id : c.ids) {
    expect_identical(reference, results(c.dir + "/local/" + id), "local " + id);
    expect_identical(reference, results(c.dir + "/slurm/" + id), "slurm " + id);
  }
}
