// The exoskeleton step: a study of `bodytwin optimize-exo` on the exported
// personalised model and its muscle set, by the same code path: the task
// predicted without and with a device whose design values are optimised for
// this person. Tasks: the stoop-lifting study (predict/lifting_study.hpp) and
// the walking study (predict/walking_study.hpp).
//
// Subject file (all keys but `task` optional):
//   exoskeleton:
//     task: lifting            # or walking (one periodic step, then the stride)
//     model_detail: spine      # lifting: the 2-DoF spine lifter (predict/lifting.hpp),
//                              # or whole-body, the study's 12-DoF body
//                              # (predict/whole_body_lifting.hpp)
//     device: back-spring      # a catalogue device (devices/catalogue.hpp) that
//                              # fits the task's joints; default back-spring for
//                              # the spine lifter, hip-motor for the whole body,
//                              # ankle-spring for walking
//     box_mass_kg: 15          # lifting: [kg], 0 to 100
//     intervals: [15, 12, 15]  # lifting: shooting intervals of bend, pause, lift;
//                              # walking: [20, 6] of single, double support
//     speed_m_per_s: 1.2       # walking: average forward speed [m/s], 0.3 to 2.5
//     tolerance: 1.0e-6        # IPOPT tolerance and constraint tolerance
//     max_time_s: 600          # wall-time limit per solve [s]
//     attachment: rigid        # spine lifting: or compliant, the trunk frame on a strap
//     cuff_stiffness_N_per_m: 3000              # compliant only; defaults and
//     cuff_rotational_stiffness_Nm_per_rad: 240 # their sources in devices/catalogue.hpp
//   (the strap is quasi-static: no damping keys, its damping would have no effect)
// Outputs (OUTDIR/exoskeleton/): the files of the study —
// trajectories_{no_exo,exo}.csv, solver_{no_exo,exo}.json, design.json, and
// lifting: lumbar_moment.svg, interaction.svg, activations_{no_exo,exo}.svg;
// walking: ankle_figure2_{no_exo,exo}.svg, ankle_moment.svg.
// A solve IPOPT does not report as converged fails the step (no design is
// presented as optimal that the solver did not find).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>

#include "apps/pipeline/steps.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "devices/catalogue.hpp"
#include "model/muscle_set.hpp"
#include "model/urdf.hpp"
#include "predict/lifting_study.hpp"
#include "predict/walking_study.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

/// The value at `key` (dotted, under exoskeleton.) or `fallback`; InputError
/// naming the subject file and key when it is not a number (in [lo, hi]).
double number_at(const SubjectFile& subj, const std::string& key, double fallback, double lo = -HUGE_VAL,
                 double hi = HUGE_VAL, const std::string& unit = "") {
  const YAML::Node n = subj.node(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  double v = NAN;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
  }
  const std::string where = subj.path + ": " + key + ": '" + subj.canonical(key) + "' ";
  if (!std::isfinite(v)) throw InputError(where + "is not a number");
  if (!(v >= lo && v <= hi))
    throw InputError(where + "is outside [" + format_number(lo) + ", " + format_number(hi) + "]" + unit);
  return v;
}

std::string text_at(const SubjectFile& subj, const std::string& key, const std::string& fallback,
                    const std::vector<std::string>& allowed) {
  const YAML::Node n = subj.node(key);
  if (!n.IsDefined() || n.IsNull()) return fallback;
  const std::string v = n.IsScalar() ? n.as<std::string>() : "";
  for (const auto& a : allowed)
    if (v == a) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  throw InputError(subj.path + ": " + key + ": '" + subj.canonical(key) + "' is not available; use one of: " + list);
}

/// Subject-file keys (under exoskeleton.) of the strap's values, with the device's defaults.
std::vector<std::pair<std::string, double>> cuff_keys(const devices::DeviceDescription& o) {
  return {{"cuff_stiffness_N_per_m", o.cuff_stiffness},
          {"cuff_rotational_stiffness_Nm_per_rad", o.cuff_rotational_stiffness}};
}

