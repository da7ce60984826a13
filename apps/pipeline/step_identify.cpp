// The muscle-identification step: the subject's torque-muscle pair of one
// joint fitted to dynamometer sessions or inverse-dynamics trials
// (identify/identification_job.hpp, as `bodytwin identify-muscles`); the
// export step then ships this muscle set instead of the population one.
//
// Subject file (relative paths relative to it; every key but one of
// dynamometer / inverse_dynamics is optional, defaults as the CLI's):
//   muscle_identification:
//     joint: knee              # knee | hip | ankle | lumbar (no side)
//     side: right              # right | left
//     set: anderson2007        # population start values and priors: anderson2007 | gymnast
//     dynamometer:             # sessions (C3D analog channels or CSV): FILE or {file: FILE, kind: K}
//       - file: knee.c3d
//         kind: isokinetic     # isokinetic (default) | isometric | passive
//     inverse_dynamics: [lift1.csv]  # instead of dynamometer: time, q_DOF, qdot_DOF, tau_DOF (s, rad, rad/s, N·m),
//                                    # or `motion`: every motion_trials trial with force plates (the motion step's
//                                    id.csv)
//     angle_channel: Angle     # channel / column names and units (dynamometer)
//     torque_channel: Torque
//     velocity_channel: ""     # empty: differentiate the angle
//     angle_unit: deg          # deg | rad; velocity_unit deg/s | rad/s; torque_unit Nm | Nmm | kNm
//     angle_sign: 1            # +1/-1: file angle direction vs flexion-positive q (also motion CSVs)
//     angle_offset_deg: 0      # subtracted from the signed angle [deg] (also motion CSVs)
//     torque_sign: 1           # +1/-1: file torque direction vs q (also motion CSVs)
//     filter_hz: 10            # zero-lag low-pass [Hz] (0 = none)
//     resample_hz: 100         # samples kept for the fit [Hz] (0 = all)
//     gravity: limb            # limb (knee, hip) | fit (needs a passive session) | none
//     limb_horizontal_deg: 0
//     gravity_sign: 1
//     prior_weight: 1
//     torque_sd: 3             # [N·m]
//     fix: [omega_max]         # parameters kept at the population value
// Outputs (OUTDIR/muscle_identification/): muscles.json (the subject's 66
// muscles with the identified pair, every fitted value's SE and source), and
// the fit's SVGs: torque_angle/torque_velocity/fit_trace.svg (dynamometer) or
// inverse_dynamics.svg (motion).
#include <set>
#include <type_traits>
#include <vector>

#include "apps/pipeline/steps.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "identify/identification_job.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

constexpr const char* kSection = "muscle_identification";

const std::set<std::string> kKeys = {"joint",
                                     "side",
                                     "set",
                                     "dynamometer",
                                     "inverse_dynamics",
                                     "angle_channel",
                                     "torque_channel",
                                     "velocity_channel",
                                     "angle_unit",
                                     "velocity_unit",
                                     "torque_unit",
                                     "time_column",
                                     "rate_hz",
                                     "angle_sign",
                                     "angle_offset_deg",
                                     "torque_sign",
                                     "filter_hz",
                                     "resample_hz",
                                     "gravity",
                                     "limb_horizontal_deg",
                                     "gravity_sign",
                                     "prior_weight",
                                     "torque_sd",
                                     "fix",
                                     "max_iterations",
                                     "provenance"};

std::string field(const SubjectFile& subj, const std::string& key) {
  return subj.path + ": " + kSection + (key.empty() ? "" : "." + key);
}

/// True when the section fits the motion step's inverse dynamics
/// (`inverse_dynamics: motion`) instead of files of its own.
bool from_motion_step(const SubjectFile& subj) {
  const YAML::Node n = subj.node(std::string(kSection) + ".inverse_dynamics");
  return n.IsScalar() && n.Scalar() == "motion";
}

/// The motion step's inverse-dynamics files (id.csv of every trial that had
/// force plates), from its motion.json.
std::vector<std::string> motion_step_trials(const StepContext& ctx) {
  const std::string manifest = ctx.upstream("motion", "motion.json");
  json j;
  try {
    j = json::parse(read_file(manifest));
  } catch (const json::exception& e) {
    throw ParseError(manifest, std::string("not valid JSON: ") + e.what() + " (rerun with --force)");
  }
  std::vector<std::string> files;
  for (const auto& t : j.at("trials"))
    if (t.contains("id")) files.push_back(ctx.upstream("motion", t.at("files_prefix").get<std::string>() + "id.csv"));
  if (files.empty())
    throw InputError(ctx.subject.path + ": " + kSection +
                     ".inverse_dynamics: 'motion', but no motion trial has force plates: add a trial with plates, "
                     "or give inverse-dynamics CSVs");
  return files;
}

