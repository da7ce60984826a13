// `bodytwin id`: inverse dynamics of an IK motion with the trial's force
// plates (calib/inverse_dynamics.hpp), written as OpenSim storage, the
// identify-muscles CSV and plots of the main joint moments.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command_registry.hpp"
#include "calib/inverse_dynamics.hpp"
#include "calib/motion_table.hpp"
#include "calib/opensim_table.hpp"
#include "calib/recording.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/svg_plot.hpp"
#include "model/urdf.hpp"

namespace bodytwin::app {
namespace {

struct IdCliOptions {
  std::string model, motion, forces, out;
  double filter_hz = 6.0;
};

/// q (rows = samples, columns = model DoFs) over the longest run of rows
/// IK solved; the rows before and after are dropped with a warning.
Eigen::MatrixXd motion_q(const calib::OpenSimTable& t, const Model& m, const std::string& path,
                         std::vector<double>& time, std::vector<std::string>& warnings) {
  std::vector<int> col(m.nv());
  for (int j = 0; j < m.nv(); ++j) {
    col[j] = t.column(m.dof_name[j]);
    if (col[j] < 0)
      throw InputError(path + ": no column '" + m.dof_name[j] + "'; give the motion of this model (bodytwin ik)");
  }
  Eigen::Index best_start = 0, best_len = 0, start = 0;
  for (Eigen::Index r = 0; r <= t.values.rows(); ++r) {
    const bool ok = r < t.values.rows() && t.values.row(r).allFinite();
    if (ok) continue;
    if (r - start > best_len) best_start = start, best_len = r - start;
    start = r + 1;
  }
  if (best_len < 5) throw InputError(path + ": fewer than 5 consecutive solved frames; nothing to differentiate");
  if (best_len < t.values.rows())
    warnings.push_back(path + ": " + std::to_string(t.values.rows() - best_len) +
                       " rows outside the longest run of solved frames are left out");
  Eigen::MatrixXd q(best_len, m.nv());
  for (Eigen::Index r = 0; r < best_len; ++r) {
    time.push_back(t.time[static_cast<size_t>(best_start + r)]);
    for (int j = 0; j < m.nv(); ++j) q(r, j) = t.values(best_start + r, col[j]);
  }
  return q;
}

/// OpenSim's ID storage: `<dof>_moment` [N·m] for hinges, `<dof>_force` [N] for slides.
calib::OpenSimTable storage(const Model& m, const calib::IdSummary& s) {
  calib::OpenSimTable t;
  t.name = "Inverse Dynamics";
  t.in_degrees = false;
  for (int j = 0; j < m.nv(); ++j)
    t.labels.push_back(m.dof_name[j] + (m.joint_type[j] == JointType::Revolute ? "_moment" : "_force"));
  t.time = s.time;
  t.values = s.tau;
  return t;
}

/// The `--inverse-dynamics` CSV of identify-muscles: time, q_DOF, qdot_DOF, tau_DOF (SI).
std::string identify_csv(const calib::IdSummary& s) {
  std::string out = "time";
  for (const char* p : {"q_", "qdot_", "tau_"})
    for (const auto& d : s.dofs) out += "," + std::string(p) + d;
  out += "\n";
  for (size_t r = 0; r < s.time.size(); ++r) {
    out += format_number(s.time[r]);
    for (const Eigen::MatrixXd* x : {&s.q, &s.qd, &s.tau})
      for (Eigen::Index j = 0; j < x->cols(); ++j) out += "," + format_number((*x)(static_cast<Eigen::Index>(r), j));
    out += "\n";
  }
  return out;
}

std::string moments_svg(const Model& m, const calib::IdSummary& s) {
  SvgPlot plot("Inverse dynamics: joint moments (right leg, lumbar)", "time [s]", "moment [N·m]");
  for (const char* dof : {"hip_flexion_r", "knee_flexion_r", "ankle_flexion_r", "lumbar_flexion"}) {
    const int j = m.dof_index(dof);
    if (j < 0) continue;
    std::vector<double> y(s.tau.col(j).data(), s.tau.col(j).data() + s.tau.rows());
    plot.add_line(s.time, y, dof);
  }
  return plot.to_svg();
}

void run(const IdCliOptions& o) {
  calib::IdOptions io;
  io.filter_hz = o.filter_hz;
  if (const std::string bad = io.validate(); !bad.empty()) throw InputError("--filter: " + bad);
  std::vector<std::string> warnings;
  const Model model = load_urdf(o.model, {}, &warnings);
  calib::OpenSimTable motion = calib::read_motion_table(o.motion);
  calib::to_radians(motion, model);
  std::vector<double> time;
  const Eigen::MatrixXd q = motion_q(motion, model, o.motion, time, warnings);
  const calib::Recording forces = calib::read_recording(o.forces);
  for (const auto& w : forces.warnings) warnings.push_back(w);
  const calib::IdSummary s = calib::inverse_dynamics(model, time, q, forces, io);
  for (const auto& w : s.warnings) warnings.push_back(w);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  std::filesystem::create_directories(o.out);
  calib::write_opensim_table(storage(model, s), o.out + "/id.sto");
  write_file_atomic(o.out + "/id.csv", identify_csv(s));
  write_file_atomic(o.out + "/moments.svg", moments_svg(model, s));
  nlohmann::json j = {{"samples", s.time.size()},
                      {"residual_force_rms_N", s.residual_force_rms},
                      {"residual_moment_rms_Nm", s.residual_moment_rms},
                      {"residual_force_rms_percent_body_weight", 100 * s.residual_force_rms / s.body_weight},
                      {"supported_samples", s.supported_samples},
                      {"supported_residual_force_rms_N", s.supported_force_rms},
                      {"supported_residual_moment_rms_Nm", s.supported_moment_rms},
                      {"supported_residual_force_rms_percent_body_weight", 100 * s.supported_force_rms / s.body_weight},
                      {"plates", nlohmann::json::array()}};
  for (const auto& c : s.contacts)
    j["plates"].push_back({{"plate", c.plate}, {"body", c.body}, {"samples", c.samples}, {"unassigned", c.unassigned}});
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
  c->add_option("--forces", o->forces, "the trial with the force plates (.c3d)")->required()->check(CLI::ExistingFile);
  c->add_option("--filter", o->filter_hz, "zero-lag low-pass cut-off of motion and plates [Hz], 0 = none")
      ->capture_default_str();
  c->add_option("-o,--output", o->out, "output folder")->required();
  c->footer(
      "Writes OUT/id.sto (OpenSim storage: <dof>_moment [N·m], <dof>_force [N]), OUT/id.csv (the\n"
      "--inverse-dynamics format of identify-muscles: time, q_DOF [rad], qdot_DOF [rad/s], tau_DOF\n"
      "[N·m]) and OUT/moments.svg. Each plate is applied to the foot whose heel/toe contact point is\n"
      "nearest its centre of pressure; the JSON summary says which, and the root residuals (RMS, N and\n"
      "N·m, and in % of body weight). The motion's longest run of solved frames is used.\n"
      "Example:\n"
      "  bodytwin id --model out/scaling/model.urdf --motion out/ik/ik.csv --forces data/c3d/walking5.c3d "
      "-o out/id");
  c->callback([o] { run(*o); });
}

const bool registered = register_command("id", &setup);

}  // namespace
}  // namespace bodytwin::app