/// Strap damping keys of earlier versions, refused with their own message: the
/// strap is quasi-static (predict/lifting.hpp), so damping would have no effect.
const std::vector<std::string> kRemovedCuffKeys = {"cuff_damping_Ns_per_m", "cuff_rotational_damping_Nms_per_rad"};

/// Refuses a key of the exoskeleton section that no setting reads: a typo such
/// as `box_mass: 40` would otherwise leave the 15 kg default in silence.
void refuse_unknown_keys(const SubjectFile& subj, const devices::DeviceDescription& defaults) {
  std::vector<std::string> known = {"task",      "device",     "box_mass_kg", "intervals",   "speed_m_per_s",
                                    "tolerance", "max_time_s", "attachment",  "model_detail"};
  for (const auto& kv : cuff_keys(defaults)) known.push_back(kv.first);
  for (const auto& kv : subj.node("exoskeleton")) {
    const std::string key = kv.first.as<std::string>();
    const auto listed = [&](const std::vector<std::string>& keys) {
      return std::find(keys.begin(), keys.end(), key) != keys.end();
    };
    if (listed(known) || listed(kRemovedCuffKeys)) continue;
    std::string all;
    for (const auto& k : known) all += (all.empty() ? "" : ", ") + k;
    throw InputError(subj.path + ": exoskeleton." + key + ": unknown key (use " + all + ")");
  }
}

/// The lifting task's options from the step's settings (declare's output).
predict::LiftingOptions lifting_options(const json& settings) {
  predict::LiftingOptions lo;
  lo.box_mass = settings["box_mass_kg"];
  for (int k = 0; k < 3; ++k) lo.intervals[k] = settings["intervals"][k];
  return lo;
}

/// The device from the step's settings.
devices::DeviceDescription device_description(const json& settings) {
  devices::DeviceDescription d = devices::describe(settings["device"].get<std::string>());
  if (!settings.contains("attachment")) return d;  // rigid
  devices::parse_attachment(settings["attachment"].get<std::string>(), d.attachment);
  d.cuff_stiffness = settings["cuff_stiffness_N_per_m"];
  d.cuff_rotational_stiffness = settings["cuff_rotational_stiffness_Nm_per_rad"];
  return d;
}

/// A key of the other task, refused by name (a walking study with
/// box_mass_kg would otherwise ignore it in silence).
void refuse_other_task_keys(const SubjectFile& subj, const std::string& task) {
  const std::vector<std::string> lifting_only = {"box_mass_kg", "attachment", "model_detail", "cuff_stiffness_N_per_m",
                                                 "cuff_rotational_stiffness_Nm_per_rad"};
  const std::vector<std::string> walking_only = {"speed_m_per_s"};
  for (const auto& key : task == "walking" ? lifting_only : walking_only)
    if (subj.has("exoskeleton." + key))
      throw InputError(subj.path + ": exoskeleton." + key + ": only the " +
                       (task == "walking" ? "lifting" : "walking") +
                       " task reads it; remove it or set task: " + (task == "walking" ? "lifting" : "walking"));
}

/// exoskeleton.intervals as whole numbers (NaN where one is not a number).
std::vector<double> interval_counts(const SubjectFile& subj) {
  std::vector<double> counts;
  const YAML::Node n = subj.node("exoskeleton.intervals");
  for (size_t k = 0; n.IsSequence() && k < n.size(); ++k) {
    double v = NAN;  // not a number: the task's check names it
    try {
      v = n[k].as<double>();
    } catch (const YAML::Exception&) {
    }
    counts.push_back(v);
  }
  return counts;
}