/// The job the section asks for; with `files`, also collects the declared
/// inputs (keys "<section>.dynamometer.I[.file]" / ".inverse_dynamics.I").
/// With `inverse_dynamics: motion` the trials are `motion_trials` (none yet
/// when declaring). Unset keys take the CLI's defaults.
identify::IdentificationJob job_of(const SubjectFile& subj, std::vector<StepInput>* files,
                                   const std::vector<std::string>& motion_trials = {}) {
  const YAML::Node sec = subj.node(kSection);
  if (!sec.IsMap())
    throw InputError(field(subj, "") + ": expected a map (joint, side, dynamometer or inverse_dynamics, ...)");
  for (const auto& kv : sec) {
    const std::string k = kv.first.as<std::string>();
    if (!kKeys.count(k)) {
      std::string all;
      for (const auto& n : kKeys) all += (all.empty() ? "" : ", ") + n;
      throw InputError(field(subj, k) + ": unknown key (use " + all + ")");
    }
  }
  auto get = [&](const std::string& k, auto& out) {
    const YAML::Node n = sec[k];
    if (!n.IsDefined() || n.IsNull()) return;
    try {
      out = n.as<std::remove_reference_t<decltype(out)>>();
    } catch (const YAML::Exception&) {
      throw InputError(field(subj, k) + " (line " + std::to_string(n.Mark().line + 1) + "): '" +
                       (n.IsScalar() ? n.Scalar() : "a list or map") + "' is not a valid value");
    }
  };
  identify::IdentificationJob job;
  identify::DynamometerChannels ch;
  double angle_offset_deg = 0;
  get("joint", job.joint), get("side", job.side), get("set", job.set), get("gravity", job.gravity);
  get("limb_horizontal_deg", job.limb_horizontal_deg), get("gravity_sign", job.gravity_sign);
  get("prior_weight", job.prior_weight), get("torque_sd", job.torque_sd), get("fix", job.fix);
  get("max_iterations", job.max_iterations);
  get("angle_channel", ch.angle), get("torque_channel", ch.torque), get("velocity_channel", ch.velocity);
  get("time_column", ch.time), get("angle_unit", ch.angle_unit), get("velocity_unit", ch.velocity_unit);
  get("torque_unit", ch.torque_unit), get("rate_hz", ch.rate_hz), get("angle_sign", ch.angle_sign);
  get("angle_offset_deg", angle_offset_deg), get("torque_sign", ch.torque_sign), get("filter_hz", ch.filter_hz);
  get("resample_hz", ch.resample_hz);
  ch.angle_offset = angle_offset_deg * 3.14159265358979323846 / 180.0;
  job.motion.angle_sign = ch.angle_sign;
  job.motion.torque_sign = ch.torque_sign;
  job.motion.angle_offset = ch.angle_offset;

  const YAML::Node dyn = sec["dynamometer"], mot = sec["inverse_dynamics"];
  if (dyn.IsDefined() == mot.IsDefined())
    throw InputError(field(subj, "") + ": give dynamometer (sessions) or inverse_dynamics (motion CSVs), one of them");
  if (from_motion_step(subj)) {
    if (!subj.has("motion_trials"))
      throw InputError(field(subj, "inverse_dynamics") +
                       ": 'motion' fits the motion trials' inverse dynamics: add a motion_trials section");
    job.inverse_dynamics = motion_trials;
    if (motion_trials.empty()) job.inverse_dynamics = {"motion"};  // declaring: validate the rest
    if (const std::string m = job.validate(); !m.empty()) throw InputError(field(subj, "") + ": " + m);
    job.inverse_dynamics = motion_trials;
    return job;
  }
  const YAML::Node& list = dyn.IsDefined() ? dyn : mot;
  const std::string name = dyn.IsDefined() ? "dynamometer" : "inverse_dynamics";
  if (!list.IsSequence() || list.size() == 0)
    throw InputError(field(subj, name) + ": expected a list of files" +
                     (dyn.IsDefined() ? "" : ", or 'motion' (the motion trials)"));
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = std::string(kSection) + "." + name + "." + std::to_string(i);
    const std::string item = name + "[" + std::to_string(i) + "]";
    std::string kind = "isokinetic";
    if (list[i].IsMap() && dyn.IsDefined()) {
      for (const auto& kv : list[i])
        if (kv.first.as<std::string>() != "file" && kv.first.as<std::string>() != "kind")
          throw InputError(field(subj, item + "." + kv.first.as<std::string>()) + ": unknown key (use file, kind)");
      if (list[i]["kind"]) kind = list[i]["kind"].as<std::string>();
    }
    const std::string file_key = list[i].IsMap() ? key + ".file" : key;
    const std::string path = subj.input_path(file_key);
    if (files) files->push_back({file_key, path});
    if (mot.IsDefined()) {
      job.inverse_dynamics.push_back(path);
      continue;
    }
    const auto k = kind == "isometric" ? identify::SessionKind::Isometric
                   : kind == "passive" ? identify::SessionKind::Passive
                                       : identify::SessionKind::Isokinetic;
    if (kind != "isokinetic" && k == identify::SessionKind::Isokinetic)
      throw InputError(field(subj, item + ".kind") + ": '" + kind + "': choose isokinetic, isometric or passive");
    job.sessions.push_back({path, k, ch});
  }
  if (const std::string m = job.validate(); !m.empty()) throw InputError(field(subj, "") + ": " + m);
  return job;
}

