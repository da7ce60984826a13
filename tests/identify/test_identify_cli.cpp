// Black-box tests of `bodytwin identify-muscles`.
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "../support/cli_run.hpp"
#include "model/muscle_set.hpp"

namespace bodytwin {
namespace {

using testing::run_bodytwin;
using testing::scratch_dir;
using testing::slurp;

const std::string kData = BODYTWIN_DATA_DIR;
const std::string kS35 = kData + "/dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d";
const std::string kSubject = kData + "/sample_subject/subject.yaml";
const std::string kS35Flags = " --angle-sign -1 --angle-offset-deg -90 --torque-sign -1 --fix omega_max";

TEST(IdentifyCli, S35WritesMuscleSetWithStandardErrorsAndPlots) {
  const std::string out = scratch_dir("identify_s35");
  const auto r = run_bodytwin("identify-muscles --subject '" + kSubject + "' --dynamometer '" + kS35 + "'" + kS35Flags +
                              " --joint knee --side right -o '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Ceres: CONVERGENCE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("% of peak"), std::string::npos) << r.out;

  const auto j = nlohmann::json::parse(slurp(out + "/muscles.json"));
  EXPECT_EQ(j["format"], "bodytwin-muscles");
  EXPECT_EQ(j["identification"]["ceres"]["status"], "CONVERGENCE");
  EXPECT_LE(j["identification"]["rms_percent_of_peak"].get<double>(), 10.0);
  int identified = 0;
  for (const auto& m : j["muscles"]) {
    if (!m.contains("identification")) continue;
    ++identified;
    const auto& tau = m["identification"]["values"]["tau_iso_Nm"];
    EXPECT_EQ(tau["source"], "fit") << m["name"];
    EXPECT_GT(tau["se"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(tau["value"].get<double>(), m["tau_iso_Nm"].get<double>());
    EXPECT_EQ(m["identification"]["values"]["omega_max_rad_s"]["source"], "fixed");
    EXPECT_NE(m["source"].get<std::string>().find("s35_MegaIsokinetic"), std::string::npos);
    EXPECT_EQ(m["dof"], "knee_flexion_r");
  }
  EXPECT_EQ(identified, 2);
  // The file stays a valid muscle set for every other tool.
  const MuscleSet set = load_muscle_set(out + "/muscles.json");
  EXPECT_EQ(set.size(), 66);
  for (const char* svg : {"torque_angle.svg", "torque_velocity.svg", "fit_trace.svg"}) {
    const std::string s = slurp(out + "/" + svg);
    EXPECT_NE(s.find("<svg"), std::string::npos) << svg;
    EXPECT_NE(s.find("fit"), std::string::npos) << svg;
  }
}

TEST(IdentifyCli, MissingChannelIsOneLineError) {
  const std::string out = scratch_dir("identify_err");
  const auto r = run_bodytwin("identify-muscles --subject '" + kSubject + "' --dynamometer '" + kS35 +
                              "' --torque-channel Moment -o '" + out + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err_lines(), 2) << r.err;  // "reading FILE" progress, then the error
  EXPECT_NE(r.err.find("bodytwin: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no analog channel 'Moment'"), std::string::npos) << r.err;
}

// The real session read in the wrong torque unit: in N·mm it has no content
// (peak 0.11 N·m), in kN·m the strengths run onto their 5000 N·m bound. Both
// are failures with the file named and the unit to check, and nothing is
// written.
TEST(IdentifyCli, ATorqueInTheWrongUnitIsAFailureNotAFit) {
  const std::string out = scratch_dir("identify_units");
  const std::string args =
      "identify-muscles --subject '" + kSubject + "' --dynamometer '" + kS35 + "'" + kS35Flags + " --torque-unit ";
  const auto small = run_bodytwin(args + "Nmm -o '" + out + "/nmm'");
  EXPECT_EQ(small.exit_code, 1);
  EXPECT_NE(small.err.find("s35_MegaIsokinetic_EMG_Angle_Torque.c3d: the torque has no content (largest |torque| "
                           "0.113 N*m over 1900 samples): check the torque channel and torque_unit"),
            std::string::npos)
      << small.err;
  const auto large = run_bodytwin(args + "kNm -o '" + out + "/knm'");
  EXPECT_EQ(large.exit_code, 1);
  EXPECT_NE(large.err.find("tau_iso was fitted onto its upper bound 5000: the data do not look like this joint's "
                           "torque; check torque_unit"),
            std::string::npos)
      << large.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/knm/muscles.json"));
}

TEST(IdentifyCli, HelpHasAnExample) {
  const auto r = run_bodytwin("identify-muscles --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Example:"), std::string::npos);
}

}  // namespace
}  // namespace bodytwin