/// The walking study's settings: device, intervals and speed.
void declare_walking(const SubjectFile& subj, json& settings) {
  settings["device"] =
      text_at(subj, "exoskeleton.device", "ankle-spring", devices::devices_fitting(predict::walking_dofs()));
  std::array<int, 2> intervals = predict::WalkingOptions{}.intervals;
  if (const YAML::Node n = subj.node("exoskeleton.intervals"); n.IsDefined() && !n.IsNull())
    if (const std::string bad = predict::walking_intervals(interval_counts(subj), intervals); !bad.empty())
      throw InputError(subj.path + ": exoskeleton.intervals: '" + subj.canonical("exoskeleton.intervals") +
                       "': " + bad + ", e.g. [20, 6]");
  settings["intervals"] = intervals;
  settings["speed_m_per_s"] = number_at(subj, "exoskeleton.speed_m_per_s", predict::WalkingOptions{}.speed, 0.3, 2.5,
                                        " m/s; give the walking speed in m/s");
  if (const std::string bad = devices::describe(settings["device"].get<std::string>()).validate({}); !bad.empty())
    throw InputError(subj.path + ": exoskeleton.device: " + bad);
}

/// Runs the walking study of the step's settings; false (with the reason) if a solve failed.
predict::WalkingStudySummary run_walking(StepContext& ctx, const Model& model, const MuscleSet& muscles) {
  const json& set = ctx.inputs.settings;
  predict::WalkingStudyOptions o;
  o.device = devices::describe(set["device"].get<std::string>());
  for (int k = 0; k < 2; ++k) o.walking.intervals[k] = set["intervals"][k];
  o.walking.speed = set["speed_m_per_s"];
  o.solver.tolerance = o.solver.constraint_tolerance = set["tolerance"];
  o.solver.max_wall_time = set["max_time_s"];
  return predict::run_walking_study(model, muscles, o, ctx.output(""),
                                    [&](const std::string& line) { ctx.progress(line); });
}

}  // namespace

