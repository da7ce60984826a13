// `bodytwin model info` and `bodytwin model template`.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command_registry.hpp"
#include "calib/plate_table.hpp"
#include "calib/trial_anthropometry.hpp"
#include "core/error.hpp"
#include "model/fullbody_template.hpp"
#include "model/model_info.hpp"
#include "model/urdf.hpp"

namespace bodytwin::app {
namespace {

struct InfoOptions {
  std::string file;
  std::string base = "auto";
  bool json = false;
};

UrdfOptions urdf_options(const std::string& base) {
  UrdfOptions o;
  o.base = parse_urdf_base(base, "--base");
  return o;
}

std::string limit_text(const Model& m, int i) {
  if (std::isinf(m.q_min[i]) && std::isinf(m.q_max[i])) return "unlimited";
  std::ostringstream s;
  const bool rev = m.joint_type[i] == JointType::Revolute;
  const double k = rev ? 180.0 / M_PI : 1.0;
  s << std::fixed << std::setprecision(rev ? 0 : 3) << m.q_min[i] * k << " .. " << m.q_max[i] * k
    << (rev ? " deg" : " m");
  return s.str();
}

void print_tree(const Model& m, std::ostream& out) {
  std::vector<std::vector<int>> children(m.nv());
  std::vector<int> roots;
  for (int i = 0; i < m.nv(); ++i) (m.parent[i] < 0 ? roots : children[m.parent[i]]).push_back(i);
  std::function<void(int, int)> walk = [&](int i, int depth) {
    out << std::string(2 * depth + 2, ' ') << m.body_name[i] << "  [" << m.dof_name[i] << ", "
        << (m.joint_type[i] == JointType::Revolute ? "revolute" : "prismatic") << ", " << limit_text(m, i) << "]";
    if (m.I[i].m > 0) out << "  " << std::fixed << std::setprecision(3) << m.I[i].m << " kg";
    out << "\n";
    for (int c : children[i]) walk(c, depth + 1);
  };
  out << "  " << m.root_link << "\n";
  for (int r : roots) walk(r, 1);
}

void run_info(const InfoOptions& o) {
  std::vector<std::string> warnings;
  const Model m = load_urdf(o.file, urdf_options(o.base), &warnings);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  if (o.json) {
    std::cout << model_info_json(m).dump(2) << "\n";
    return;
  }
  int rot = 0, trans = 0;
  for (auto t : m.joint_type) (t == JointType::Revolute ? rot : trans)++;
  std::cout << "model " << m.name << " (" << o.file << ")\n"
            << "  DoFs: " << m.nv() << " (" << rot << " rotational, " << trans << " translational)\n"
            << "  bodies: " << m.nv() << " movable, " << m.frames.size() << " fixed frames, " << m.segments.size()
            << " segments\n"
            << "  total mass: " << std::fixed << std::setprecision(3) << m.total_mass() << " kg\n"
            << "  markers: " << m.markers.size() << "\n"
            << "  joints:\n";
  for (const auto& g : m.groups) {
    std::cout << "    " << std::left << std::setw(14) << g.name << std::right;
    for (size_t k = 0; k < g.dofs.size(); ++k) std::cout << (k ? ", " : "") << m.dof_name[g.dofs[k]];
    if (!g.rotation_order.empty() && g.dofs.size() > 1) std::cout << "   (" << g.rotation_order << ")";
    std::cout << "\n";
  }
  std::cout << "  tree:\n";
  print_tree(m, std::cout);
}

struct TemplateOptions {
  std::string output;
  double stature = 1.75, mass = 75.0;
  std::string sex = "male";
  std::string stature_from, mass_from, standing = "";
};

/// Stature and mass from a trial where asked (calib/trial_anthropometry.hpp).
void read_off_trial(TemplateOptions& o) {
  if (!o.stature_from.empty()) {
    o.stature = calib::stature_from_head_markers(calib::read_recording(o.stature_from), 0);
    std::cerr << "bodytwin: stature " << std::fixed << std::setprecision(3) << o.stature
              << " m from the head markers of " << o.stature_from << " (frame 0)\n";
  }
  if (o.mass_from.empty()) return;
  const bool table = o.mass_from.size() > 4 && o.mass_from.compare(o.mass_from.size() - 4, 4, ".csv") == 0;
  const calib::Recording plates = table ? calib::read_plate_table(o.mass_from) : calib::read_recording(o.mass_from);
  const double t0 = plates.time.size() > 0 ? plates.time[0] : 0.0;
  std::vector<double> span = {t0, t0 + 0.2};
  if (!o.standing.empty()) span = parse_number_list(o.standing, "--standing");
  if (span.size() != 2 || !(span[1] > span[0])) throw InputError("--standing: give FROM,TO in seconds, FROM < TO");
  o.mass = calib::mass_from_plates(plates, span[0], span[1], 9.81);
  std::cerr << "bodytwin: mass " << std::fixed << std::setprecision(2) << o.mass << " kg from the plates of "
            << o.mass_from << " (" << span[0] << "-" << span[1] << " s)\n";
}

void run_template(TemplateOptions o) {
  read_off_trial(o);
  const Model m = build_fullbody_model(generic_dimensions(o.stature, o.mass, parse_sex(o.sex)));
  save_urdf(m, o.output);
  std::cerr << "bodytwin: wrote " << o.output << " (" << m.nv() << " DoFs, " << m.markers.size() << " markers, "
            << std::fixed << std::setprecision(2) << m.total_mass() << " kg)\n";
}

void setup(CLI::App& app) {
  CLI::App& model = command_group(app, "model", "Inspect, create and evaluate multibody models (URDF)");

  auto info = std::make_shared<InfoOptions>();
  CLI::App* ci = model.add_subcommand("info", "Print a URDF model's DoFs, bodies, total mass and tree");
  ci->add_option("file", info->file, "URDF file")->required()->check(CLI::ExistingFile);
  ci->add_option("--base", info->base, "root: auto (massive root link floats), fixed or floating")
      ->capture_default_str();
  ci->add_flag("--json", info->json,
               "print JSON (keys: name, nv, dof_names, bodies, total_mass_kg, markers, segments, groups)");
  ci->footer(
      "Example:\n  bodytwin model info out/walking5/model.urdf\n  bodytwin model info data/urdf/r2d2.urdf --base "
      "floating --json");
  ci->callback([info] { run_info(*info); });

  auto tpl = std::make_shared<TemplateOptions>();
  CLI::App* ct = model.add_subcommand("template", "Write the generic 39-DoF full-body model as URDF");
  ct->add_option("-o,--output", tpl->output, "output URDF file")->required();
  ct->add_option("--stature", tpl->stature, "stature [m]")->capture_default_str();
  ct->add_option("--mass", tpl->mass, "body mass [kg]")->capture_default_str();
  ct->add_option("--sex", tpl->sex, "male or female (De Leva 1996 table)")->capture_default_str();
  ct->add_option("--stature-from", tpl->stature_from,
                 "trial (.c3d, .trc, .csv) whose first frame stands upright: stature from its head markers")
      ->check(CLI::ExistingFile)
      ->excludes("--stature");
  ct->add_option("--mass-from", tpl->mass_from,
                 "force plates (.c3d, or a --plates table .csv of bodytwin id) of quiet standing: mass = weight / g")
      ->check(CLI::ExistingFile)
      ->excludes("--mass");
  ct->add_option("--standing", tpl->standing, "FROM,TO [s] of quiet standing on the plates (default: the first 0.2 s)");
  ct->footer(
      "Segment lengths are De Leva's mean proportions scaled by stature. Without a static trial (for a\n"
      "2-D trial, whose lateral coordinates are 0, landmark scaling cannot work) stature and mass can be\n"
      "read off the motion trial itself: stature from the head markers (LFHD, RFHD, LBHD, RBHD) in its first\n"
      "frame, over the floor at z = 0, against their height in the template; mass from the plates' vertical\n"
      "force (along each plate's surface normal) over quiet standing.\n"
      "Examples:\n  bodytwin model template -o out/template.urdf --stature 1.80 --mass 82\n"
      "  bodytwin model template -o out/stoop1.urdf --stature-from data/lifting2017/mocap/stoop1_t169_f620f800_2D.c3d "
      "\\\n"
      "      --mass-from data/lifting2017/mocap/stoop1_F1Cop1F2Cop2_2D.csv");
  ct->callback([tpl] { run_template(*tpl); });
}

const bool registered = register_command("model", &setup);

}  // namespace
}  // namespace bodytwin::app
