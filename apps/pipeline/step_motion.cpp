// The motion step: inverse kinematics and inverse dynamics of each of the
// subject's motion trials on the personalised model (the MRI-merged one when
// that step ran, else the scaled one) — the same code as `bodytwin ik` and
// `bodytwin id`.
//
// Subject file:
//   motion_trials:
//     - file: walk1.c3d     # markers, and force plates for inverse dynamics
//       frames: [600, 679]  # optional: first and last frame, 0-based
//       filter_hz: 6        # optional: motion and plate low-pass [Hz], 0 = none
//       opensim_names: gait2392  # optional: .mot/.sto columns under an OpenSim
//                                # model's names (gait2392 | rajagopal2015)
//       gait_cycle: right   # optional: plots over % of that foot's first gait cycle
//       clinical_moments: true   # optional: moments.svg extensor-positive per kg,
//                                # and <prefix>moments_clinical.csv
// Outputs (OUTDIR/motion/): per trial i the files of
// apps/pipeline/motion_outputs.hpp prefixed "<i>_<file stem>." (ID only when
// the trial has force plates), <prefix>playback.json (the IK motion and the
// measured markers for the report's 3D view), and motion.json: per trial the file, the IK
// summary (frames solved, marker RMS [m]) and the ID summary (plates and the
// feet they went to, root residuals).
#include <cmath>
#include <filesystem>

#include "apps/pipeline/motion_outputs.hpp"
#include "apps/pipeline/steps.hpp"
#include "calib/inverse_dynamics.hpp"
#include "calib/inverse_kinematics.hpp"
#include "calib/recording.hpp"
#include "core/error.hpp"
#include "model/urdf.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

/// The settings of trial i (file resolved, frames, filter), checked.
json trial_settings(const SubjectFile& subj, size_t i, StepInputs& in) {
  const std::string base = "motion_trials." + std::to_string(i);
  const YAML::Node n = subj.node(base);
  if (!n.IsMap()) throw InputError(subj.path + ": " + base + ": give a map with at least 'file'");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (k != "file" && k != "frames" && k != "filter_hz" && k != "opensim_names" && k != "gait_cycle" &&
        k != "clinical_moments")
      throw InputError(subj.path + ": " + base + "." + k +
                       ": unknown key (use file, frames, filter_hz, opensim_names, gait_cycle, clinical_moments)");
  }
  const std::string file = subj.input_path(base + ".file");
  in.files.push_back({base + ".file", file});
  json t = {{"file", subj.as_written(file)}, {"frames", {0, -1}}, {"filter_hz", 6.0}};
  if (const YAML::Node f = n["frames"]; f.IsDefined() && !f.IsNull()) {
    double a = NAN, b = NAN;
    try {
      if (f.IsSequence() && f.size() == 2) a = f[0].as<double>(), b = f[1].as<double>();
    } catch (const YAML::Exception&) {
    }
    if (!(a >= 0 && b >= a && a == std::floor(a) && b == std::floor(b)))
      throw InputError(subj.path + ": " + base + ".frames: '" + subj.canonical(base + ".frames") +
                       "': give [first, last], whole frame numbers from 0, first <= last");
    t["frames"] = {a, b};
  }
  if (const YAML::Node f = n["filter_hz"]; f.IsDefined() && !f.IsNull()) {
    double hz = NAN;
    try {
      hz = f.as<double>();
    } catch (const YAML::Exception&) {
    }
    if (!(hz >= 0 && std::isfinite(hz)))
      throw InputError(subj.path + ": " + base + ".filter_hz: '" + subj.canonical(base + ".filter_hz") +
                       "': give the cut-off in Hz (>= 0; 0 = no filtering)");
    t["filter_hz"] = hz;
  }
  if (const YAML::Node f = n["opensim_names"]; f.IsDefined() && !f.IsNull()) {
    const std::string name = f.IsScalar() ? f.Scalar() : "a list or map";
    calib::parse_opensim_gait_model(name, subj.path + ": " + base + ".opensim_names");
    t["opensim_names"] = name;
  }
  if (const YAML::Node f = n["gait_cycle"]; f.IsDefined() && !f.IsNull())
    t["gait_cycle"] =
        calib::parse_gait_side(f.IsScalar() ? f.Scalar() : "a list or map", subj.path + ": " + base + ".gait_cycle");
  if (const YAML::Node f = n["clinical_moments"]; f.IsDefined() && !f.IsNull()) {
    bool clinical = false;
    if (!f.IsScalar() || !YAML::convert<bool>::decode(f, clinical))
      throw InputError(subj.path + ": " + base + ".clinical_moments: '" + subj.canonical(base + ".clinical_moments") +
                       "': give true or false");
    if (clinical) t["clinical_moments"] = true;  // false is the default: the cache key stays as it was
  }
  return t;
}

