// `bodytwin optimize-exo`: predict a lifting motion (predict/lifting_study.hpp) or a
// walking step (predict/walking_study.hpp) of the subject with and without an
// exoskeleton of the catalogue (devices/catalogue.hpp) and optimise the
// device's springs, writing trajectories, the design, plots and solver reports.
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "apps/command_registry.hpp"
#include "apps/task_flags.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "devices/catalogue.hpp"
#include "model/muscle_set.hpp"
#include "model/urdf.hpp"
#include "predict/lifting_study.hpp"
#include "predict/walking_study.hpp"

#include <filesystem>

namespace bodytwin::app {
namespace {

/// The device of a task when --exo is not given.
const char* default_exo(const std::string& task) { return task == "walking" ? "ankle-spring" : "back-spring"; }

/// "15,12,15": a task's default shooting intervals as --intervals takes them.
template <std::size_t N>
std::string intervals_text(const std::array<int, N>& intervals) {
  std::string s;
  for (const int n : intervals) s += (s.empty() ? "" : ",") + std::to_string(n);
  return s;
}

struct OptimizeExoOptions {
  std::string model, muscles, task = "lifting", exo = default_exo("lifting"), out;
  double box_mass = 15.0;
  std::string attachment = "rigid";
  devices::DeviceDescription cuff;  // only the cuff_* values: the documented defaults
  bool cuff_given = false;          // a --cuff-* flag was given
  std::string intervals =
      intervals_text(predict::LiftingOptions{}.intervals);  // lifting; walking reads it only when given
  SolverFlags solver;                                       // per solve
  double speed = 1.2;                                       // [m/s] walking only
  std::string model_detail = "spine";                       // lifting: spine or whole-body
  bool intervals_given = false;                             // --intervals on the command line (else the task's default)
};

/// `--task walking --exo ankle-spring`: predict/walking_study.hpp.
/// The studies' lines ("solving ...", each solve's summary) on stderr.
Progress study_progress() {
  return [](const std::string& line) { std::cerr << "optimize-exo: " << line << "\n"; };
}

/// The device of --exo on `task`'s model, with the strap's flags (lifting's back spring only).
devices::DeviceDescription device(const OptimizeExoOptions& o) {
  const std::vector<std::string> fitting =
      devices::devices_fitting(o.task == "walking"              ? predict::walking_dofs()
                               : o.model_detail == "whole-body" ? predict::whole_body_lifting_dofs()
                                                                : predict::lifting_dofs());
  if (std::find(fitting.begin(), fitting.end(), o.exo) == fitting.end()) {
    std::string list;
    for (const auto& n : fitting) list += (list.empty() ? "" : ", ") + n;
    throw InputError("--exo: " + o.exo + " spans joints the " + o.task +
                     (o.task == "lifting" ? " (" + o.model_detail + ")" : std::string()) +
                     " task's model does not move; use " + list);
  }
  devices::DeviceDescription d = devices::describe(o.exo);
  if (!devices::parse_attachment(o.attachment, d.attachment))
    throw InputError("--attachment: '" + o.attachment + "' is not available; use rigid or compliant");
  if (d.attachment == devices::Attachment::Compliant && o.task == "lifting" && o.model_detail != "spine")
    throw InputError(
        "--attachment: compliant is modelled by the spine lifter only; add --model-detail spine "
        "(with --exo back-spring) or use rigid");
  if (o.cuff_given && d.attachment == devices::Attachment::Rigid)
    throw InputError("--cuff-*: the strap's values need --attachment compliant");
  d.cuff_stiffness = o.cuff.cuff_stiffness;
  d.cuff_rotational_stiffness = o.cuff.cuff_rotational_stiffness;
  if (const std::string bad = d.validate({{"type", "--exo"},
                                          {"attachment", "--attachment"},
                                          {"cuff_stiffness", "--cuff-stiffness"},
                                          {"cuff_rotational_stiffness", "--cuff-rotational-stiffness"}});
      !bad.empty())
    throw InputError(bad);
  return d;
}

void run_walking(const OptimizeExoOptions& o) {
  predict::WalkingStudyOptions study;
  study.device = device(o);
  if (o.intervals_given) {
    const std::vector<double> iv = parse_number_list(o.intervals, "--intervals");
    if (const std::string bad = predict::walking_intervals(iv, study.walking.intervals); !bad.empty())
      throw InputError("--intervals: " + bad + ", e.g. 20,6; got '" + o.intervals + "'");
  }
  if (!(o.speed >= 0.3 && o.speed <= 2.5))
    throw InputError("--speed: " + format_number(o.speed) +
                     " m/s is outside [0.3, 2.5]; give the walking speed in m/s");
  study.walking.speed = o.speed;
  apply_solver_flags(o.solver, "optimize-exo", study.solver);
  std::vector<std::string> warnings;
  const Model subject = load_urdf(o.model, {}, &warnings);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  const MuscleSet set = load_muscle_set(o.muscles);
  ensure_directory(o.out);
  const predict::WalkingStudySummary r = predict::run_walking_study(subject, set, study, o.out, study_progress());
  std::cout << r.design["report"].dump(2) << "\n";
  if (!r.converged)
    throw NumericalError("optimize-exo: a solve did not converge (" + r.failure + "); see " + o.out +
                         "/solver_*.json; try the default --intervals 20,6 (coarser walking grids need more "
                         "iterations, not fewer) or a larger --max-time");
}

void run(const OptimizeExoOptions& o) {
  check_output_folder(o.out);  // -o FILE is refused before the work, not after it
  if (o.task == "walking") return run_walking(o);
  predict::LiftingStudyOptions study;
  if (!predict::parse_lifting_detail(o.model_detail, study.detail))
    throw InputError("--model-detail: '" + o.model_detail + "' is not a lifter; use whole-body or spine");
  study.device = device(o);
  std::array<int, 3> intervals{};
  if (const std::string bad = predict::lifting_intervals(parse_number_list(o.intervals, "--intervals"), intervals);
      !bad.empty())
    throw InputError("--intervals: " + bad);
  study.set_box_and_grid(o.box_mass, intervals);
  if (const std::string bad = study.lifting.validate({{"box_mass", "--box-mass"}, {"intervals", "--intervals"}});
      !bad.empty())
    throw InputError(bad);
  std::vector<std::string> warnings;
  const Model subject = load_urdf(o.model, {}, &warnings);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  const MuscleSet set = load_muscle_set(o.muscles);
  apply_solver_flags(o.solver, "optimize-exo", study.solver);
  ensure_directory(o.out);
  const predict::LiftingStudySummary r = predict::run_lifting_study(subject, set, study, o.out, study_progress());
  std::cout << r.design["report"].dump(2) << "\n";
  if (!r.converged)
    throw NumericalError("optimize-exo: a solve did not converge (" + r.failure + "); see " + o.out +
                         "/solver_*.json; try the default --intervals 15,12,15 or a larger --max-time");
}

void setup(CLI::App& app) {
  auto o = std::make_shared<OptimizeExoOptions>();
  CLI::App* c = app.add_subcommand("optimize-exo",
                                   "Predict lifting or walking with and without an exoskeleton (back spring or ankle "
                                   "springs) and optimise its spring");
  add_subject_flags(*c, o->model, o->muscles);
  c->add_option("--task", o->task,
                "task: lifting (stoop lift, 3 stages bend/pause/lift) or walking (one periodic step: single "
                "support, heel strike, double support)")
      ->check(CLI::IsMember({"lifting", "walking"}))
      ->capture_default_str();
  std::string devices_help;
  std::vector<std::string> device_names;
  for (const auto& t : devices::device_catalogue()) {
    devices_help += "; " + t.name + ": " + t.summary;
    device_names.push_back(t.name);
  }
  c->add_option("--exo", o->exo,
                "device of the catalogue, fitting the task's joints (default: " + std::string(default_exo("lifting")) +
                    " for lifting, hip-motor with --model-detail whole-body, " + default_exo("walking") +
                    " for walking); its springs' stiffness and rest "
                    "angle are optimised" +
                    devices_help)
      ->check(CLI::IsMember(device_names));
  c->add_option("--model-detail", o->model_detail,
                "lifting: spine (lumbar and thoracic only, pelvis locked: fast; back-spring, also with "
                "--attachment compliant) or whole-body (the study's 12 sagittal DoFs, feet on the ground, 18 "
                "muscles; hip-motor, hip-spring, back-spring; about 2-6 min per solve at 15,12,15)")
      ->check(CLI::IsMember({"whole-body", "spine"}))
      ->capture_default_str();
  c->add_option("--box-mass", o->box_mass, "box mass [kg], 0 to 100")->capture_default_str();
  c->add_option("--attachment", o->attachment,
                "how the device's trunk frame sits on the trunk: rigid, or compliant (a quasi-static strap: "
                "springs in series with the back spring, its force, moment and deflection are outputs)")
      ->capture_default_str();
  const std::vector<std::tuple<const char*, double*, const char*>> cuff_flags = {
      {"--cuff-stiffness", &o->cuff.cuff_stiffness,
       "compliant strap stiffness along the trunk's x and z [N/m] (sets the reported slides)"},
      {"--cuff-rotational-stiffness", &o->cuff.cuff_rotational_stiffness,
       "compliant strap stiffness about the trunk's y [N·m/rad] (in series with the back spring)"}};
  for (const auto& [flag, value, help] : cuff_flags)
    c->add_option(flag, *value, help)->capture_default_str()->each([o](const std::string&) { o->cuff_given = true; });
  c->add_option("--intervals", o->intervals,
                "shooting intervals: bend,pause,lift for lifting, single,double support for walking (default: " +
                    intervals_text(predict::LiftingOptions{}.intervals) + " for lifting, " +
                    intervals_text(predict::WalkingOptions{}.intervals) + " for walking)");
  c->add_option("--speed", o->speed, "walking: average forward speed [m/s], 0.3 to 2.5")->capture_default_str();
  add_solver_flags(*c, o->solver, " per solve");
  c->add_option("-o,--output", o->out, "output folder")->required();
  c->footer(
      "Writes OUT/trajectories_{no_exo,exo}.csv (stage,time,states [rad, rad/s], activations,\n"
      "outputs: moments [N·m], interaction force [N]), OUT/solver_{no_exo,exo}.json (IPOPT status,\n"
      "iterations, diagnosis), OUT/design.json (exo design values, peak/cumulative lumbar moments),\n"
      "OUT/lumbar_moment.svg, interaction.svg, activations_{no_exo,exo}.svg. Exits 1 if a solve fails;\n"
      "a failed solve without the exo stops the study (the exo solve is not attempted).\n"
      "Moments are net internal moments, positive in their DoF's direction: lumbar_moment_Nm and\n"
      "thoracic_moment_Nm + flexion; lumbar_extension_moment_Nm is -lumbar_moment_Nm, + extension, as\n"
      "lifting studies report L5/S1 (the design's peaks are of it); ankle_moment_{r,l}_Nm are +\n"
      "dorsiflexion, and the walking figures plot their negative (+ plantarflexion, the clinical way).\n"
      "--attachment compliant puts the trunk frame on a quasi-static strap (defaults 3000 N/m, 240 N·m/rad;\n"
      "sources in devices/catalogue.hpp; no damping: it has no effect on a quasi-static strap): its force [N],\n"
      "moment [N·m] and deflection [m, rad] are the trunk_cuff_* columns, peak_strap_* in design.json.\n"
      "Each device part reports under its own name: <spring>_torque_Nm (e.g. back_spring_torque_Nm,\n"
      "ankle_spring_r_torque_Nm), <segment>_fx_N/_fz_N/_my_Nm (lifting; e.g. exo_trunk_frame_fx_N), and\n"
      "their peaks under report.exo.device_peaks in design.json.\n"
      "Example:\n"
      "  bodytwin optimize-exo --model out/walking5/model.urdf --muscles out/walking5/model.muscles.json \\\n"
      "      --task lifting --exo back-spring --box-mass 15 -o out/exo\n"
      "  bodytwin optimize-exo --model out/walking5/model.urdf --muscles out/walking5/model.muscles.json \\\n"
      "      --attachment compliant --cuff-stiffness 5000 -o out/exo_strap\n"
      "Walking (--task walking --exo ankle-spring) writes the same trajectories/solver/design files\n"
      "(design: ankle spring stiffness [N·m/rad], rest angle [rad], peak ankle moments [N·m]) and\n"
      "OUT/ankle_figure2_{no_exo,exo}.svg, ankle_moment.svg (predict/walking_study.hpp):\n"
      "  bodytwin optimize-exo --model out/walking5/model.urdf --muscles out/walking5/model.muscles.json \\\n"
      "      --task walking --exo ankle-spring --speed 1.2 -o out/walk\n"
      "  bodytwin optimize-exo --model out/walking5/model.urdf --muscles out/walking5/model.muscles.json \\\n"
      "      --task walking --exo hip-spring -o out/walk_hip");
  c->callback([o, c] {
    o->intervals_given = c->count("--intervals") > 0;
    if (c->count("--exo") == 0)
      o->exo = o->task == "lifting" && o->model_detail == "whole-body" ? "hip-motor" : default_exo(o->task);
    run(*o);
  });
}

const bool registered = register_command("optimize-exo", &setup);

}  // namespace
}  // namespace bodytwin::app
