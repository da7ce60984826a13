#include "apps/pipeline/motion_outputs.hpp"

#include <algorithm>
#include <cmath>

#include "calib/motion_table.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/svg_plot.hpp"

namespace bodytwin::pipeline {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

/// OpenSim's motion layout: rotations in degrees (inDegrees=yes), translations in m.
calib::OpenSimTable motion_table(const Model& m, const calib::IkSummary& s) {
  calib::OpenSimTable t = ik_motion_si(s);
  t.in_degrees = true;
  for (int j = 0; j < m.nv(); ++j)
    if (m.joint_type[j] == JointType::Revolute) t.values.col(j) *= kDeg;
  return t;
}

std::string errors_csv(const calib::IkSummary& s) {
  std::string out = "time,solved,markers,rms_m,max_m,worst_marker,iterations,converged\n";
  for (const auto& f : s.frames)
    out += format_number(f.time) + "," + (f.solved ? "1" : "0") + "," + std::to_string(f.markers) + "," +
           format_number(f.solved ? f.rms : NAN) + "," + format_number(f.solved ? f.max : NAN) + "," + f.worst + "," +
           std::to_string(f.iterations) + "," + (f.converged ? "1" : "0") + "\n";
  return out;
}

std::string errors_svg(const calib::IkSummary& s) {
  std::vector<double> t, rms, max;
  for (const auto& f : s.frames)
    if (f.solved) {
      t.push_back(f.time);
      rms.push_back(1e3 * f.rms);
      max.push_back(1e3 * f.max);
    }
  SvgPlot plot("Inverse kinematics: marker errors", "time [s]", "error [mm]");
  plot.add_line(t, rms, "RMS over markers");
  plot.add_line(t, max, "largest marker", "", true);
  return plot.to_svg();
}

/// The time axis of the angle and moment plots: seconds, or % of the gait cycle.
std::string time_axis(const MotionPlotOptions& o) {
  if (!o.cycle) return "time [s]";
  return "% of the " + o.cycle->side + " gait cycle (heel strikes at " + format_significant(o.cycle->start, 4) +
         " s and " + format_significant(o.cycle->end, 4) + " s)";
}

/// A series on that axis: samples outside the cycle are left out.
void add_motion_line(SvgPlot& plot, const std::vector<double>& t, const std::vector<double>& y,
                     const std::string& label, const MotionPlotOptions& o) {
  if (!o.cycle) {
    plot.add_line(t, y, label);
    return;
  }
  std::vector<double> pct, v;
  for (size_t k = 0; k < t.size(); ++k)
    if (const double c = o.cycle->percent(t[k]); c >= -1e-9 && c <= 100 + 1e-9) pct.push_back(c), v.push_back(y[k]);
  plot.add_line(pct, v, label);
}

/// The sagittal DoFs of the plots and of the clinical table, with the
/// clinical name of their negated moment (Plug-in-Gait: extensor positive).
const std::vector<std::pair<const char*, const char*>>& sagittal_dofs() {
  static const std::vector<std::pair<const char*, const char*>> dofs = {
      {"hip_flexion_r", "hip_extensor_r"},          {"hip_flexion_l", "hip_extensor_l"},
      {"knee_flexion_r", "knee_extensor_r"},        {"knee_flexion_l", "knee_extensor_l"},
      {"ankle_flexion_r", "ankle_plantarflexor_r"}, {"ankle_flexion_l", "ankle_plantarflexor_l"},
      {"lumbar_flexion", "lumbar_extensor"}};
  return dofs;
}

bool plotted(const std::string& dof) { return dof.back() != 'l'; }  // the right leg and the lumbar joint

/// The sagittal angles people check first: right hip, knee, ankle and the lumbar joint [deg].
std::string angles_svg(const Model& m, const calib::IkSummary& s, const MotionPlotOptions& o) {
  SvgPlot plot("Inverse kinematics: joint angles (right leg, lumbar)", time_axis(o),
               "angle [deg] (+ flexion, dorsiflexion)");
  for (const auto& [dof, clinical] : sagittal_dofs()) {
    const int j = m.dof_index(dof);
    if (j < 0 || !plotted(dof)) continue;
    std::vector<double> t, y;
    for (size_t f = 0; f < s.frames.size(); ++f)
      if (s.frames[f].solved) {
        t.push_back(s.frames[f].time);
        y.push_back(kDeg * s.q(static_cast<Eigen::Index>(f), j));
      }
    add_motion_line(plot, t, y, dof, o);
  }
  return plot.to_svg();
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

std::string moments_svg(const Model& m, const calib::IdSummary& s, const MotionPlotOptions& o) {
  const double mass = m.total_mass();
  SvgPlot plot(o.clinical ? "Inverse dynamics: joint moments, clinical convention (right leg, lumbar)"
                          : "Inverse dynamics: joint moments (right leg, lumbar)",
               time_axis(o),
               o.clinical ? "internal moment [N·m/kg] (+ extensor, plantarflexor)"
                          : "internal moment [N·m] (+ flexion, dorsiflexion)");
  for (const auto& [dof, clinical] : sagittal_dofs()) {
    const int j = m.dof_index(dof);
    if (j < 0 || !plotted(dof)) continue;
    std::vector<double> y(s.tau.col(j).data(), s.tau.col(j).data() + s.tau.rows());
    if (o.clinical)
      for (double& v : y) v = -v / mass;
    add_motion_line(plot, s.time, y, o.clinical ? clinical : dof, o);
  }
  return plot.to_svg();
}

/// moments_clinical.csv: the sagittal moments negated, per kg of model mass.
std::string clinical_csv(const Model& m, const calib::IdSummary& s, const MotionPlotOptions& o) {
  std::vector<std::pair<int, std::string>> cols;
  for (const auto& [dof, clinical] : sagittal_dofs())
    if (const int j = m.dof_index(dof); j >= 0) cols.emplace_back(j, clinical);
  std::string out = o.cycle ? "time,gait_cycle_pct" : "time";
  for (const auto& c : cols) out += "," + c.second + "_moment_Nm_per_kg";
  out += "\n";
  const double mass = m.total_mass();
  for (size_t r = 0; r < s.time.size(); ++r) {
    out += format_number(s.time[r]);
    if (o.cycle) out += "," + format_number(o.cycle->percent(s.time[r]));
    for (const auto& c : cols) out += "," + format_number(-s.tau(static_cast<Eigen::Index>(r), c.first) / mass);
    out += "\n";
  }
  return out;
}

/// The table under OpenSim names when asked for.
calib::OpenSimTable named(calib::OpenSimTable t, const OpenSimNames& names) {
  return names ? calib::to_opensim_names(std::move(t), *names) : t;
}

}  // namespace

calib::OpenSimTable ik_motion_si(const calib::IkSummary& s) {
  calib::OpenSimTable t;
  t.name = "bodytwin inverse kinematics";
  t.in_degrees = false;
  t.labels = s.dofs;
  t.values = s.q;
  for (const auto& f : s.frames) t.time.push_back(f.time);
  return t;
}

void write_ik_files(const Model& model, const calib::IkSummary& ik, const std::string& prefix, const WriteFile& write,
                    const OpenSimNames& names, const MotionPlotOptions& plot) {
  write(prefix + "ik.mot", calib::opensim_table_text(named(motion_table(model, ik), names)));
  write(prefix + "ik.csv", calib::motion_csv_text(ik_motion_si(ik)));
  write(prefix + "marker_errors.csv", errors_csv(ik));
  write(prefix + "marker_errors.svg", errors_svg(ik));
  write(prefix + "angles.svg", angles_svg(model, ik, plot));
}

nlohmann::json ik_playback_json(const calib::IkSummary& ik, const calib::Recording& trial, long first_frame,
                                int max_frames) {
  // Rounded to 0.1 mm and 1e-4 rad: far below what the eye sees, and it keeps
  // the report small.
  const auto round4 = [](double v) { return std::isfinite(v) ? std::round(v * 1e4) / 1e4 : 0.0; };
  nlohmann::json j = {{"units", "s, rad | m (q, in dofs order), m (measured markers, lab frame)"},
                      {"dofs", ik.dofs},
                      {"markers", ik.markers},
                      {"time", nlohmann::json::array()},
                      {"q", nlohmann::json::array()},
                      {"measured_m", nlohmann::json::array()}};
  std::vector<int> index;
  for (const auto& name : ik.markers) index.push_back(trial.find_marker(name));
  const size_t n = ik.frames.size(), stride = std::max<size_t>(1, (n + max_frames - 1) / std::max(1, max_frames));
  for (size_t f = 0; f < n; f += stride) {
    if (!ik.frames[f].solved) continue;
    j["time"].push_back(ik.frames[f].time);
    nlohmann::json q = nlohmann::json::array(), xyz = nlohmann::json::array();
    for (Eigen::Index c = 0; c < ik.q.cols(); ++c) q.push_back(round4(ik.q(static_cast<Eigen::Index>(f), c)));
    const Eigen::Index frame = first_frame + static_cast<Eigen::Index>(f);
    for (int m : index)
      for (int k = 0; k < 3; ++k) {
        const double v = m < 0 || frame >= trial.frames() ? NAN : trial.markers[m].position(k, frame);
        xyz.push_back(std::isfinite(v) ? nlohmann::json(round4(v)) : nlohmann::json());
      }
    j["q"].push_back(q);
    j["measured_m"].push_back(xyz);
  }
  return j;
}

void write_id_files(const Model& model, const calib::IdSummary& id, const std::string& prefix, const WriteFile& write,
                    const OpenSimNames& names, const MotionPlotOptions& plot) {
  write(prefix + "id.sto", calib::opensim_table_text(named(storage(model, id), names)));
  write(prefix + "id.csv", identify_csv(id));
  write(prefix + "moments.svg", moments_svg(model, id, plot));
  if (plot.clinical) write(prefix + "moments_clinical.csv", clinical_csv(model, id, plot));
}

nlohmann::json gait_cycle_json(const calib::GaitCycle& c) {
  return {{"side", c.side}, {"start_s", c.start}, {"end_s", c.end}, {"source", c.source}};
}

nlohmann::json ik_json(const calib::IkSummary& s) {
  return {{"frames", s.frames.size()}, {"solved", s.solved},           {"converged", s.converged},
          {"markers", s.markers},      {"median_rms_m", s.median_rms}, {"worst_rms_m", s.worst_rms},
          {"held_dofs", s.held},       {"warnings", s.warnings}};
}

nlohmann::json id_json(const calib::IdSummary& s) {
  nlohmann::json j = {{"samples", s.time.size()},
                      {"residual_force_rms_N", s.residual_force_rms},
                      {"residual_moment_rms_Nm", s.residual_moment_rms},
                      {"residual_force_rms_percent_body_weight", 100 * s.residual_force_rms / s.body_weight},
                      {"supported_samples", s.supported_samples},
                      {"supported_residual_force_rms_N", s.supported_force_rms},
                      {"supported_residual_moment_rms_Nm", s.supported_moment_rms},
                      {"supported_residual_force_rms_percent_body_weight", 100 * s.supported_force_rms / s.body_weight},
                      {"model_mass_kg", s.model_mass},
                      {"plate_mass_kg", std::isfinite(s.plate_mass) ? nlohmann::json(s.plate_mass) : nlohmann::json()},
                      {"plate_mass_samples", s.plate_mass_samples},
                      {"plates", nlohmann::json::array()},
                      {"loads", nlohmann::json::array()},
                      {"warnings", s.warnings}};
  for (const auto& c : s.contacts)
    j["plates"].push_back({{"plate", c.plate}, {"body", c.body}, {"samples", c.samples}, {"unassigned", c.unassigned}});
  for (const auto& l : s.loads)
    j["loads"].push_back({{"name", l.name},
                          {"bodies", l.bodies},
                          {"samples", l.samples},
                          {"carried_from_s", l.samples > 0 ? nlohmann::json(l.from) : nlohmann::json()},
                          {"carried_to_s", l.samples > 0 ? nlohmann::json(l.to) : nlohmann::json()},
                          {"peak_force_N", l.peak_force}});
  return j;
}

Eigen::MatrixXd solved_motion(const calib::OpenSimTable& t, const Model& m, const std::string& path,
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

}  // namespace bodytwin::pipeline
