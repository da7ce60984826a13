// `bodytwin id`: inverse dynamics of an IK motion with the trial's force
// plates (calib/inverse_dynamics.hpp), written as OpenSim storage, the
// identify-muscles CSV and plots of the main joint moments.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command_registry.hpp"
#include "apps/pipeline/motion_outputs.hpp"
#include "calib/inverse_dynamics.hpp"
#include "calib/motion_table.hpp"
#include "calib/plate_table.hpp"
#include "calib/recording.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/urdf.hpp"

namespace bodytwin::app {
namespace {

struct IdCliOptions {
  std::string model, motion, forces, plates, loads, out, opensim_names, gait_cycle;
  double filter_hz = 6.0, plates_offset = 0;
  bool clinical = false;
};

void run(const IdCliOptions& o) {
  check_output_folder(o.out);  // -o FILE is refused before the work, not after it
  calib::IdOptions io;
  io.filter_hz = o.filter_hz;
  if (const std::string bad = io.validate(); !bad.empty()) throw InputError("--filter: " + bad);
  pipeline::OpenSimNames names;
  if (!o.opensim_names.empty()) names = calib::parse_opensim_gait_model(o.opensim_names, "--opensim-names");
  std::vector<std::string> warnings;
  const Model model = load_urdf(o.model, {}, &warnings);
  calib::OpenSimTable motion = calib::read_motion_table(o.motion);
  if (names) motion = calib::from_opensim_names(std::move(motion), *names);
  calib::to_radians(motion, model);
  std::vector<double> time;
  const Eigen::MatrixXd q = pipeline::solved_motion(motion, model, o.motion, time, warnings);
  if (o.forces.empty() == o.plates.empty())
    throw InputError("give the force plates: --forces FILE.c3d or --plates FILE.csv");
  calib::Recording forces = o.plates.empty() ? calib::read_recording(o.forces) : calib::read_plate_table(o.plates);
  if (!std::isfinite(o.plates_offset)) throw InputError("--plates-offset: give seconds");
  forces.time.array() += o.plates_offset;
  for (const auto& w : forces.warnings) warnings.push_back(w);
  const std::vector<calib::CarriedLoad> loads =
      o.loads.empty() ? std::vector<calib::CarriedLoad>{} : calib::read_carried_loads(o.loads);
  const calib::IdSummary s = calib::inverse_dynamics(model, time, q, forces, io, loads);
  for (const auto& w : s.warnings) warnings.push_back(w);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  pipeline::MotionPlotOptions plot;
  plot.clinical = o.clinical;
  if (!o.gait_cycle.empty())
    plot.cycle =
        calib::first_gait_cycle(o.plates.empty() ? &forces : nullptr, model, s.time, s.q, o.gait_cycle, o.motion);
  ensure_directory(o.out);
  pipeline::write_id_files(
      model, s, "",
      [&](const std::string& name, const std::string& text) { write_file_atomic(o.out + "/" + name, text); }, names,
      plot);
  nlohmann::json j = pipeline::id_json(s);
  if (plot.cycle) j["gait_cycle"] = pipeline::gait_cycle_json(*plot.cycle);
  std::cout << j.dump(2) << "\n";
}

void setup(CLI::App& app) {
  auto o = std::make_shared<IdCliOptions>();
  CLI::App* c = app.add_subcommand(
      "id", "Inverse dynamics: joint moments of an IK motion with the trial's force plates on the feet");
  c->add_option("--model", o->model, "the model of the motion (the scale step's URDF)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--motion", o->motion, "motion from bodytwin ik: ik.csv (SI) or ik.mot (OpenSim, degrees)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--forces", o->forces, "the trial with the force plates (.c3d)")->check(CLI::ExistingFile);
  c->add_option("--plates", o->plates,
                "force plates as a table instead (.csv: time, then Fx Fy Fz COPx COPy COPz per plate)")
      ->check(CLI::ExistingFile);
  c->add_option("--plates-offset", o->plates_offset,
                "seconds added to the plates' times to put them on the motion's clock (default 0)");
  c->add_option("--loads", o->loads, "carried objects (YAML: mass and trajectory of a box, held by the hands)")
      ->check(CLI::ExistingFile);
  c->add_option("--filter", o->filter_hz, "zero-lag low-pass cut-off of motion and plates [Hz], 0 = none")
      ->capture_default_str();
  c->add_option("--opensim-names", o->opensim_names,
                "id.sto columns (and a .mot motion's, when read) under the coordinate names and signs of an OpenSim "
                "model: gait2392 or rajagopal2015 (calib/opensim_names.hpp; id.csv keeps bodytwin's)");
  c->add_option("--gait-cycle", o->gait_cycle,
                "left or right: moments.svg over % of that foot's first gait cycle (heel strike to heel strike: "
                "the --forces trial's Foot Strike events, else the heel's lead over the pelvis, Zeni 2008)")
      ->transform([](std::string v) { return calib::parse_gait_side(v, "--gait-cycle"); });
  c->add_flag("--clinical", o->clinical,
              "moments.svg in the clinical convention (Plug-in-Gait's: extensor and plantarflexor moments "
              "positive, N·m/kg of model mass) and OUT/moments_clinical.csv; id.sto and id.csv keep bodytwin's");
  c->add_option("-o,--output", o->out, "output folder")->required();
  c->footer(
      "Moments are net internal moments, positive in their DoF's direction (hip, knee, lumbar flexion;\n"
      "ankle dorsiflexion); --clinical negates the sagittal ones (extensor, plantarflexor positive).\n"
      "Writes OUT/id.sto (OpenSim storage: <dof>_moment [N·m], <dof>_force [N]), OUT/id.csv (the\n"
      "--inverse-dynamics format of identify-muscles: time, q_DOF [rad], qdot_DOF [rad/s], tau_DOF\n"
      "[N·m]) and OUT/moments.svg. Each plate is applied to the foot whose heel/toe contact point is\n"
      "nearest its centre of pressure; the JSON summary says which, and the root residuals (RMS, N and\n"
      "N·m, and in % of body weight). The motion's longest run of solved frames is used.\n"
      "--plates reads plates from a table, one row per sample, comma separated, no header: time [s], then\n"
      "per plate the force on the subject [N] and the centre of pressure [m], lab frame, z up (free moment\n"
      "0; calib/plate_table.hpp). A plate pushing down (Fz < 20 N, e.g. one zeroed under a box) is unused.\n"
      "--plates-offset shifts the plates' clock onto the motion's (lifting2017: -12.4 for stoop 1: its\n"
      "tables count from the capture's start, its C3D from the trial's first frame).\n"
      "--loads adds carried objects (calib/carried_load.hpp), a YAML file:\n"
      "  carried_loads:\n"
      "    - name: box\n"
      "      mass_kg: 15\n"
      "      trajectory: box.csv          # no header; columns below, relative to this file\n"
      "      columns: [time, x, z, angle] # time [s], x y z [m] lab frame; others ignored (default shown)\n"
      "      bodies: [hand_l, hand_r]     # share the load equally (default shown)\n"
      "      lift_height_m: 0.01          # carried while this much above its first height (default)\n"
      "      carried_s: [2.1, 3.6]        # optional: carried between these times instead\n"
      "      time_offset_s: -12.4         # optional: added to the trajectory's times\n"
      "The hands then hold m (g - a) through the object's path, a from the filtered path; the summary\n"
      "reports when each load was carried and its peak force.\n"
      "Examples:\n"
      "  bodytwin id --model out/walking5/model.urdf --motion out/walking5/ik/ik.csv --forces data/c3d/walking5.c3d "
      "-o out/walking5/id\n"
      "  bodytwin id --model out/stoop1.urdf --motion out/stoop1/ik/ik.csv \\\n"
      "      --plates data/lifting2017/mocap/stoop1_F1Cop1F2Cop2_2D.csv --plates-offset -12.4 \\\n"
      "      --loads data/lifting2017/mocap/stoop1_box.yaml -o out/stoop1/id");
  c->callback([o] { run(*o); });
}

const bool registered = register_command("id", &setup);

}  // namespace
}  // namespace bodytwin::app