Step exoskeleton_step() {
  Step s;
  s.name = "exoskeleton";
  s.title = "predict lifting or walking with and without an exoskeleton and optimise its design values";
  s.after = {"export"};
  s.mem_mb = 1000;
  s.minutes = 30;
  s.wanted = [](const SubjectFile& subj) { return subj.has("exoskeleton"); };
  s.wanted_key = "exoskeleton";
  s.declare = [](const SubjectFile& subj) {
    if (!subj.node("exoskeleton").IsMap())
      throw InputError(subj.path + ": exoskeleton: give a map with at least 'task: lifting' or 'task: walking'");
    const devices::DeviceDescription defaults = devices::describe("back-spring");
    refuse_unknown_keys(subj, defaults);
    StepInputs in;
    const std::string task = text_at(subj, "exoskeleton.task", "lifting", {"lifting", "walking"});
    refuse_other_task_keys(subj, task);
    in.settings["task"] = task;
    in.settings["tolerance"] = number_at(subj, "exoskeleton.tolerance", 1e-6, 1e-12, 1e-2, "");
    in.settings["max_time_s"] = number_at(subj, "exoskeleton.max_time_s", 600.0, 1.0, 86400.0, " s");
    if (task == "walking") {
      declare_walking(subj, in.settings);
      return in;
    }
    const std::string detail = text_at(subj, "exoskeleton.model_detail", "spine", {"spine", "whole-body"});
    const bool spine = detail == "spine";
    // Only the whole-body lifter adds the key (so a spine study's cache key is what it was).
    if (!spine) in.settings["model_detail"] = detail;
    in.settings["device"] =
        text_at(subj, "exoskeleton.device", spine ? "back-spring" : "hip-motor",
                devices::devices_fitting(spine ? predict::lifting_dofs() : predict::whole_body_lifting_dofs()));
    in.settings["box_mass_kg"] = number_at(subj, "exoskeleton.box_mass_kg", 15.0);
    std::array<int, 3> intervals{15, 12, 15};
    if (const YAML::Node n = subj.node("exoskeleton.intervals"); n.IsDefined() && !n.IsNull()) {
      if (const std::string bad = predict::lifting_intervals(interval_counts(subj), intervals); !bad.empty())
        throw InputError(subj.path + ": exoskeleton.intervals: '" + subj.canonical("exoskeleton.intervals") +
                         "': " + bad);
    }
    in.settings["intervals"] = intervals;
    // Only a compliant attachment adds settings (so a rigid study's cache key is what it was).
    const bool compliant = text_at(subj, "exoskeleton.attachment", "rigid", {"rigid", "compliant"}) == "compliant";
    if (compliant && !spine)
      throw InputError(subj.path +
                       ": exoskeleton.attachment: compliant is modelled by the spine lifter only; add "
                       "'model_detail: spine' (with device back-spring) or use rigid");
    if (compliant) in.settings["attachment"] = "compliant";
    for (const std::string& key : kRemovedCuffKeys)
      if (subj.has("exoskeleton." + key))
        throw InputError(subj.path + ": exoskeleton." + key +
                         ": the strap is quasi-static (predict/lifting.hpp), damping has no effect; remove the key");
    for (const auto& [key, fallback] : cuff_keys(defaults)) {
      if (!compliant && subj.has("exoskeleton." + key))
        throw InputError(subj.path + ": exoskeleton." + key + ": the strap's values need 'attachment: compliant'");
      if (compliant) in.settings[key] = number_at(subj, "exoskeleton." + key, fallback);
    }
    const predict::LiftingOptions lo = lifting_options(in.settings);
    if (const std::string bad =
            lo.validate({{"box_mass", "exoskeleton.box_mass_kg"}, {"intervals", "exoskeleton.intervals"}});
        !bad.empty())
      throw InputError(subj.path + ": " + bad);
    std::map<std::string, std::string> names = {{"type", "exoskeleton.device"},
                                                {"attachment", "exoskeleton.attachment"}};
    for (const auto& [key, fallback] : cuff_keys(defaults))
      names[key.substr(0, key.find("_N"))] = "exoskeleton." + key;  // cuff_stiffness_N_per_m -> cuff_stiffness
    if (const std::string bad = device_description(in.settings).validate(names); !bad.empty())
      throw InputError(subj.path + ": " + bad);
    return in;
  };
  s.run = [](StepContext& ctx) {
    const json& set = ctx.inputs.settings;
    const Model model = load_urdf(ctx.upstream("export", "model.urdf"));
    const std::string muscle_file = ctx.upstream("export", "model.muscles.json");
    if (!std::filesystem::exists(muscle_file))
      throw InputError(ctx.subject.path + ": exoskeleton: needs the muscles step's muscle set (" + muscle_file + ")");
    const MuscleSet muscles = load_muscle_set(muscle_file);
    if (set["task"] == "walking") {
      const predict::WalkingStudySummary r = run_walking(ctx, model, muscles);
      if (!r.converged)
        throw NumericalError(
            "exoskeleton: a walking solve did not converge (" + r.failure + "); in " + ctx.subject.path +
            " try exoskeleton.intervals [20, 6] (the default; coarser walking grids need more iterations) or a "
            "larger exoskeleton.max_time_s");
      return;
    }
    predict::LiftingStudyOptions o;
    o.detail = set.contains("model_detail") ? predict::LiftingDetail::WholeBody : predict::LiftingDetail::Spine;
    const predict::LiftingOptions lo = lifting_options(set);
    o.set_box_and_grid(lo.box_mass, lo.intervals);
    o.device = device_description(set);
    o.solver.tolerance = o.solver.constraint_tolerance = set["tolerance"];
    o.solver.max_wall_time = set["max_time_s"];
    // No per-iteration lines: `bodytwin run` shows one line per solve and its summary.
    const predict::LiftingStudySummary r = predict::run_lifting_study(
        model, muscles, o, ctx.output(""), [&](const std::string& line) { ctx.progress(line); });
    if (!r.converged)
      throw NumericalError("exoskeleton: a lifting solve did not converge (" + r.failure + "); in " + ctx.subject.path +
                           " try exoskeleton.intervals [15, 12, 15] (the default) or a larger exoskeleton.max_time_s");
  };
  return s;
}

}  // namespace bodytwin::pipeline
