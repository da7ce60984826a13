// `bodytwin muscle eval`, `bodytwin muscle plot` and `bodytwin muscle set`.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command_registry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "model/muscle_plot.hpp"
#include "model/muscle_set.hpp"
#include "model/torque_muscle_data.hpp"
#include "model/urdf.hpp"

namespace bodytwin::app {
namespace {

/// Which muscle to look at: from a data set (scaled to a subject) or from a
/// saved muscle file, with optional sign/offset overrides.
struct MuscleChoice {
  std::string set = "anderson2007";
  std::string muscle;
  std::string from;  // muscle JSON file; overrides --set
  // The subject, with the full-body set's defaults and checks (one place for both).
  FullBodyMuscleOptions subject;
  double offset = 0.0;
  int angle_sign = 1, torque_sign = 0;  // 0 = the muscle's own
  CLI::Option* offset_opt = nullptr;
  CLI::Option* angle_sign_opt = nullptr;
};

/// --mass / --height, shared by `eval`, `plot` and `set`.
void add_subject_options(CLI::App* c, FullBodyMuscleOptions& o) {
  c->add_option("--mass", o.mass_kg, "subject mass [kg] (scales anderson2007)")->capture_default_str();
  c->add_option("--height", o.height_m, "subject height [m] (scales anderson2007)")->capture_default_str();
}

void add_choice_options(CLI::App* c, MuscleChoice& o) {
  c->add_option("--set", o.set, "data set: anderson2007 (young males), gymnast, lifting2017, unit")
      ->capture_default_str();
  c->add_option("--muscle", o.muscle,
                "muscle of the set (e.g. hip_extension) or of --from (e.g. hip_flexion_r.extensor)")
      ->required();
  c->add_option("--from", o.from, "take the muscle from this muscle-set JSON file instead of --set")
      ->check(CLI::ExistingFile);
  add_subject_options(c, o.subject);
  o.offset_opt = c->add_option("--offset", o.offset, "angle offset q0 [rad]: fiber angle = angle_sign*(q - q0)");
  o.angle_sign_opt = c->add_option("--angle-sign", o.angle_sign, "angle sign +1 or -1")->check(CLI::IsMember({1, -1}));
  c->add_option("--torque-sign", o.torque_sign,
                "torque sign +1 or -1 (joint torque = sign*fiber torque; default: the muscle's own, extensors -1)")
      ->check(CLI::IsMember({1, -1}));
}

TorqueMuscle chosen_muscle(const MuscleChoice& o) {
  TorqueMuscleParams p;
  if (!o.from.empty()) {
    const MuscleSet set = load_muscle_set(o.from);
    const int i = set.index(o.muscle);
    if (i < 0) throw InputError("--muscle: '" + o.muscle + "' is not in " + o.from + "; see its \"muscles\" names");
    p = set.muscles[i].params();
  } else {
    if (const std::string err = o.subject.validate(); !err.empty()) throw InputError(err);
    p = muscle_from_data_set(o.set, o.muscle, o.subject.mass_kg, o.subject.height_m);
  }
  if (o.offset_opt->count()) p.angle_offset = o.offset;
  if (o.angle_sign_opt->count()) p.angle_sign = o.angle_sign;
  if (o.torque_sign != 0) p.torque_sign = o.torque_sign;
  return TorqueMuscle(p);
}

struct EvalOptions {
  MuscleChoice choice;
  double q = 0, qdot = 0, activation = 1;
  double torque = 0;
  CLI::Option* torque_opt = nullptr;
};

void run_eval(const EvalOptions& o) {
  // CLI11 reads "nan" and "inf" as numbers: refuse them here, with the unit.
  const auto finite = [](const char* flag, double value, const char* unit) {
    if (!std::isfinite(value)) throw InputError(std::string(flag) + ": give a finite number [" + unit + "]");
  };
  finite("--q", o.q, "rad");
  finite("--qdot", o.qdot, "rad/s");
  finite("--torque", o.torque, "N*m");
  if (!(o.activation >= 0 && o.activation <= 1))
    throw InputError("--activation: " + format_number(o.activation) + " is outside [0, 1]");
  const TorqueMuscle m = chosen_muscle(o.choice);
  const TorqueMuscleEval e = m.evaluate(o.q, o.qdot, o.activation);
  nlohmann::json j;
  j["muscle"] = m.name();
  j["source"] = m.params().source;
  j["q_rad"] = o.q;
  j["qdot_rad_s"] = o.qdot;
  j["activation"] = o.activation;
  j["joint_torque"] = e.joint_torque;
  j["fiber_torque"] = e.fiber_torque;
  j["ta"] = e.ta;
  j["tv"] = e.tv;
  j["tp"] = e.tp;
  j["tau_iso"] = m.params().tau_iso;
  j["omega_max"] = m.params().omega_max;
  j["fiber_angle_rad"] = e.fiber_angle;
  j["omega_norm"] = e.omega_norm;
  j["dtau_dq"] = e.dtau_dq;
  j["dtau_dqdot"] = e.dtau_dqdot;
  j["dtau_da"] = e.dtau_da;
  if (o.torque_opt->count()) {
    const ActivationForTorque inv = m.activation_for_torque(o.torque, o.q, o.qdot);
    j["inverse"] = {{"torque", o.torque},
                    {"activation", inv.valid ? nlohmann::json(inv.activation) : nlohmann::json(nullptr)},
                    {"valid", inv.valid},
                    {"feasible", inv.feasible}};
  }
  std::cout << j.dump(2) << "\n";
}

struct PlotOptions {
  MuscleChoice choice;
  std::string output;
};

void run_plot(const PlotOptions& o) {
  const TorqueMuscle m = chosen_muscle(o.choice);
  write_file_atomic(o.output, muscle_curves_svg(m),
                    o.choice.from.empty() ? std::vector<std::string>{} : std::vector<std::string>{o.choice.from});
  std::cerr << "bodytwin: wrote " << o.output << "\n";
}

struct SetOptions {
  FullBodyMuscleOptions full;
  std::string output;
  std::string urdf;
  bool mass_given = false, height_given = false;  // --mass / --height on the command line
};

/// `v` as a help text or message shows it: 75, 1.75, 81.68.
std::string number_text(double v) { return format_significant(v, 6); }

/// The subject of a set made for `model`: its total mass unless --mass is
/// given; the height only from --height, since a URDF does not record stature.
void take_subject_from_model(const Model& model, SetOptions& o) {
  if (!o.height_given)
    throw InputError("muscle set: --urdf " + o.urdf + " does not record the subject's height; pass --height M" +
                     " (the mass is the model's total mass, " + number_text(model.total_mass()) +
                     " kg, unless --mass KG)");
  if (!o.mass_given) o.full.mass_kg = model.total_mass();
}

void run_set(SetOptions o) {
  std::string out = o.output;
  std::vector<std::string> inputs;
  std::vector<std::string> dofs;
  if (!o.urdf.empty()) {
    const Model model = load_urdf(o.urdf);
    take_subject_from_model(model, o);
    dofs = model.dof_name;
    if (out.empty()) out = muscle_set_path_for_urdf(o.urdf);
    inputs.push_back(o.urdf);
  }
  if (out.empty()) throw InputError("muscle set: give -o FILE.json or --urdf MODEL.urdf (writes MODEL.muscles.json)");
  const MuscleSet set = fullbody_muscle_set(o.full);
  if (!o.urdf.empty()) muscle_dofs(set, dofs);  // every muscle's DoF must exist in the model
  save_muscle_set(set, out, inputs);
  std::cerr << "bodytwin: wrote " << out << " (" << set.size() << " torque muscles, leg data " << o.full.leg_set
            << ", subject " << o.full.mass_kg << " kg" << (o.urdf.empty() || o.mass_given ? "" : " (the model's)")
            << ", " << o.full.height_m << " m)\n";
}

void setup(CLI::App& app) {
  CLI::App& group = command_group(app, "muscle", "Torque muscles: evaluate, plot, build the full-body set");

  auto ev = std::make_shared<EvalOptions>();
  CLI::App* ce = group.add_subcommand("eval", "Evaluate one torque muscle and print JSON");
  add_choice_options(ce, ev->choice);
  ce->add_option("--q", ev->q, "joint angle [rad]")->required();
  ce->add_option("--qdot", ev->qdot, "joint velocity [rad/s]")->capture_default_str();
  ce->add_option("--activation", ev->activation, "activation a (0..1)")->capture_default_str();
  ev->torque_opt =
      ce->add_option("--torque", ev->torque, "also print the activation needed for this joint torque [N*m]");
  ce->footer(
      "Prints JSON: joint_torque and fiber_torque [N*m], ta, tv, tp (normalized curves), tau_iso [N*m],\n"
      "omega_max [rad/s], fiber_angle_rad, omega_norm, dtau_dq, dtau_dqdot, dtau_da (and inverse with --torque).\n"
      "Angles follow Anderson 2007: hip/knee flexion and ankle dorsiflexion positive.\n"
      "Example:\n  bodytwin muscle eval --set anderson2007 --muscle hip_extension --mass 80 --height 1.8 \\\n"
      "      --q 0.9 --qdot -2 --activation 1\n"
      "  bodytwin muscle eval --from out/walking5/model.muscles.json --muscle knee_flexion_r.extensor --q 1 --torque "
      "-100");
  ce->callback([ev] { run_eval(*ev); });

  auto pl = std::make_shared<PlotOptions>();
  CLI::App* cp = group.add_subcommand("plot", "Draw a muscle's active, velocity and passive curves (SVG)");
  add_choice_options(cp, pl->choice);
  cp->add_option("-o,--output", pl->output, "output SVG file")->required();
  cp->footer("Example:\n  bodytwin muscle plot --set gymnast --muscle knee_extension -o out/knee_extension.svg");
  cp->callback([pl] { run_plot(*pl); });

  auto st = std::make_shared<SetOptions>();
  CLI::App* cs = group.add_subcommand("set", "Write the 66-muscle set of the 39-DoF body as JSON");
  cs->add_option("--mass", st->full.mass_kg,
                 "subject mass [kg] (scales anderson2007; default: the --urdf model's total mass, else " +
                     number_text(st->full.mass_kg) + ")");
  cs->add_option("--height", st->full.height_m,
                 "subject height [m] (scales anderson2007; required with --urdf, else default " +
                     number_text(st->full.height_m) + ")");
  cs->add_option("--leg-set", st->full.leg_set, "hip/knee/ankle data: anderson2007 or gymnast")->capture_default_str();
  cs->add_option("--unit-tau-iso", st->full.unit_tau_iso, "tau_iso of DoFs without data [N*m]")->capture_default_str();
  cs->add_option("--unit-omega-max", st->full.unit_omega_max, "omega_max of DoFs without data [rad/s]")
      ->capture_default_str();
  cs->add_option("--tca", st->full.activation.tca, "activation time constant [s]")->capture_default_str();
  cs->add_option("--tcd", st->full.activation.tcd, "deactivation time constant [s]")->capture_default_str();
  cs->add_option("-o,--output", st->output, "output JSON file (default with --urdf: MODEL.muscles.json)");
  cs->add_option("--urdf", st->urdf, "check the DoF names against this model and write next to it")
      ->check(CLI::ExistingFile);
  cs->footer(
      "With --urdf the subject's mass is the model's total mass (--mass overrides it); a URDF does not\n"
      "record stature, so give --height.\n"
      "Example:\n  bodytwin muscle set --mass 80 --height 1.8 -o out/muscles.json\n"
      "  bodytwin muscle set --height 1.77 --urdf out/walking5/model.urdf   # writes out/walking5/model.muscles.json\n"
      "  bodytwin muscle set --height 1.73 --urdf out/stoop1.urdf   # writes out/stoop1.muscles.json");
  cs->callback([st, cs] {
    st->mass_given = cs->count("--mass") > 0;
    st->height_given = cs->count("--height") > 0;
    run_set(*st);
  });
}

const bool registered = register_command("muscle", &setup);

}  // namespace
}  // namespace bodytwin::app