StepInputs declare(const SubjectFile& subj) {
  StepInputs in;
  job_of(subj, &in.files);
  // The cache key: every setting as written (file contents enter through the
  // inputs, not their names) and what the priors are scaled by.
  in.settings = {
      {"mass_kg", subj.mass_kg}, {"stature_m", subj.stature_m}, {"sex", subj.sex == Sex::Male ? "male" : "female"}};
  for (const auto& key : kKeys)  // provenance is a note for the report, not a setting of the fit
    if (key != "dynamometer" && key != "inverse_dynamics" && key != "provenance")
      in.settings[key] = subj.canonical(std::string(kSection) + "." + key);
  if (from_motion_step(subj)) in.settings["inverse_dynamics"] = "motion";  // its files enter as the upstream digest
  const YAML::Node dyn = subj.node(std::string(kSection) + ".dynamometer");
  for (std::size_t i = 0; dyn.IsSequence() && i < dyn.size(); ++i)
    in.settings["kinds"].push_back(dyn[i].IsMap() && dyn[i]["kind"] ? dyn[i]["kind"].as<std::string>() : "isokinetic");
  return in;
}

}  // namespace

Step identify_step() {
  Step s;
  s.name = "muscle_identification";
  s.title = "identify the subject's torque-muscle pair (Ceres fit to dynamometer or inverse-dynamics data)";
  s.wanted = [](const SubjectFile& subj) { return subj.has(kSection); };
  s.wanted_key = kSection;
  s.after = {"motion"};
  s.declare = declare;
  s.run = [](StepContext& ctx) {
    const bool motion = from_motion_step(ctx.subject);
    const identify::IdentificationJob job =
        job_of(ctx.subject, nullptr, motion ? motion_step_trials(ctx) : std::vector<std::string>{});
    // Outputs and messages name the files as the subject file spells them, so a
    // copied subject folder gives byte-identical results.
    std::vector<std::pair<std::string, std::string>> written;
    for (const auto& f : ctx.inputs.files) written.emplace_back(f.path, ctx.subject.node(f.key).as<std::string>());
    if (motion) written.emplace_back(ctx.upstream("motion", ""), "motion/");
    auto as_written = [&](std::string text) {
      for (const auto& [resolved, rel] : written)
        for (auto at = text.find(resolved); at != std::string::npos; at = text.find(resolved, at + rel.size()))
          text.replace(at, resolved.size(), rel);
      return text;
    };
    const identify::IdentificationOutput out = identify::run_identification(
        ctx.subject.description, job, [&](const std::string& line) { ctx.progress(as_written(line)); });
    for (const auto& w : out.warnings) ctx.warning(as_written(w));
    for (const auto& [name, content] : out.files) ctx.write(name, as_written(content));
    for (const auto& l : out.lines) ctx.progress(l);
  };
  return s;
}

}  // namespace bodytwin::pipeline
