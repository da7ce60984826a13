// Black-box tests of `bodytwin scale`: outputs, report, and one-line errors
// that name the subject file's field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/cli_run.hpp"

using bodytwin::testing::run_bodytwin;
using bodytwin::testing::scratch_dir;
using bodytwin::testing::slurp;

namespace {
const std::string kData = BODYTWIN_DATA_DIR;

/// The walking5 subject file with `from` replaced by `to`, written to `dir`.
std::string edited_walking5(const std::string& dir, const std::string& from, const std::string& to) {
  std::string y = slurp(kData + "/subjects/walking5.yaml");
  y.replace(y.find("../c3d/walking5.c3d"), 19, kData + "/c3d/walking5.c3d");
  if (!from.empty()) {
    const auto p = y.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    y.replace(p, from.size(), to);
  }
  const std::string path = dir + "/subject.yaml";
  std::ofstream(path) << y;
  return path;
}
}  // namespace

TEST(CliScale, WritesTheModelAndTheReports) {
  const std::string out = scratch_dir("cli_scale_ok");
  const auto r = run_bodytwin("scale '" + kData + "/subjects/walking5.yaml' -o '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"model.urdf", "segments.csv", "segments.json", "scaling.json", "markers.csv", "model.svg"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_NE(r.out.find("thigh_l"), std::string::npos);
  EXPECT_NE(r.out.find("upper_arm_l        0.286      2.032  default: stature-proportional"), std::string::npos)
      << r.out;  // the arms have no markers
  EXPECT_NE(r.out.find("7 of 16 segment lengths are stature defaults"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("bodytwin: reading static trial"), std::string::npos);
  // The written URDF is a valid model for `model info`.
  const auto info = run_bodytwin("model info '" + out + "/model.urdf'");
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("total mass: 75.000 kg"), std::string::npos) << info.out;
}

TEST(CliScale, ImplausibleInputsAreWarnedAbout) {
  const std::string dir = scratch_dir("cli_scale_warn");
  const auto r =
      run_bodytwin("scale '" + edited_walking5(dir, "mass_kg: 75.0", "mass_kg: 250") + "' -o '" + dir + "/out'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("bodytwin: warning: subject: body-mass index 79.8"), std::string::npos) << r.err;
}

TEST(CliScale, BadSubjectFilesGiveOneLineErrorsNamingTheField) {
  const std::string dir = scratch_dir("cli_scale_err");
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"mass_kg: 75.0", "mass_kg: -3", "subject.mass_kg: -3 is not a physical mass"},
      {"stature_m: 1.77", "stature_m: 177", "subject.stature_m: 177 is not a physical stature"},
      {"asis_l: LASI", "asis_l: LASIS", "marker_set.landmarks.asis_l: marker 'LASIS' is not in the static trial"},
      {"    psis_l: LPSI\n", "", "marker_set.landmarks: missing landmark 'psis_l'"},
      {"frames: [590, 594]", "frames: [590, 99999]", "static_trial.frames"},
  };
  for (const auto& c : cases) {
    const auto r = run_bodytwin("scale '" + edited_walking5(dir, c.from, c.to) + "' -o '" + dir + "/out'");
    EXPECT_EQ(r.exit_code, 1) << c.expect;
    // One error line; anything else on stderr is a progress line.
    std::istringstream lines(r.err);
    int errors = 0;
    for (std::string l; std::getline(lines, l);) {
      errors += l.rfind("bodytwin: error: ", 0) == 0;
      EXPECT_EQ(l.rfind("bodytwin: ", 0), 0u) << l;
    }
    EXPECT_EQ(errors, 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: " + dir + "/subject.yaml: " + c.expect), std::string::npos) << r.err;
  }
  const auto missing = run_bodytwin("scale '" + dir + "/nope.yaml' -o '" + dir + "/out'");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err_lines(), 1) << missing.err;
  const auto help = run_bodytwin("scale --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Example:"), std::string::npos);
}

// The static trial sits in the output folder under the name of an output
// (markers.csv): refused before the scaling, and none of the six files is
// written (model.urdf used to be written before the refusal).
TEST(CliScale, AnOutputThatWouldOverwriteTheStaticTrialWritesNothing) {
  const std::string out = scratch_dir("cli_scale_overwrite");
  ASSERT_EQ(run_bodytwin("convert " + kData + "/c3d/walking5.c3d '" + out + "/markers.csv'").exit_code, 0);
  const std::string subject = edited_walking5(out, kData + "/c3d/walking5.c3d", out + "/markers.csv");
  const std::string before = slurp(out + "/markers.csv");
  const auto r = run_bodytwin("scale '" + subject + "' -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bodytwin: error: " + out +
                       "/markers.csv: refusing to overwrite an input file; choose another output path\n"),
            std::string::npos)
      << r.err;
  for (const char* f : {"model.urdf", "segments.csv", "segments.json", "scaling.json", "model.svg"})
    EXPECT_FALSE(std::filesystem::exists(out + "/" + f)) << f;
  EXPECT_EQ(slurp(out + "/markers.csv"), before);
}

// A static trial whose header says metres while the numbers are millimetres:
// an error naming the file and the unit, not a model whose segments all fell
// back to stature defaults with markers ~100 m from them.
TEST(CliScale, AStaticTrialInTheWrongUnitIsAnError) {
  const std::string out = scratch_dir("cli_scale_unit");
  ASSERT_EQ(run_bodytwin("convert " + kData + "/c3d/walking5.c3d '" + out + "/static.trc'").exit_code, 0);
  std::string trc = slurp(out + "/static.trc");
  const auto units = trc.find("\tmm\t");
  ASSERT_NE(units, std::string::npos);
  trc.replace(units, 4, "\tm\t");
  std::ofstream(out + "/static.trc", std::ios::binary) << trc;
  const std::string subject = edited_walking5(out, kData + "/c3d/walking5.c3d", out + "/static.trc");
  const auto r = run_bodytwin("scale '" + subject + "' -o '" + out + "/model'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bodytwin: error: " + out + "/static.trc: the static markers span "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(" m for a person of 1.77 m (" + subject +
                       ": subject.stature_m): the file's length unit looks wrong (mm labelled as m?)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/model/model.urdf"));
}
