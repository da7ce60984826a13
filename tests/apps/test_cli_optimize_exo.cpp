// Black-box tests of `bodytwin optimize-exo`: outputs,
// the solver's real status, and one-line errors for bad input.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/pipeline/report.hpp"
#include "predict/lifting.hpp"
#include "predict/walking.hpp"
#include "tests/support/cli_run.hpp"

using bodytwin::testing::lifting2017_subject_dir;
using bodytwin::testing::run_bodytwin;
using bodytwin::testing::slurp;

namespace {

std::string base_args(const std::string& dir) {
  return "optimize-exo --model '" + dir + "/model.urdf' --muscles '" + dir +
         "/muscles.json' --task lifting --exo back-spring ";
}

nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

TEST(CliOptimizeExo, CoarseLiftWritesTheDesignAndReportsIpoptsStatus) {
  const std::string dir = lifting2017_subject_dir("cli_exo_ok");
  const auto r = run_bodytwin(base_args(dir) + "--intervals 6,5,6 -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"trajectories_no_exo.csv", "trajectories_exo.csv", "solver_no_exo.json", "solver_exo.json", "design.json",
        "lumbar_moment.svg", "interaction.svg", "activations_no_exo.svg", "activations_exo.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  // Each solve's line on stderr carries IPOPT's own return status and count.
  EXPECT_NE(r.err.find("optimal (IPOPT Solve_Succeeded)"), std::string::npos) << r.err;
  const auto design = read_json(dir + "/out/design.json");
  EXPECT_EQ(design["status"], "optimal");
  EXPECT_TRUE(design["converged"].get<bool>());
  for (const char* tag : {"no_exo", "exo"}) {
    const auto solver = read_json(dir + "/out/solver_" + std::string(tag) + ".json");
    EXPECT_EQ(solver["ipopt_status"], "Solve_Succeeded") << tag;
    EXPECT_EQ(design["report"][tag]["iterations"], solver["iterations"]) << tag;
    EXPECT_GT(solver["iterations"].get<int>(), 0) << tag;
  }
  const auto& v = design["values"];
  const double k = v["back_spring.stiffness"]["value"];
  EXPECT_TRUE(v["back_spring.stiffness"]["optimised"].get<bool>());
  EXPECT_GE(k, 0.0);
  EXPECT_LE(k, 400.0);
  EXPECT_LE(design["report"]["exo"]["objective_s"].get<double>(),
            design["report"]["no_exo"]["objective_s"].get<double>() * (1 + 1e-6));
  // One header plus one row per node per stage (boundaries twice): 7 + 6 + 7.
  std::ifstream csv(dir + "/out/trajectories_exo.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) rows += !line.empty();
  EXPECT_EQ(rows, 1 + 7 + 6 + 7);
}

TEST(CliOptimizeExo, CompliantStrapConvergesAndWritesTheStrapLoads) {
  const std::string dir = lifting2017_subject_dir("cli_exo_strap");
  const auto r = run_bodytwin(base_args(dir) + "--attachment compliant --intervals 6,5,6 -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* tag : {"no_exo", "exo"}) {
    const auto solver = read_json(dir + "/out/solver_" + std::string(tag) + ".json");
    EXPECT_EQ(solver["ipopt_status"], "Solve_Succeeded") << tag;
  }
  const auto design = read_json(dir + "/out/design.json");
  EXPECT_TRUE(design["converged"].get<bool>());
  EXPECT_EQ(design["attachment"], "compliant");
  EXPECT_EQ(design["cuff"]["model"], "quasi-static");
  EXPECT_EQ(design["cuff"]["rotational_stiffness_Nm_per_rad"].get<double>(), 240.0);
  // The series stiffness of spring and strap tilt is what the rigid optimum's spring is (≈ 35 N·m/rad on 6/5/6).
  const double k = design["values"]["back_spring.stiffness"]["value"];
  EXPECT_NEAR(design["cuff"]["series_stiffness_Nm_per_rad"].get<double>(), k * 240 / (k + 240), 1e-9 * k);
  const auto& exo = design["report"]["exo"];
  for (const char* key : {"peak_strap_force_N", "peak_strap_moment_Nm"}) {
    const double v = exo[key];
    EXPECT_GT(v, 10.0) << key;
    EXPECT_LT(v, 400.0) << key;
  }
  EXPECT_LE(exo["objective_s"].get<double>(), design["report"]["no_exo"]["objective_s"].get<double>());
  std::ifstream csv(dir + "/out/trajectories_exo.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* c : {"trunk_cuff_fx_N", "trunk_cuff_fz_N", "trunk_cuff_my_Nm", "trunk_cuff_dx_m", "trunk_cuff_dz_m",
                        "trunk_cuff_dtheta_rad"})
    EXPECT_NE(header.find(c), std::string::npos) << c;
  EXPECT_NE(slurp(dir + "/out/interaction.svg").find("Strap load on the trunk"), std::string::npos);
}

TEST(CliOptimizeExo, AnUnconvergedSolveIsReportedAsSuchAndExitsOne) {
  const std::string dir = lifting2017_subject_dir("cli_exo_iter");
  const auto r = run_bodytwin(base_args(dir) + "--intervals 6,5,6 --max-iterations 2 -o '" + dir + "/out'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("IPOPT Maximum_Iterations_Exceeded"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bodytwin: error: optimize-exo: a solve did not converge"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Solve_Succeeded"), std::string::npos) << r.err;
  const auto solver = read_json(dir + "/out/solver_no_exo.json");
  EXPECT_EQ(solver["status"], "max_iterations");
  EXPECT_EQ(solver["iterations"], 2);
  const auto design = read_json(dir + "/out/design.json");
  EXPECT_NE(design["status"], "optimal");
  EXPECT_FALSE(design["converged"].get<bool>());
  // The no-exo solve failed: the study stops there instead of solving with the exo.
  EXPECT_NE(r.err.find("did not converge (without exo: "), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("with the back-spring"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/solver_exo.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/trajectories_exo.csv"));
  EXPECT_NE(design.value("stopped", "").find("not attempted"), std::string::npos) << design.dump();
}

/// "15,12,15": intervals as --intervals takes them.
template <std::size_t N>
std::string comma_list(const std::array<int, N>& v) {
  std::string s;
  for (const int n : v) s += (s.empty() ? "" : ",") + std::to_string(n);
  return s;
}

TEST(CliOptimizeExo, HelpShowsTheDefaultsOfEachTask) {
  const auto r = run_bodytwin("optimize-exo --help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(default: back-spring for lifting, hip-motor with --model-detail whole-body, ankle-spring for "
                       "walking)"),
            std::string::npos)
      << r.out;
  const std::string intervals = "(default: " + comma_list(bodytwin::predict::LiftingOptions{}.intervals) +
                                " for lifting, " + comma_list(bodytwin::predict::WalkingOptions{}.intervals) +
                                " for walking)";
  EXPECT_NE(r.out.find(intervals), std::string::npos) << intervals << " not in\n" << r.out;
  // No single default for the two tasks in CLI11's "=VALUE" form.
  EXPECT_EQ(r.out.find("=back-spring"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("TEXT=15,12,15"), std::string::npos) << r.out;
  // The listed defaults are the ones used: without --exo each task passes its
  // device check (walking needs ankle-spring, lifting back-spring) and stops
  // at a bad value of its own, before any solve.
  const std::string dir = lifting2017_subject_dir("cli_exo_defaults");
  const std::string subject =
      "optimize-exo --model '" + dir + "/model.urdf' --muscles '" + dir + "/muscles.json' -o '" + dir + "/out' ";
  const auto walk = run_bodytwin(subject + "--task walking --speed 9");
  EXPECT_EQ(walk.exit_code, 1);
  EXPECT_NE(walk.err.find("bodytwin: error: --speed: "), std::string::npos) << walk.err;
  const auto lift = run_bodytwin(subject + "--task lifting --box-mass 150");
  EXPECT_EQ(lift.exit_code, 1);
  EXPECT_NE(lift.err.find("bodytwin: error: --box-mass: "), std::string::npos) << lift.err;
}

TEST(CliOptimizeExo, BadInputIsOneLineAndNonZero) {
  const std::string dir = lifting2017_subject_dir("cli_exo_err");
  {
    const auto r = run_bodytwin("optimize-exo --model '" + dir + "/model.urdf' --muscles '" + dir +
                                "/missing.json' -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("--muscles"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  }
  {
    const auto r = run_bodytwin(base_args(dir) + "--box-mass -3 -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: --box-mass"), std::string::npos) << r.err;
  }
  // The lifting options' own checks (predict::LiftingOptions::validate, lifting_intervals), named by flag.
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--intervals 4,0,4", "--intervals: entry 2 is 0; give 3 whole numbers from 1 to 1000"},
           {"--intervals 4,5", "--intervals: got 2 numbers; give 3 whole numbers"},
           {"--box-mass 150", "--box-mass: 150 kg is outside [0, 100]"},
           {"--attachment soft", "--attachment: 'soft' is not available; use rigid or compliant"},
           {"--cuff-stiffness 5000", "--cuff-*: the strap's values need --attachment compliant"},
           {"--attachment compliant --cuff-stiffness -1", "--cuff-stiffness: -1 N/m is outside (0, 1e+06]"},
           {"--attachment compliant --cuff-rotational-stiffness 0",
            "--cuff-rotational-stiffness: 0 N·m/rad is outside (0, 100000]"}}) {
    const auto r = run_bodytwin(base_args(dir) + args + " -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: " + message), std::string::npos) << r.err;
  }
  {
    // Walking's interval counts are bounded like lifting's: 1e12 would size every array of the NLP.
    const auto r = run_bodytwin("optimize-exo --model '" + dir + "/model.urdf' --muscles '" + dir +
                                "/muscles.json' --task walking --intervals 1e12,6 -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: --intervals: walking needs 2 whole numbers from 1 to 1000 (single, double "
                         "support), e.g. 20,6; got '1e12,6'"),
              std::string::npos)
        << r.err;
  }
  {
    // The strap is quasi-static: a damping flag would do nothing, so there is none.
    const auto r = run_bodytwin(base_args(dir) + "--attachment compliant --cuff-damping 30 -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("--cuff-damping"), std::string::npos) << r.err;
  }
  {
    // A muscle set without the lumbar pair the lifter needs.
    auto j = read_json(dir + "/muscles.json");
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& m : j["muscles"])
      if (m["name"].get<std::string>().rfind("lumbar_flexion.", 0) != 0) kept.push_back(m);
    j["muscles"] = kept;
    std::ofstream(dir + "/no_lumbar.json") << j.dump();
    const auto r = run_bodytwin("optimize-exo --model '" + dir + "/model.urdf' --muscles '" + dir +
                                "/no_lumbar.json' -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("lumbar_flexion"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/design.json"));
}

TEST(CliOptimizeExo, CoarseWalkWritesTheFigureTwoSvgAndTheAnkleSpringDesign) {
  const std::string dir = lifting2017_subject_dir("cli_exo_walk");
  const std::string args = "optimize-exo --model '" + dir + "/model.urdf' --muscles '" + dir + "/muscles.json' ";
  {
    // The device must span joints the task moves: one line naming those that fit, exit 1, nothing solved.
    const auto r = run_bodytwin(args + "--task walking --exo back-spring -o '" + dir + "/bad'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: --exo: back-spring spans joints the walking task's model does not move; "
                         "use ankle-spring, hip-spring"),
              std::string::npos)
        << r.err;
    const auto l = run_bodytwin(args + "--task lifting --exo hip-spring -o '" + dir + "/bad'");
    EXPECT_EQ(l.exit_code, 1);
    EXPECT_EQ(l.err_lines(), 1) << l.err;
    EXPECT_NE(
        l.err.find("--exo: hip-spring spans joints the lifting (spine) task's model does not move; use back-spring"),
        std::string::npos)
        << l.err;
    // The whole-body lifter has no strap model: refused before any work, with what to do.
    const auto c = run_bodytwin(args +
                                "--task lifting --model-detail whole-body --exo back-spring --attachment "
                                "compliant -o '" +
                                dir + "/bad'");
    EXPECT_EQ(c.exit_code, 1);
    EXPECT_EQ(c.err_lines(), 1) << c.err;
    EXPECT_NE(c.err.find("--attachment: compliant is modelled by the spine lifter only; add --model-detail spine"),
              std::string::npos)
        << c.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/bad/design.json"));
  }
  // IPOPT tolerance 1e-4 (the default 1e-6 is for results people use): a
  // third fewer iterations (113 + 35 instead of 126 + 61 on 6/2), the same
  // statuses, files and design checks; the solve is minutes under ASan.
  // (Coarser grids take more iterations: 3/1 212 + 202, 4/2 390 + 452.)
  const auto r =
      run_bodytwin(args + "--task walking --exo ankle-spring --intervals 6,2 --tolerance 1e-4 -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"trajectories_no_exo.csv", "trajectories_exo.csv", "solver_no_exo.json", "solver_exo.json",
                        "design.json", "ankle_figure2_no_exo.svg", "ankle_figure2_exo.svg", "ankle_moment.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  EXPECT_NE(r.err.find("optimal (IPOPT Solve_Succeeded)"), std::string::npos) << r.err;
  const auto design = read_json(dir + "/out/design.json");
  EXPECT_TRUE(design["converged"].get<bool>());
  for (const char* tag : {"no_exo", "exo"}) {
    const auto solver = read_json(dir + "/out/solver_" + std::string(tag) + ".json");
    EXPECT_EQ(solver["ipopt_status"], "Solve_Succeeded") << tag;
    EXPECT_EQ(design["report"][tag]["iterations"], solver["iterations"]) << tag;
  }
  const double k = design["values"]["ankle_spring.stiffness"]["value"];
  EXPECT_GE(k, 0.0);
  EXPECT_LE(k, 400.0);
  EXPECT_LE(design["report"]["exo"]["objective_s"].get<double>(),
            design["report"]["no_exo"]["objective_s"].get<double>() * (1 + 1e-6));
  // Figure 2: three panels (excitation, activation, torque) with the stage changes marked.
  const std::string svg = slurp(dir + "/out/ankle_figure2_exo.svg");
  for (const char* text : {"Excitations", "Activations", "Muscle torques at the ankle", "heel strike L", "toe off R",
                           "plantarflexors (extensor)", "exo spring", "(+ plantarflexion)"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  // One sign convention for ankle moments across the walking figures (ankle_moment.svg too).
  EXPECT_EQ(svg.find("(+ dorsiflexion)"), std::string::npos);
  EXPECT_NE(slurp(dir + "/out/ankle_moment.svg").find("(+ plantarflexion)"), std::string::npos);
  // One header plus one row per node per stage (the boundary twice): 7 + 3.
  std::ifstream csv(dir + "/out/trajectories_exo.csv");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) rows += !line.empty();
  EXPECT_EQ(rows, 1 + 7 + 3);
  // The report's exoskeleton section (bodytwin run with exoskeleton.task: walking) on these
  // outputs: the walking text, the walking figures from design.json, and the plots inline.
  bodytwin::pipeline::ReportData data;
  data.outputs["exoskeleton/design.json"] = design;
  for (const char* f : {"ankle_figure2_exo.svg", "ankle_figure2_no_exo.svg", "ankle_moment.svg"})
    data.svgs[std::string("exoskeleton/") + f] = slurp(dir + "/out/" + f);
  const std::string html = bodytwin::pipeline::render_report(data);
  EXPECT_NE(html.find("Walking at 1.20 m/s"), std::string::npos);
  EXPECT_EQ(html.find("Stoop lift"), std::string::npos);
  for (const char* key : {"peak_ankle_plantarflexion_Nm", "peak_spring_torque_Nm", "step_length_m"}) {
    const std::string cell = std::string("data-src=\"exoskeleton/design.json#/report/exo/") + key + "\" data-value=\"";
    const auto at = html.find(cell);
    ASSERT_NE(at, std::string::npos) << key;
    EXPECT_NEAR(std::stod(html.substr(at + cell.size(), 30)), design["report"]["exo"][key].get<double>(), 1e-12) << key;
  }
  EXPECT_NE(html.find("<figure data-src=\"exoskeleton/ankle_figure2_exo.svg\"><svg"), std::string::npos);
}

}  // namespace
