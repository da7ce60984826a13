// Black-box tests of `bodytwin mri-inertia`: outputs, the model merge and
// one-line errors with exit code 1.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/cli_run.hpp"

namespace {

const std::string kTmp = std::string(BODYTWIN_TEST_TMP) + "/mri_cli";
const std::string kSeg = std::string(BODYTWIN_DATA_DIR) + "/segmentation/v1_5de6e4d_example_seg_full.nii.gz";

using bodytwin::testing::slurp;

void put(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(const std::string& args) {
  const bodytwin::testing::CliResult r = bodytwin::testing::run_bodytwin(args);
  return {r.exit_code, r.out, r.err};
}

TEST(MriCli, WritesJsonCsvAndMergesIntoAModel) {
  std::filesystem::remove_all(kTmp);
  std::filesystem::create_directories(kTmp);
  ASSERT_EQ(run("model template -o " + kTmp + "/template.urdf").code, 0);
  // The proximal left femur stands in for thigh_l; three landmarks place it in the body frame.
  put(kTmp + "/map.yaml", R"(labels:
  88: {segment: thigh_l, tissue: whole_bone}
  90: {segment: hip_l, tissue: whole_bone}
landmarks:
  thigh_l:
    - {scanner_m: [-0.10, 0.14, 0.12], model_m: [0, 0, -0.10]}
    - {scanner_m: [-0.05, 0.14, 0.12], model_m: [0, 0.05, -0.10]}
    - {scanner_m: [-0.10, 0.19, 0.12], model_m: [0.05, 0, -0.10]}
)");
  const CliRun r = run("mri-inertia --labels " + kSeg + " --map " + kTmp + "/map.yaml --model " + kTmp +
                       "/template.urdf --no-clean --no-outliers -o " + kTmp + "/out");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("thigh_l"), std::string::npos);
  EXPECT_NE(r.err.find("mri-inertia: ["), std::string::npos);  // progress on stderr
  const nlohmann::json j = nlohmann::json::parse(slurp(kTmp + "/out/segments.json"));
  ASSERT_EQ(j["segments"].size(), 2u);
  const auto& femur = j["segments"][0];
  EXPECT_EQ(femur["name"], "thigh_l");
  EXPECT_EQ(femur["voxels"], 2267);
  EXPECT_NEAR(femur["volume_m3"].get<double>(), 2267 * 27e-9, 1e-12);
  for (const char* key : {"mass_kg", "com_scanner_m", "inertia_com_scanner_kgm2", "principal_moments_kgm2",
                          "principal_axes", "registration", "com_segment_m", "inertia_com_segment_kgm2"})
    EXPECT_TRUE(femur.contains(key)) << key;
  EXPECT_LT(femur["registration"]["rms_m"].get<double>(), 1e-9);
  EXPECT_FALSE(j["segments"][1].contains("registration"));
  EXPECT_NE(slurp(kTmp + "/out/mass_profile.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(slurp(kTmp + "/out/segments.csv").rfind("segment,voxels,volume_m3,mass_kg,", 0), 0u);
  const std::string merge = slurp(kTmp + "/out/merge.csv");
  EXPECT_NE(merge.find("\nthigh_l,mri,"), std::string::npos);
  EXPECT_NE(merge.find("\nthigh_r,model,"), std::string::npos);
  // The updated URDF carries the MRI mass on thigh_l.
  const CliRun info = run("model info " + kTmp + "/out/model.urdf --json");
  ASSERT_EQ(info.code, 0) << info.err;
  const nlohmann::json m = nlohmann::json::parse(info.out);
  bool found = false;
  for (const auto& s : m["segments"])
    if (s["name"] == "thigh_l") {
      EXPECT_NEAR(s["mass_kg"].get<double>(), femur["mass_kg"].get<double>(), 1e-9);
      found = true;
    }
  EXPECT_TRUE(found);
}

double segment_mass(const nlohmann::json& info, const std::string& name) {
  for (const auto& s : info["segments"])
    if (s["name"] == name) return s["mass_kg"].get<double>();
  ADD_FAILURE() << "no segment " << name;
  return -1;
}

// --subject: the model updated is the subject scaled exactly as `bodytwin
// scale` scales it, and the subject's mri section gives the scan and the map.
TEST(MriCli, SubjectFileGivesTheScanAndTheScaledModelToUpdate) {
  const std::string dir = kTmp + "_subject";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string subject = std::string(BODYTWIN_DATA_DIR) + "/sample_subject/subject.yaml";
  ASSERT_EQ(run("scale " + subject + " -o " + dir + "/scale").code, 0);
  const CliRun r = run("mri-inertia --subject " + subject + " --no-pcl-check -o " + dir + "/mri");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("scaling subject sample01"), std::string::npos) << r.err;
  EXPECT_NE(slurp(dir + "/mri/merge.csv").find("\npelvis,mri,"), std::string::npos);
  const nlohmann::json mri = nlohmann::json::parse(slurp(dir + "/mri/segments.json"));
  ASSERT_EQ(mri["segments"].size(), 1u);
  const CliRun a = run("model info " + dir + "/scale/model.urdf --json"),
               b = run("model info " + dir + "/mri/model.urdf --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const nlohmann::json scaled = nlohmann::json::parse(a.out), merged = nlohmann::json::parse(b.out);
  EXPECT_EQ(merged["markers"], scaled["markers"]);  // the subject's markers, placed by the scaler
  EXPECT_FALSE(merged["markers"].empty());
  // --total-mass keep (the default): every other segment is scaled by one
  // factor so the model keeps the scaled model's (the person's) total.
  const double total = scaled["total_mass_kg"], pelvis = mri["segments"][0]["mass_kg"];
  const double factor = (total - pelvis) / (total - segment_mass(scaled, "pelvis"));
  EXPECT_NEAR(merged["total_mass_kg"].get<double>(), total, 1e-9 * total);
  const auto at = r.out.find("(keep, the other segments scaled by ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_NEAR(std::stod(r.out.substr(at + 36)), factor, 1e-3) << r.out;  // printed with 4 digits
  for (const auto& s : scaled["segments"]) {
    const std::string name = s["name"];
    if (name == "pelvis") continue;
    EXPECT_NEAR(segment_mass(merged, name), factor * s["mass_kg"].get<double>(), 1e-9) << name;
  }
  EXPECT_NEAR(segment_mass(merged, "pelvis"), pelvis, 1e-9);
  EXPECT_GT(std::abs(segment_mass(merged, "pelvis") - segment_mass(scaled, "pelvis")), 0.1);
}

void expect_error(const CliRun& r, const std::string& fragment) {
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("bodytwin: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
  const std::string line = r.err.substr(r.err.find("bodytwin: error: "));
  EXPECT_EQ(line.find('\n'), line.size() - 1) << "more than one line: " << line;
}

TEST(MriCli, ErrorsAreOneLineWithExitCode1) {
  std::filesystem::create_directories(kTmp);
  put(kTmp + "/absent.yaml", "labels:\n  200: {segment: tail, tissue: muscle}\n");
  expect_error(run("mri-inertia -q --labels " + kSeg + " --map " + kTmp + "/absent.yaml -o " + kTmp + "/o2"),
               "none of the 1 labels");
  put(kTmp + "/ok.yaml", "labels:\n  88: {segment: femur_l, tissue: whole_bone}\n");
  const std::string gz = slurp(kSeg);
  put(kTmp + "/cut.nii.gz", gz.substr(0, gz.size() / 3));
  expect_error(run("mri-inertia -q --labels " + kTmp + "/cut.nii.gz --map " + kTmp + "/ok.yaml -o " + kTmp + "/o3"),
               "truncated gzip");
  std::filesystem::create_directories(kTmp + "/slices");
  expect_error(run("mri-inertia -q --labels " + kTmp + "/slices --map " + kTmp + "/ok.yaml -o " + kTmp + "/o4"),
               "--spacing-mm");
  put(kTmp + "/badtissue.yaml", "labels:\n  88: {segment: femur_l, tissue: bone}\n");
  expect_error(run("mri-inertia -q --labels " + kSeg + " --map " + kTmp + "/badtissue.yaml"), "unknown tissue 'bone'");
  expect_error(run("mri-inertia -q --labels " + kSeg + " -o " + kTmp + "/o5"), "--map is required");
  const std::string walking5 = std::string(BODYTWIN_DATA_DIR) + "/subjects/walking5.yaml";
  expect_error(run("mri-inertia -q --subject " + walking5 + " -o " + kTmp + "/o6"), "has no mri section");
  const CliRun both = run("mri-inertia -q --subject " + walking5 + " --model " + walking5 + " --labels " + kSeg);
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.err.find("--model"), std::string::npos) << both.err;
}

// The model to update sits in the output folder under the name of an output:
// refused before anything is written (segments.*, mass_profile.svg included)
// and before the volume is read.
TEST(MriCli, AnOutputThatWouldOverwriteTheInputModelWritesNothing) {
  const std::string dir = bodytwin::testing::scratch_dir("mri_cli_overwrite");
  ASSERT_EQ(run("model template -o " + dir + "/model.urdf").code, 0);
  put(dir + "/map.yaml", "labels:\n  88: {segment: thigh_l, tissue: whole_bone}\n");
  const std::string before = slurp(dir + "/model.urdf");
  const CliRun r =
      run("mri-inertia -q --labels " + kSeg + " --map " + dir + "/map.yaml --model " + dir + "/model.urdf -o " + dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "bodytwin: error: " + dir +
                       "/model.urdf: refusing to overwrite an input file; choose another output path\n");
  for (const char* f : {"segments.json", "segments.csv", "mass_profile.svg", "merge.csv"})
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + f)) << f;
  EXPECT_EQ(slurp(dir + "/model.urdf"), before);
  // -o naming a file is refused the same way, before any work.
  const CliRun f = run("mri-inertia -q --labels " + kSeg + " --map " + dir + "/map.yaml -o " + dir + "/map.yaml");
  EXPECT_EQ(f.code, 1);
  EXPECT_NE(f.err.find(dir + "/map.yaml: exists and is not a folder"), std::string::npos) << f.err;
}

}  // namespace
