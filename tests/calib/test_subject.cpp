// Subject description and marker-set files: the shipped examples parse, and
// every mistake is reported with the YAML field it is in.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calib/marker_set.hpp"
#include "calib/subject.hpp"
#include "core/error.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;

namespace {
const std::string kData = BODYTWIN_DATA_DIR;

const char* kMinimal =
    "subject: {id: s1, mass_kg: 70, stature_m: 1.75, sex: female}\n"
    "marker_set:\n  landmarks: {asis_l: LASI, asis_r: RASI, sacrum: SACR}\n"
    "  segments: {pelvis: [LASI, RASI, SACR]}\n"
    "static_trial: {file: trials/static.c3d, frames: [10, 20]}\n";

std::string error_of(const std::string& yaml) {
  try {
    parse_subject(yaml, "subject.yaml", "/base");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

/// kMinimal with `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string y = kMinimal;
  const auto p = y.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return y.replace(p, from.size(), to);
}
}  // namespace

TEST(Subject, ParsesTheMinimalFileAndResolvesPaths) {
  const auto s = parse_subject(kMinimal, "subject.yaml", "/base");
  EXPECT_EQ(s.id, "s1");
  EXPECT_DOUBLE_EQ(s.mass_kg, 70);
  EXPECT_DOUBLE_EQ(s.stature_m, 1.75);
  EXPECT_EQ(s.sex, Sex::Female);
  EXPECT_EQ(s.static_trial.file, "/base/trials/static.c3d");
  EXPECT_EQ(s.static_trial.frames.first, 10);
  EXPECT_EQ(s.static_trial.frames.last, 20);
  EXPECT_EQ(s.marker_set.marker_of("sacrum"), "SACR");
  EXPECT_EQ(s.marker_set.segment_of("RASI"), "pelvis");
  EXPECT_DOUBLE_EQ(s.measurements.marker_diameter, 0.014);
  EXPECT_FALSE(s.mri.has_value());
}

TEST(Subject, NonPhysicalValuesNameTheField) {
  EXPECT_EQ(error_of(edited("mass_kg: 70", "mass_kg: -3")),
            "subject.yaml: subject.mass_kg: -3 is not a physical mass (kg, between 5 and 400)");
  EXPECT_NE(error_of(edited("stature_m: 1.75", "stature_m: 175"))
                .find("subject.yaml: subject.stature_m: 175 is not a "
                      "physical stature (metres, between 0.5 and 2.6; "
                      "centimetres given?)"),
            std::string::npos);
  EXPECT_NE(error_of(edited("stature_m: 1.75", "stature_m: tall")).find("subject.stature_m: 'tall' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of(edited("sex: female", "sex: x")).find("subject.yaml: subject.sex: sex 'x'"), std::string::npos);
  EXPECT_NE(error_of(edited("mass_kg: 70, ", "")).find("subject.yaml: subject.mass_kg: missing (required)"),
            std::string::npos);
  // Within the template's bounds or refused here, naming the file: 1.5 kg used
  // to pass this check and fail later in the scaling without the file's name.
  EXPECT_EQ(error_of(edited("mass_kg: 70", "mass_kg: 1.5")),
            "subject.yaml: subject.mass_kg: 1.5 is not a physical mass (kg, between 5 and 400)");
  // Said once: "<file>: subject.sex: missing (required)", not the field twice.
  EXPECT_EQ(error_of(edited(", sex: female", "")), "subject.yaml: subject.sex: missing (required)");
  EXPECT_NE(error_of(edited("frames: [10, 20]", "frames: [20, 10]"))
                .find("static_trial.frames: [20, 10] is not a frame range"),
            std::string::npos);
  EXPECT_NE(
      error_of(std::string(kMinimal) + "measurements: {knee_width_m: 10}\n").find("measurements.knee_width_m: 10"),
      std::string::npos);
}

// A frame number too large for any frame index (here 1e300) was converted
// to one anyway (undefined behaviour).
TEST(Subject, AFrameNumberBeyondAnyTrialIsRefused) {
  EXPECT_NE(error_of(edited("frames: [10, 20]", "frames: [10, 1e300]"))
                .find("static_trial.frames: [10, 1e+300] is not a frame range"),
            std::string::npos);
}

TEST(Subject, UnknownKeysLandmarksAndSegmentsNameTheField) {
  EXPECT_NE(error_of(edited("mass_kg", "mass")).find("subject.yaml: subject.mass: unknown key"), std::string::npos);
  EXPECT_NE(error_of(std::string(kMinimal) + "dynamometr: []\n").find("subject.yaml: dynamometr: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(edited("asis_l: LASI", "asis_x: LASI"))
                .find("subject.yaml: marker_set.landmarks.asis_x: unknown landmark"),
            std::string::npos);
  EXPECT_NE(
      error_of(edited("pelvis: [", "pelvic: [")).find("subject.yaml: marker_set.segments.pelvic: unknown segment"),
      std::string::npos);
  EXPECT_NE(error_of(edited("segments: {pelvis: [LASI, RASI, SACR]}", "segments: {pelvis: [LASI], thigh_l: [LASI]}"))
                .find("marker_set.segments.thigh_l: marker 'LASI' is already on segment 'pelvis'"),
            std::string::npos);
  EXPECT_NE(error_of("subject: [1, 2\n").find("subject.yaml: line"), std::string::npos);  // YAML syntax error
}

// yaml-cpp keeps both entries of a key given twice and `node[key]` returns
// the first: a mass corrected further down the file was silently ignored.
TEST(Subject, AKeyGivenTwiceInAnyMapNamesTheKeyAndBothLines) {
  EXPECT_EQ(error_of(std::string(kMinimal) + "subject: {id: s2}\n"),
            "subject.yaml: subject: given twice (lines 1 and 6); keep one of them");
  EXPECT_EQ(error_of(edited("mass_kg: 70", "mass_kg: 70, mass_kg: 80")),
            "subject.yaml: subject.mass_kg: given twice on line 1; keep one of them");
  EXPECT_EQ(error_of(edited("frames: [10, 20]}",
                            "frames: [10, 20]}\nmuscle_identification:\n  knee:\n"
                            "    joint: knee_r\n    joint: knee_l")),
            "subject.yaml: muscle_identification.knee.joint: given twice (lines 8 and 9); keep one of them");
  const std::string trial = "functional_trials:\n  - {file: a.c3d, joint: hip_l, file: b.c3d}\n";
  EXPECT_EQ(error_of(std::string(kMinimal) + trial),
            "subject.yaml: functional_trials[0].file: given twice on line 7; keep one of them");
}

TEST(Subject, FunctionalTrialsDefaultToTheClustersAndCheckJointAndMethod) {
  const std::string trial = "functional_trials:\n  - {file: hip.c3d, joint: hip_l, child_markers: [A, B, C]}\n";
  const auto s = parse_subject(std::string(kMinimal) + trial, "subject.yaml", "/base");
  ASSERT_EQ(s.functional_trials.size(), 1u);
  const auto& f = s.functional_trials[0];
  EXPECT_EQ(f.file, "/base/hip.c3d");
  EXPECT_EQ(f.method, "score");
  EXPECT_EQ(f.parent_markers, (std::vector<std::string>{"LASI", "RASI", "SACR"}));
  EXPECT_EQ(f.child_markers, (std::vector<std::string>{"A", "B", "C"}));
  EXPECT_NE(error_of(std::string(kMinimal) + "functional_trials:\n  - {file: k.c3d, joint: knee}\n")
                .find("subject.yaml: functional_trials[0].joint: 'knee' is not a calibratable joint"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kMinimal) + "functional_trials:\n  - {file: k.c3d, joint: hip_l, method: magic}\n")
                .find("functional_trials[0].method: 'magic' is not one of score, sphere, sara"),
            std::string::npos);
  // No child markers given and none on thigh_l in the marker set.
  EXPECT_NE(error_of(std::string(kMinimal) + "functional_trials:\n  - {file: k.c3d, joint: hip_l}\n")
                .find("functional_trials[0].child_markers: missing"),
            std::string::npos);
}

TEST(Subject, OptionalMriAndDynamometerInputs) {
  const auto s = parse_subject(std::string(kMinimal) +
                                   "mri: {labels: seg.nii.gz, label_map: labels.yaml}\n"
                                   "dynamometer:\n  - {file: knee.c3d, joint: knee_r, angle_channel: Angle, "
                                   "torque_channel: Torque}\n",
                               "subject.yaml", "/base");
  ASSERT_TRUE(s.mri.has_value());
  EXPECT_EQ(s.mri->labels, "/base/seg.nii.gz");
  ASSERT_EQ(s.dynamometer.size(), 1u);
  EXPECT_EQ(s.dynamometer[0].torque_channel, "Torque");
  EXPECT_EQ(s.input_files().size(), 5u);
  EXPECT_NE(error_of(std::string(kMinimal) + "mri: {labels: seg.nii.gz}\n").find("mri.label_map: missing"),
            std::string::npos);
  EXPECT_TRUE(s.mri->clean) << "clean-up is on unless the file says otherwise";
  const auto raw =
      parse_subject(std::string(kMinimal) + "mri: {labels: seg.nii.gz, label_map: labels.yaml, clean: false}\n",
                    "subject.yaml", "/base");
  EXPECT_FALSE(raw.mri->clean);
  EXPECT_NE(error_of(std::string(kMinimal) + "mri: {labels: s.nii, label_map: l.yaml, clean: maybe}\n")
                .find("mri.clean: expected true or false"),
            std::string::npos);
}

TEST(MarkerSet, PlugInGaitFileIsComplete) {
  const MarkerSet ms = load_marker_set(kData + "/marker_sets/plug_in_gait.yaml");
  EXPECT_EQ(ms.name, "plug_in_gait");
  EXPECT_EQ(ms.segments.size(), 16u);  // every segment of the 39-DoF body carries markers
  EXPECT_EQ(ms.marker_of("suprasternale"), "CLAV");
  EXPECT_EQ(ms.marker_of("knee_lateral_r"), "RKNE");
  EXPECT_EQ(ms.segment_of("LTIB"), "shank_l");
  size_t n = 0;
  for (const auto& [seg, list] : ms.segments) n += list.size();
  EXPECT_EQ(n, 39u);
  // Every landmark marker rides on a segment.
  for (const auto& [id, m] : ms.landmarks) EXPECT_FALSE(ms.segment_of(m).empty()) << id;
}

TEST(MarkerSet, TheSampleSubjectExtendsPlugInGait) {
  const auto s = load_subject(kData + "/sample_subject/subject.yaml");
  EXPECT_EQ(s.id, "sample01");
  EXPECT_DOUBLE_EQ(s.mass_kg, 60.0);
  EXPECT_DOUBLE_EQ(s.stature_m, 1.68);
  EXPECT_EQ(s.marker_set.marker_of("asis_l"), "LASI");  // from plug_in_gait.yaml
  EXPECT_EQ(s.marker_set.marker_of("acromion_l"), "");  // excluded: not recorded
  EXPECT_EQ(s.marker_set.segment_of("LF03"), "thigh_l");
  ASSERT_TRUE(s.measurements.knee_width[0].has_value());
  EXPECT_DOUBLE_EQ(*s.measurements.knee_width[1], 0.099);
  ASSERT_EQ(s.functional_trials.size(), 1u);
  EXPECT_EQ(s.functional_trials[0].joint, "hip_l");
  EXPECT_EQ(s.functional_trials[0].child_markers.size(), 5u);
}

TEST(MarkerSet, ExcludeDropsMarkersAndRejectsUnknownOnes) {
  const std::string dir = std::string(BODYTWIN_TEST_TMP) + "/markerset_exclude";
  std::filesystem::create_directories(dir);
  const std::string base =
      "marker_set:\n  landmarks: {asis_l: LASI, toe_l: LTOE}\n  segments: {foot_l: [LTOE, LHEE]}\n";
  std::ofstream(dir + "/base.yaml") << base;
  const std::string yaml = std::string(kMinimal).replace(
      std::string(kMinimal).find("marker_set:"),
      std::string(kMinimal).find("static_trial") - std::string(kMinimal).find("marker_set:"),
      "marker_set:\n  extends: base.yaml\n  exclude: [LTOE]\n  landmarks: {asis_r: RASI}\n");
  const auto s = parse_subject(yaml, "subject.yaml", dir);
  EXPECT_EQ(s.marker_set.marker_of("toe_l"), "");
  EXPECT_EQ(s.marker_set.segments.at("foot_l"), (std::vector<std::string>{"LHEE"}));
  EXPECT_EQ(s.marker_set.marker_of("asis_r"), "RASI");
  EXPECT_EQ(s.marker_set.marker_of("asis_l"), "LASI");
  std::string bad = yaml;
  bad.replace(bad.find("[LTOE]"), 6, "[XXX]");
  try {
    parse_subject(bad, "subject.yaml", dir);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("subject.yaml: marker_set.exclude[0]: marker 'XXX' is not in the set"),
              std::string::npos)
        << e.what();
  }
  // A marker-set file that extends itself is an error, not a crash.
  std::ofstream(dir + "/loop.yaml") << "marker_set:\n  extends: loop.yaml\n";
  EXPECT_THROW(load_marker_set(dir + "/loop.yaml"), InputError);
}