/// "0_walk1." for trial 0 of walk1.c3d.
std::string prefix(size_t i, const std::string& file) {
  return std::to_string(i) + "_" + std::filesystem::path(file).stem().string() + ".";
}

/// IK and, with plates, ID of one trial; returns its motion.json entry.
json analyse(StepContext& ctx, const Model& model, size_t i, const json& t, const std::string& file) {
  const calib::Recording trial = calib::read_recording(file);
  for (const auto& w : trial.warnings) ctx.warning(ctx.subject.as_written(w));
  calib::IkOptions io;
  io.first_frame = t["frames"][0].get<long>();
  io.last_frame = t["frames"][1].get<long>();
  const calib::IkSummary ik =
      calib::inverse_kinematics(model, trial, io, [&](const std::string& line) { ctx.progress(line); });
  if (ik.solved == 0)
    throw NumericalError(ctx.subject.as_written(file) + ": no frame had enough of the model's markers");
  const std::string p = prefix(i, file);
  const WriteFile write = [&](const std::string& name, const std::string& text) { ctx.write(name, text); };
  OpenSimNames names;
  if (t.contains("opensim_names")) names = calib::parse_opensim_gait_model(t["opensim_names"], "opensim_names");
  MotionPlotOptions plot;
  plot.clinical = t.value("clinical_moments", false);
  if (t.contains("gait_cycle")) {
    std::vector<double> frame_times;
    for (const auto& f : ik.frames) frame_times.push_back(f.time);
    plot.cycle =
        calib::first_gait_cycle(&trial, model, frame_times, ik.q, t["gait_cycle"], ctx.subject.as_written(file));
  }
  write_ik_files(model, ik, p, write, names, plot);
  write(p + "playback.json", ik_playback_json(ik, trial, io.first_frame).dump() + "\n");
  json entry = {{"file", t["file"]}, {"ik", ik_json(ik)}, {"files_prefix", p}};
  if (plot.cycle) entry["gait_cycle"] = gait_cycle_json(*plot.cycle);
  if (trial.force_plates.empty()) return entry;
  std::vector<double> time;
  std::vector<std::string> warnings;
  const Eigen::MatrixXd q = solved_motion(ik_motion_si(ik), model, t["file"], time, warnings);
  calib::IdOptions ido;
  ido.filter_hz = t["filter_hz"];
  const calib::IdSummary id = calib::inverse_dynamics(model, time, q, trial, ido);
  write_id_files(model, id, p, write, names, plot);
  entry["id"] = id_json(id);
  for (const auto& w : warnings) entry["id"]["warnings"].push_back(w);
  return entry;
}

}  // namespace

Step motion_step() {
  Step s;
  s.name = "motion";
  s.title = "inverse kinematics and dynamics of the motion trials on the personalised model";
  s.after = {"scaling", "mri_inertia"};
  s.mem_mb = 1000;
  s.wanted = [](const SubjectFile& subj) { return subj.has("motion_trials"); };
  s.wanted_key = "motion_trials";
  s.declare = [](const SubjectFile& subj) {
    const YAML::Node list = subj.node("motion_trials");
    if (!list.IsSequence() || list.size() == 0)
      throw InputError(subj.path + ": motion_trials: give a list of trials, each with at least 'file'");
    StepInputs in;
    json trials = json::array();
    for (size_t i = 0; i < list.size(); ++i) trials.push_back(trial_settings(subj, i, in));
    in.settings["trials"] = trials;
    return in;
  };
  s.run = [](StepContext& ctx) {
    const bool mri = ctx.has_upstream("mri_inertia");
    const Model model = load_urdf(ctx.upstream(mri ? "mri_inertia" : "scaling", "model.urdf"));
    json trials = json::array();
    const json& settings = ctx.inputs.settings["trials"];
    for (size_t i = 0; i < settings.size(); ++i)
      trials.push_back(analyse(ctx, model, i, settings[i], ctx.inputs.files[i].path));
    const json j = {{"units", "m, rad, N, N·m; marker errors in m"},
                    {"model", mri ? "mri_inertia/model.urdf" : "scaling/model.urdf"},
                    {"trials", trials}};
    ctx.write("motion.json", j.dump(2) + "\n");
  };
  return s;
}

}  // namespace bodytwin::pipeline
