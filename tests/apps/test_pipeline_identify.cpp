// `bodytwin run`'s muscle_identification step on the sample subject (its
// right knee pair fitted to data/dynamometer's s35 session): the export ships
// the identified set, the report shows the fit against the data and the
// values ± SE; and `-q` silences every step's progress.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "model/muscle_set.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/pipeline_fixture.hpp"

using bodytwin::testing::run_bodytwin;
using bodytwin::testing::slurp;
using nlohmann::json;

TEST(PipelineIdentify, ExportShipsTheIdentifiedSetAndTheReportShowsTheFit) {
  const auto subj = bodytwin::testing::copy_sample_subject("run_identify");
  const auto r = run_bodytwin("run '" + subj.yaml + "' -o '" + subj.out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string identified = slurp(subj.out + "/muscle_identification/muscles.json");
  EXPECT_EQ(slurp(subj.out + "/export/model.muscles.json"), identified);
  const json j = json::parse(identified);
  EXPECT_EQ(j["identification"]["method"], "dynamometer");
  EXPECT_EQ(j["identification"]["ceres"]["status"], "CONVERGENCE");
  EXPECT_LE(j["identification"]["rms_percent_of_peak"].get<double>(), 10.0);
  // Paths as the subject file spells them (a copied folder gives the same bytes).
  EXPECT_EQ(j["identification"]["data_source"], "dynamometer: ../dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d");
  int pair = 0;
  for (const auto& m : j["muscles"])
    if (m.contains("identification")) {
      ++pair;
      EXPECT_EQ(m["identification"]["values"]["tau_iso_Nm"]["source"], "fit") << m["name"];
      EXPECT_GT(m["identification"]["values"]["tau_iso_Nm"]["se"].get<double>(), 0.0) << m["name"];
    }
  EXPECT_EQ(pair, 2);
  EXPECT_EQ(bodytwin::load_muscle_set(subj.out + "/export/model.muscles.json").size(), 66);

  const std::string html = slurp(subj.out + "/report/report.html");
  EXPECT_NE(html.find("<h2>Identified torque muscles</h2>"), std::string::npos);
  for (const char* svg : {"torque_angle.svg", "torque_velocity.svg", "fit_trace.svg"})
    EXPECT_NE(html.find(std::string("<figure data-src=\"muscle_identification/") + svg + "\"><svg"), std::string::npos)
        << svg;
  EXPECT_NE(html.find("muscle_identification/muscles.json#/muscles/"), std::string::npos);  // the value ± SE cells
  EXPECT_NE(html.find("/identification/values/tau_iso_Nm/se\""), std::string::npos);
  // Progress of the step on stderr (not quiet).
  EXPECT_NE(r.err.find("bodytwin: [muscle_identification] fitting knee_flexion_r.extensor"), std::string::npos)
      << r.err;
}

TEST(PipelineIdentify, QuietSilencesStepProgress) {
  const auto subj = bodytwin::testing::copy_sample_subject("run_quiet");
  const auto r = run_bodytwin("run '" + subj.yaml + "' -o '" + subj.out + "' -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.err);
  for (std::string l; std::getline(lines, l);)
    EXPECT_NE(l.find("warning:"), std::string::npos) << "progress despite -q: " << l;
  EXPECT_NE(r.out.find("muscle_identification"), std::string::npos);  // the summary table still prints
  const auto loud = run_bodytwin("run '" + subj.yaml + "' -o '" + subj.out + "' --force");
  ASSERT_EQ(loud.exit_code, 0) << loud.err;
  EXPECT_NE(loud.err.find("bodytwin: [muscles] 66 muscles"), std::string::npos) << loud.err;
  EXPECT_NE(loud.err.find("bodytwin: [7/7] report"), std::string::npos) << loud.err;
}
