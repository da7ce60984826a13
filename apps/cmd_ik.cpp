// `bodytwin ik`: inverse kinematics of a motion trial on a scaled model
// (calib/inverse_kinematics.hpp), written as OpenSim motion, SI CSV, marker
// errors and their plot.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command_registry.hpp"
#include "apps/pipeline/motion_outputs.hpp"
#include "calib/inverse_kinematics.hpp"
#include "calib/recording.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/urdf.hpp"

namespace bodytwin::app {
namespace {

struct IkCliOptions {
  std::string model, trial, weights, frames, out, opensim_names, gait_cycle, plane = "3d";
  long place = -1;  ///< frame to place the markers at; -1: keep the model's
  bool quiet = false;
};

/// Marker weights from a YAML map `NAME: weight` (dimensionless, >= 0).
std::map<std::string, double> read_weights(const std::string& path) {
  std::map<std::string, double> w;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParseError(path, std::string("not valid YAML (") + e.what() + ")");
  }
  if (!root.IsMap()) throw ParseError(path, "give a map of marker names to weights, e.g. 'LASI: 10'");
  for (const auto& kv : root) {
    const std::string name = kv.first.as<std::string>();
    double v = NAN;
    try {
      v = kv.second.as<double>();
    } catch (const YAML::Exception&) {
    }
    if (!(v >= 0 && std::isfinite(v))) throw ParseError(path, name + ": the weight must be a number >= 0");
    w[name] = v;
  }
  return w;
}

void run(const IkCliOptions& o) {
  check_output_folder(o.out);  // -o FILE is refused before the work, not after it
  pipeline::OpenSimNames names;
  if (!o.opensim_names.empty()) names = calib::parse_opensim_gait_model(o.opensim_names, "--opensim-names");
  calib::IkOptions io;
  if (o.plane != "3d" && o.plane != "sagittal") throw InputError("--plane: give 3d or sagittal");
  io.sagittal = o.plane == "sagittal";
  if (!o.weights.empty()) io.weights = read_weights(o.weights);
  if (!o.frames.empty()) {
    const std::vector<double> f = parse_number_list(o.frames, "--frames");
    if (f.size() != 2 || !(f[0] >= 0 && f[1] >= f[0]) || f[0] != std::floor(f[0]) || f[1] != std::floor(f[1]))
      throw InputError("--frames: give FIRST,LAST, whole numbers counted from 0 with FIRST <= LAST, e.g. 0,499");
    io.first_frame = static_cast<long>(f[0]);
    io.last_frame = static_cast<long>(f[1]);
  }
  std::vector<std::string> warnings;
  Model model = load_urdf(o.model, {}, &warnings);
  const calib::Recording trial = calib::read_recording(o.trial);
  for (const auto& w : trial.warnings) warnings.push_back(w);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  nlohmann::json placed;
  if (o.place >= 0) {
    const calib::MarkerPlacement p = calib::place_markers(model, trial, o.place, io);
    model = p.model;
    placed = {{"frame", o.place},
              {"moved", p.moved},
              {"rms_before_m", p.before.rms},
              {"largest_move_m", p.largest},
              {"largest_move_marker", p.largest_marker}};
  }
  const calib::IkSummary s = calib::inverse_kinematics(model, trial, io, stderr_progress(o.quiet));
  for (const auto& w : s.warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  if (s.solved == 0) throw NumericalError(o.trial + ": no frame had enough of the model's markers; nothing written");
  ensure_directory(o.out);
  if (o.place >= 0) save_urdf(model, o.out + "/model.urdf", {o.model, o.trial});
  pipeline::MotionPlotOptions plot;
  if (!o.gait_cycle.empty()) {
    std::vector<double> time;
    for (const auto& f : s.frames) time.push_back(f.time);
    plot.cycle = calib::first_gait_cycle(&trial, model, time, s.q, o.gait_cycle, o.trial);
  }
  pipeline::write_ik_files(
      model, s, "",
      [&](const std::string& name, const std::string& text) { write_file_atomic(o.out + "/" + name, text); }, names,
      plot);
  nlohmann::json j = pipeline::ik_json(s);
  if (plot.cycle) j["gait_cycle"] = pipeline::gait_cycle_json(*plot.cycle);
  if (o.place >= 0) j["placed_markers"] = placed;
  std::cout << j.dump(2) << "\n";
}

void setup(CLI::App& app) {
  auto o = std::make_shared<IkCliOptions>();
  CLI::App* c = app.add_subcommand(
      "ik", "Inverse kinematics: fit a scaled model's markers to a motion trial, frame by frame (Ceres)");
  c->add_option("--model", o->model, "scaled model with markers (the scale step's URDF)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--trial", o->trial, "motion trial (.c3d, .trc, .csv)")->required()->check(CLI::ExistingFile);
  c->add_option("--weights", o->weights, "YAML map of marker weights, e.g. 'LASI: 10' (default 1 each)")
      ->check(CLI::ExistingFile);
  c->add_option("--frames", o->frames, "FIRST,LAST frames to fit, 0-based inclusive (default: all)");
  c->add_option("--plane", o->plane,
                "3d, or sagittal for a 2-D trial (lateral y = 0): fit x and z only, out-of-plane DoFs held at 0")
      ->capture_default_str();
  c->add_option(
      "--place-markers", o->place,
      "FRAME (0-based, standing): first move the model's markers onto the trial there; writes OUT/model.urdf");
  c->add_flag("-q,--quiet", o->quiet, "no progress lines");
  c->add_option("--opensim-names", o->opensim_names,
                "ik.mot columns under the coordinate names and signs of an OpenSim model: gait2392 or rajagopal2015 "
                "(calib/opensim_names.hpp; ik.csv keeps bodytwin's)");
  c->add_option("--gait-cycle", o->gait_cycle,
                "left or right: angles.svg over % of that foot's first gait cycle (heel strike to heel strike: the "
                "trial's Foot Strike events, else the heel's lead over the pelvis, Zeni 2008)")
      ->transform([](std::string v) { return calib::parse_gait_side(v, "--gait-cycle"); });
  c->add_option("-o,--output", o->out, "output folder")->required();
  c->footer(
      "Writes OUT/ik.mot (OpenSim motion: time and one column per DoF, rotations in degrees, translations\n"
      "in m), OUT/ik.csv (the same in SI: rad, m), OUT/marker_errors.csv (per frame: markers used, RMS and\n"
      "largest error [m] and which marker, Ceres iterations), OUT/marker_errors.svg and OUT/angles.svg\n"
      "(right hip, knee, ankle and lumbar [deg]). Prints a JSON summary (median and worst RMS [m]). A\n"
      "marker missing in a frame is left out of that frame; a frame with fewer than 4 of the model's\n"
      "markers is not solved (NaN). Exits 1 if no frame can be solved.\n"
      "--plane sagittal is for a planar recording (every marker's lateral y is 0, x forward, z up, such\n"
      "as data/lifting2017/mocap): only x and z are fitted, and the DoFs that leave the x-z plane (root_ty,\n"
      "root_list, root_rotation, bendings, rotations, adductions, pronations, inversions) stay 0; the\n"
      "summary lists them as held_dofs. Marker errors are then in-plane distances.\n"
      "--place-markers FRAME is the marker placement of OpenSim's Scale tool, for a model without a static\n"
      "calibration (bodytwin model template): the model is fitted at FRAME, then each of its markers seen\n"
      "there is moved in its body's frame onto the measured position (sagittal: in x and z). The placed model\n"
      "is written as OUT/model.urdf: give it to bodytwin id.\n"
      "Examples:\n"
      "  bodytwin ik --model out/walking5/model.urdf --trial data/c3d/walking5.c3d -o out/walking5/ik\n"
      "  bodytwin ik --model out/stoop1.urdf --trial data/lifting2017/mocap/stoop1_t169_f620f800_2D.c3d \\\n"
      "      --plane sagittal --place-markers 0 -o out/stoop1/ik");
  c->callback([o] { run(*o); });
}

const bool registered = register_command("ik", &setup);

}  // namespace
}  // namespace bodytwin::app
