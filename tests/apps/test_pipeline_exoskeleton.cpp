// The exoskeleton step of `bodytwin run` on the sample subject: it is
// `bodytwin optimize-exo`'s code path on the exported model, reruns only when
// its settings (or the model) change, shows its design in the report, and
// rejects bad settings with a one-line message naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/cli_run.hpp"
#include "tests/support/pipeline_fixture.hpp"

namespace fs = std::filesystem;
using bodytwin::testing::run_bodytwin;
using bodytwin::testing::slurp;
using nlohmann::json;

namespace {

json run_json(const std::string& subject, const std::string& out) {
  const auto r = run_bodytwin("run '" + subject + "' -o '" + out + "' --json -q");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? json::parse(r.out) : json();
}

std::set<std::string> ran(const json& summary) {
  std::set<std::string> out;
  for (const auto& s : summary["steps"])
    if (s["status"] == "ran") out.insert(s["name"].get<std::string>());
  return out;
}

}  // namespace

TEST(PipelineExoskeleton, IsOptimizeExoOnTheExportedModelAndRerunsOnlyForItsSettings) {
  const auto subj = bodytwin::testing::copy_sample_subject("exo_step", true);
  const auto first = run_bodytwin("run '" + subj.yaml + "' -o '" + subj.out + "' --json -q");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  // -q: no progress (IPOPT's iteration lines included), only warnings.
  EXPECT_EQ(first.err.find("ocp:"), std::string::npos) << first.err;
  const json s1 = json::parse(first.out);
  ASSERT_TRUE(ran(s1).count("exoskeleton")) << s1.dump();
  const json design = json::parse(slurp(subj.out + "/exoskeleton/design.json"));
  EXPECT_TRUE(design.value("converged", false)) << design.dump();
  EXPECT_EQ(design["report"]["exo"]["ipopt_status"], "Solve_Succeeded");
  const double k = design["values"]["back_spring.stiffness"]["value"];
  EXPECT_GE(k, design["values"]["back_spring.stiffness"]["bounds"][0].get<double>());
  EXPECT_LE(k, design["values"]["back_spring.stiffness"]["bounds"][1].get<double>());
  // The optimised spring never costs more muscle effort than no device.
  EXPECT_LE(design["report"]["exo"]["objective_s"].get<double>(),
            design["report"]["no_exo"]["objective_s"].get<double>() * (1 + 1e-6));

  // One code path: optimize-exo on the exported files writes the same design.
  const std::string cli_out = fs::path(subj.out).parent_path().string() + "/cli";
  const auto r = run_bodytwin("optimize-exo --model '" + subj.out + "/export/model.urdf' --muscles '" + subj.out +
                              "/export/model.muscles.json' --intervals 6,5,6 --box-mass 15 -o '" + cli_out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json cli = json::parse(slurp(cli_out + "/design.json"));
  EXPECT_EQ(cli["values"], design["values"]);
  EXPECT_EQ(cli["report"]["no_exo"]["peak_lumbar_extension_Nm"],
            design["report"]["no_exo"]["peak_lumbar_extension_Nm"]);

  // The report shows the design and the lumbar-moment plot.
  const std::string html = slurp(subj.out + "/report/report.html");
  EXPECT_NE(html.find("<section id=\"exoskeleton\">"), std::string::npos);
  EXPECT_NE(html.find("objective: the effort the prediction minimises, the time integral"), std::string::npos);
  EXPECT_NE(html.find("data-src=\"exoskeleton/lumbar_moment.svg\""), std::string::npos);
  EXPECT_NE(html.find("exoskeleton/design.json#/values/back_spring.stiffness/value"), std::string::npos);

  // A lighter box reruns the study and the report only, and lowers the
  // lumbar moment needed without the device.
  bodytwin::testing::edit_file(subj.yaml, "box_mass_kg: 15", "box_mass_kg: 10");
  const json s2 = run_json(subj.yaml, subj.out);
  EXPECT_EQ(ran(s2), (std::set<std::string>{"exoskeleton", "report"})) << s2.dump();
  const json lighter = json::parse(slurp(subj.out + "/exoskeleton/design.json"));
  EXPECT_LT(lighter["report"]["no_exo"]["peak_lumbar_extension_Nm"].get<double>(),
            design["report"]["no_exo"]["peak_lumbar_extension_Nm"].get<double>());
}

TEST(PipelineExoskeleton, BadSettingsNameTheKeyAndKeepEarlierOutputs) {
  const auto subj = bodytwin::testing::copy_sample_subject("exo_bad");
  run_json(subj.yaml, subj.out);
  const std::string urdf = slurp(subj.out + "/export/model.urdf");
  const std::string plain = slurp(subj.yaml);
  struct Case {
    std::string section, key, detail;
  };
  for (const Case& c : std::vector<Case>{
           {"exoskeleton:\n  task: running\n", "exoskeleton.task", "use one of: lifting, walking"},
           {"exoskeleton:\n  task: walking\n  box_mass_kg: 10\n", "exoskeleton.box_mass_kg",
            "only the lifting task reads it"},
           {"exoskeleton:\n  task: lifting\n  speed_m_per_s: 1\n", "exoskeleton.speed_m_per_s",
            "only the walking task reads it"},
           {"exoskeleton:\n  task: walking\n  intervals: [6, 5, 6]\n", "exoskeleton.intervals",
            "walking needs 2 whole numbers"},
           {"exoskeleton:\n  task: walking\n  device: back-spring\n", "exoskeleton.device",
            "use one of: ankle-spring, hip-spring"},
           {"exoskeleton:\n  task: walking\n  speed_m_per_s: 12\n", "exoskeleton.speed_m_per_s",
            "give the walking speed in m/s"},
           {"exoskeleton:\n  task: lifting\n  intervals: [0, 5, 6]\n", "exoskeleton.intervals", "3 whole numbers"},
           {"exoskeleton:\n  task: lifting\n  intervals: [6, x, 6]\n", "exoskeleton.intervals",
            "entry 2 is not a number"},
           {"exoskeleton:\n  task: lifting\n  device: hip-spring\n", "exoskeleton.device", "use one of: back-spring"},
           {"exoskeleton:\n  task: lifting\n  model_detail: spine\n  device: hip-motor\n", "exoskeleton.device",
            "use one of: back-spring"},
           {"exoskeleton:\n  task: lifting\n  model_detail: whole-body\n  attachment: compliant\n",
            "exoskeleton.attachment", "compliant is modelled by the spine lifter only"},
           {"exoskeleton:\n  task: lifting\n  model_detail: full\n", "exoskeleton.model_detail",
            "use one of: spine, whole-body"},
           {"exoskeleton:\n  task: lifting\n  box_mass_kg: -2\n", "exoskeleton.box_mass_kg",
            "-2 kg is outside [0, 100]"},
           {"exoskeleton:\n  task: lifting\n  attachment: soft\n", "exoskeleton.attachment", "rigid, compliant"},
           {"exoskeleton:\n  task: lifting\n  cuff_stiffness_N_per_m: 5000\n", "exoskeleton.cuff_stiffness_N_per_m",
            "need 'attachment: compliant'"},
           {"exoskeleton:\n  task: lifting\n  attachment: compliant\n  cuff_damping_Ns_per_m: 5\n",
            "exoskeleton.cuff_damping_Ns_per_m", "damping has no effect; remove the key"},
           {"exoskeleton:\n  task: lifting\n  attachment: compliant\n  cuff_stiffness_N_per_m: -1\n",
            "exoskeleton.cuff_stiffness_N_per_m", "-1 N/m is outside (0, 1e+06]"},
           {"exoskeleton:\n  task: lifting\n  box_mass: 40\n", "exoskeleton.box_mass",
            "unknown key (use task, device, box_mass_kg"},
           {"exoskeleton:\n  task: lifting\n  max_time_s: 0.2\n", "exoskeleton.max_time_s",
            "'0.2' is outside [1, 86400] s"},
           {"exoskeleton:\n  task: lifting\n  max_time_s: soon\n", "exoskeleton.max_time_s", "'soon' is not a number"},
           {"exoskeleton: yes\n", "exoskeleton", "give a map"}}) {
    std::ofstream(subj.yaml, std::ios::binary) << plain << c.section;
    const auto r = run_bodytwin("run '" + subj.yaml + "' -o '" + subj.out + "' -q");
    EXPECT_EQ(r.exit_code, 1) << c.section;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("step exoskeleton failed"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.detail), std::string::npos) << r.err;
    EXPECT_EQ(slurp(subj.out + "/export/model.urdf"), urdf);
    EXPECT_FALSE(fs::exists(subj.out + "/exoskeleton")) << c.section;
  }
}

// exoskeleton.task: walking runs the walking study (the same call as
// `optimize-exo --task walking`) on the exported model. Its converged solve
// takes minutes under the sanitizers and is tested through optimize-exo
// (CliOptimizeExo.CoarseWalk*, which also renders this step's report section);
// here a 1 s wall-time limit shows the step reaches the walking solver, reports
// IPOPT's status, stops after the failed no-exo solve and keeps no output.
TEST(PipelineExoskeleton, WalkingRunsTheWalkingStudyAndReportsAFailedSolveAsSuch) {
  const auto subj = bodytwin::testing::copy_sample_subject("exo_walk");
  std::ofstream(subj.yaml, std::ios::app) << "exoskeleton:\n  task: walking\n  intervals: [6, 2]\n  max_time_s: 1\n";
  const auto r = run_bodytwin("run '" + subj.yaml + "' -o '" + subj.out + "' -q");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("step exoskeleton failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a walking solve did not converge (without exo: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("IPOPT "), std::string::npos) << r.err;  // the solver's own status
  EXPECT_EQ(r.err.find("Solve_Succeeded"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(subj.out + "/exoskeleton"));  // a failed step leaves nothing half-written
  EXPECT_TRUE(fs::exists(subj.out + "/export/model.urdf"));
}
