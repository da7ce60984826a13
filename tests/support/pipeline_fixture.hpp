#pragma once
// The sample subject (data/sample_subject) as a test fixture for `bodytwin
// run`: a fresh copy per test, the steps it exercises, and edits of single
// inputs with the steps each must rerun. Grows with the pipeline's steps.
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "calib/recording.hpp"
#include "tests/support/cli_run.hpp"

namespace bodytwin::testing {

struct SubjectCopy {
  std::string dir, yaml, out;
};

/// Links every data/ folder except sample_subject into `parent`, so a copy of
/// the sample subject there finds what its relative paths name (../marker_sets).
inline void link_shared_data(const std::string& parent) {
  namespace fs = std::filesystem;
  for (const auto& e : fs::directory_iterator(BODYTWIN_DATA_DIR))
    if (e.is_directory() && e.path().filename() != "sample_subject" &&
        !fs::exists(fs::path(parent) / e.path().filename()))
      fs::create_directory_symlink(e.path(), fs::path(parent) / e.path().filename());
}

/// Copies data/sample_subject to `dest` (a new folder) and links the shared data beside it.
inline void copy_sample_subject_to(const std::string& dest) {
  namespace fs = std::filesystem;
  fs::copy(std::string(BODYTWIN_DATA_DIR) + "/sample_subject", dest, fs::copy_options::recursive);
  link_shared_data(fs::path(dest).parent_path().string());
}

/// Removes the top-level `key:` section (its line and the indented lines
/// after it) from a YAML file.
inline void remove_yaml_section(const std::string& path, const std::string& key) {
  const std::string text = slurp(path);
  std::string out;
  bool inside = false;
  for (size_t at = 0; at < text.size();) {
    const size_t end = std::min(text.find('\n', at), text.size());
    const std::string line = text.substr(at, end - at);
    if (line.rfind(key + ":", 0) == 0)
      inside = true;
    else if (inside && !line.empty() && line[0] != ' ')
      inside = false;
    if (!inside) out += line + "\n";
    at = end + 1;
  }
  std::ofstream(path, std::ios::binary) << out;
}

/// A copy of data/sample_subject in a scratch folder, output folder `out/`.
/// Without `exoskeleton` its exoskeleton section is removed: the step's two
/// IPOPT solves are only paid for by the tests about it.
inline SubjectCopy copy_sample_subject(const std::string& name, bool exoskeleton = false) {
  SubjectCopy c;
  const std::string root = scratch_dir(name);
  c.dir = root + "/sample_subject";
  copy_sample_subject_to(c.dir);
  c.yaml = c.dir + "/subject.yaml";
  c.out = root + "/out";
  if (!exoskeleton) remove_yaml_section(c.yaml, "exoskeleton");
  return c;
}

/// data/subjects/walking5.yaml with its trial paths made absolute and `extra`
/// (more subject-file sections) appended, written to `dir`; returns its path.
inline std::string walking5_subject(const std::string& dir, const std::string& extra) {
  std::ifstream in(std::string(BODYTWIN_DATA_DIR) + "/subjects/walking5.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string rel = "../c3d/walking5.c3d", abs = std::string(BODYTWIN_DATA_DIR) + "/c3d/walking5.c3d";
  for (size_t at = yaml.find(rel); at != std::string::npos; at = yaml.find(rel, at)) yaml.replace(at, rel.size(), abs);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/walking5.yaml") << yaml << extra;
  return dir + "/walking5.yaml";
}

/// Replaces the first `from` in a file by `to` (the text must be there).
inline void edit_file(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = slurp(path);
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error(path + ": '" + from + "' not found");
  text.replace(at, from.size(), to);
  std::ofstream(path, std::ios::binary) << text;
}

/// The C3D dynamometer session `c3d` as a CSV (time [s], Angle, Torque as stored)
/// keeping every `step`-th sample: the same test, other file bytes.
inline void write_dynamometer_csv(const std::string& c3d, const std::string& csv, int step) {
  const calib::Recording rec = calib::read_recording(c3d);
  const auto& angle = rec.analogs[rec.find_analog("Angle")].values;
  const auto& torque = rec.analogs[rec.find_analog("Torque")].values;
  std::ofstream f(csv);
  f.precision(10);
  f << "time,Angle,Torque\n";
  for (Eigen::Index k = 0; k < angle.size(); k += step)
    f << k / rec.analog_rate << "," << angle[k] << "," << torque[k] << "\n";
}

/// The steps `bodytwin run` performs for the sample subject.
inline std::vector<std::string> sample_subject_steps(bool exoskeleton = false) {
  std::vector<std::string> s = {"joint_centres",         "scaling", "mri_inertia", "muscles",
                                "muscle_identification", "export",  "report"};
  if (exoskeleton) s.insert(s.end() - 1, "exoskeleton");
  return s;
}

struct InputChange {
  std::string what;
  std::function<void(const SubjectCopy&)> apply;
  std::set<std::string> reruns;  ///< exactly these steps must run afterwards
};

/// Applied one after another to the same copy.
inline std::vector<InputChange> sample_subject_changes() {
  return {
      {"mass_kg 60 -> 61",
       [](const SubjectCopy& c) { edit_file(c.yaml, "mass_kg: 60.0", "mass_kg: 61.0"); },
       {"scaling", "mri_inertia", "muscles", "muscle_identification", "export", "report"}},
      {"functional trial method score -> sphere",
       [](const SubjectCopy& c) { edit_file(c.yaml, "method: score", "method: sphere"); },
       {"joint_centres", "scaling", "mri_inertia", "export", "report"}},
      {"MRI label map: bladder tissue soft_tissue -> water (and the scan's path written absolute)",
       [](const SubjectCopy& c) {
         edit_file(c.dir + "/mri/label_map.yaml", "{segment: pelvis, tissue: soft_tissue}",
                   "{segment: pelvis, tissue: water}");
         edit_file(c.yaml, "labels: mri/labels.nii.gz", "labels: " + c.dir + "/mri/labels.nii.gz");
       },
       {"mri_inertia", "export", "report"}},
      {"dynamometer session replaced by its CSV export at 250 Hz",
       [](const SubjectCopy& c) {
         write_dynamometer_csv(c.dir + "/../dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d", c.dir + "/knee_r.csv",
                               5);
         edit_file(c.yaml, "file: ../dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d", "file: knee_r.csv");
       },
       {"muscle_identification", "export", "report"}},
      {"id only (shown in the report)",
       [](const SubjectCopy& c) { edit_file(c.yaml, "id: sample01", "id: sample01b"); },
       {"report"}},
  };
}

struct Corruption {
  std::string what;
  std::function<void(const SubjectCopy&)> apply;
  std::vector<std::string> message_names;  ///< the error must contain each
};

inline std::vector<Corruption> sample_subject_corruptions() {
  return {
      {"mass_kg not a number",
       [](const SubjectCopy& c) { edit_file(c.yaml, "mass_kg: 60.0", "mass_kg: heavy"); },
       {"subject.yaml", "subject.mass_kg"}},
      {"MRI label volume overwritten with text",
       [](const SubjectCopy& c) { std::ofstream(c.dir + "/mri/labels.nii.gz", std::ios::binary) << "not a scan"; },
       {"step mri_inertia failed", "fix input mri.labels", "labels.nii.gz"}},
      {"MRI label map with an unknown tissue",
       [](const SubjectCopy& c) {
         edit_file(c.dir + "/mri/label_map.yaml", "tissue: soft_tissue}", "tissue: cheese}");
       },
       {"step mri_inertia failed", "fix input mri.label_map", "cheese"}},
      {"dynamometer session without the torque channel",
       [](const SubjectCopy& c) {
         std::ofstream(c.dir + "/knee_bad.csv") << "time,Angle,Moment\n0,10,1\n0.01,11,2\n";
         edit_file(c.yaml, "file: ../dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d", "file: knee_bad.csv");
       },
       {"step muscle_identification failed", "fix input muscle_identification.dynamometer.0.file", "knee_bad.csv",
        "no column 'Torque'"}},
      {"functional trial that is not a C3D file",
       [](const SubjectCopy& c) {
         // A file of its own: ../functional is the shared data, linked, not copied.
         std::ofstream(c.dir + "/broken_hip.c3d", std::ios::binary) << "not a c3d file";
         edit_file(c.yaml, "file: ../functional/FunctionalLHip.c3d", "file: broken_hip.c3d");
       },
       {"step joint_centres failed", "fix input functional_trials[0].file", "broken_hip.c3d"}},
  };
}

/// Output files the report must quote numbers from.
inline std::vector<std::string> sample_subject_report_sources(bool exoskeleton = false) {
  std::vector<std::string> s = {"export/model.json",         "mri_inertia/merge.json",
                                "mri_inertia/segments.json", "joint_centres/joint_centres.json",
                                "muscles/muscles.json",      "muscle_identification/muscles.json",
                                "scaling/segments.json"};  // the segment lengths
  if (exoskeleton) s.push_back("exoskeleton/design.json");
  return s;
}

}  // namespace bodytwin::testing
