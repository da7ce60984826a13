// `bodytwin model dynamics`: inverse or forward dynamics of a URDF model at
// one state, printed as JSON, so people can compare bodytwin with their tools.
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command_registry.hpp"
#include "core/error.hpp"
#include "model/aba.hpp"
#include "model/rnea.hpp"
#include "model/urdf.hpp"

namespace bodytwin::app {
namespace {

struct DynamicsOptions {
  std::string file;
  std::string base = "auto";
  std::string q, qdot, qddot, tau;
};

Eigen::VectorXd state_vector(const std::string& text, const char* option, const Model& m, const std::string& file) {
  const std::vector<double> v = parse_number_list(text, option);
  if (static_cast<int>(v.size()) != m.nv())
    throw InputError(std::string(option) + ": " + std::to_string(v.size()) + " values given but " + file + " has " +
                     std::to_string(m.nv()) +
                     " DoFs; give one per DoF in this order: " + detail::join_names(m.dof_name, 1000));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), m.nv());
}

/// `v` as a list for the JSON output; InputError when it overflowed (a finite
/// but huge state such as --q 1e308 gives inf/NaN rather than an error).
std::vector<double> finite_result(const Eigen::VectorXd& v, const std::string& what, const std::string& file) {
  if (!v.allFinite())
    throw InputError(file + ": " + what + " is not finite at this state (inf or NaN); give a physical --q/--qdot" +
                     " (SI: rad or m, rad/s or m/s)");
  return std::vector<double>(v.data(), v.data() + v.size());
}

void run_dynamics(const DynamicsOptions& o) {
  UrdfOptions uo;
  if (o.base == "auto")
    uo.base = UrdfOptions::Base::Auto;
  else if (o.base == "fixed")
    uo.base = UrdfOptions::Base::Fixed;
  else if (o.base == "floating")
    uo.base = UrdfOptions::Base::Floating;
  else
    throw InputError("--base: '" + o.base + "' is not one of auto, fixed, floating");
  std::vector<std::string> warnings;
  const Model m = load_urdf(o.file, uo, &warnings);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  Data data(m);
  const Eigen::VectorXd q = state_vector(o.q, "--q", m, o.file);
  const Eigen::VectorXd qd = state_vector(o.qdot, "--qdot", m, o.file);
  nlohmann::json j;
  j["dof_names"] = m.dof_name;
  if (!o.qddot.empty()) {
    const Eigen::VectorXd tau = rnea(m, data, q, qd, state_vector(o.qddot, "--qddot", m, o.file));
    j["tau"] = finite_result(tau, "the inverse dynamics (tau)", o.file);
  } else {
    const Eigen::VectorXd qdd = aba(m, data, q, qd, state_vector(o.tau, "--tau", m, o.file));
    j["qddot"] = finite_result(qdd, "the forward dynamics (qddot)", o.file);
  }
  std::cout << j.dump(2) << "\n";
}

void setup(CLI::App& app) {
  CLI::App& model = command_group(app, "model", "Inspect, create and evaluate multibody models (URDF)");
  auto o = std::make_shared<DynamicsOptions>();
  CLI::App* c = model.add_subcommand(
      "dynamics",
      "Inverse dynamics (joint torques from --qddot) or forward dynamics (accelerations from --tau), as JSON");
  c->add_option("file", o->file, "URDF file")->required()->check(CLI::ExistingFile);
  c->add_option("--q", o->q, "joint positions, comma-separated in the model's DoF order [rad | m]")->required();
  c->add_option("--qdot", o->qdot, "joint velocities [rad/s | m/s]")->required();
  CLI::Option* qdd = c->add_option("--qddot", o->qddot, "joint accelerations [rad/s² | m/s²]: print inverse dynamics");
  CLI::Option* tau = c->add_option("--tau", o->tau, "joint torques [N·m | N]: print forward dynamics");
  qdd->excludes(tau);
  tau->excludes(qdd);
  c->add_option("--base", o->base, "root: auto (massive root link floats), fixed or floating")->capture_default_str();
  c->footer(
      "Prints {\"dof_names\": [...], \"tau\": [...]} (with --qddot) or {\"dof_names\": [...], \"qddot\": [...]}\n"
      "(with --tau); values in SI units in the DoF order of `bodytwin model info FILE --json`.\n"
      "Gravity is -9.81 m/s² along world z.\n"
      "Example:\n"
      "  bodytwin model dynamics data/urdf/two_link_arm.urdf --q 0.1,0.2 --qdot 0,0 --qddot 1,0\n"
      "  bodytwin model dynamics data/urdf/two_link_arm.urdf --q -0.1,0.2 --qdot 0,0 --tau 0,0");
  c->callback([o] {
    if (o->qddot.empty() == o->tau.empty())
      throw InputError("model dynamics: give exactly one of --qddot (inverse dynamics) or --tau (forward dynamics)");
    run_dynamics(*o);
  });
}

const bool registered = register_command("model dynamics", &setup);

}  // namespace
}  // namespace bodytwin::app
