// Reference values for the Python tests, computed by the C++ library alone
// and printed as JSON (17 significant digits: doubles read back exactly).
//   python_reference dynamics            the 39-DoF template at a fixed state
//   python_reference recording FILE      a recording's markers and plates at a few samples
//   python_reference motion SUBJECT TRIAL FIRST LAST
//                                        the subject scaled, IK of the trial's frames, ID with its plates
//   python_reference identify SUBJECT SESSION
//                                        the right knee pair fitted to an isokinetic session (sample subject's
//                                        settings)
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "calib/inverse_dynamics.hpp"
#include "calib/inverse_kinematics.hpp"
#include "calib/recording.hpp"
#include "calib/scale_inputs.hpp"
#include "identify/identification_job.hpp"
#include "model/aba_derivatives.hpp"
#include "model/fullbody_template.hpp"
#include "model/muscle_set.hpp"
#include "model/nle.hpp"
#include "model/urdf.hpp"
#include "ocp/examples.hpp"

namespace {

using bodytwin::Model;
using Json = nlohmann::json;

std::vector<double> vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
Json mat(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(vec(m.row(r).transpose()));
  return rows;
}
/// A smooth, non-symmetric state: every DoF different, no special angles.
Eigen::VectorXd wave(int n, double amplitude, double phase) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = amplitude * std::sin(1.7 * i + phase);
  return v;
}

Json dynamics() {
  const Model model = bodytwin::build_fullbody_model(bodytwin::generic_dimensions(1.8, 80.0, bodytwin::Sex::Female));
  bodytwin::Data data(model);
  const int n = model.nv();
  const Eigen::VectorXd q = wave(n, 0.4, 0.3), qd = wave(n, 1.1, 1.2), qdd = wave(n, 2.3, 2.1),
                        tau = wave(n, 30.0, 0.7);
  std::vector<bodytwin::Vec6<double>> f_ext(n);
  Eigen::MatrixXd f(n, 6);
  for (int i = 0; i < n; ++i) {
    f_ext[i] = wave(6, 5.0, 0.1 * i);
    f.row(i) = f_ext[i].transpose();
  }
  Json j;
  j["q"] = vec(q);
  j["qdot"] = vec(qd);
  j["qddot"] = vec(qdd);
  j["tau_in"] = vec(tau);
  j["f_ext"] = mat(f);
  j["rnea"] = vec(bodytwin::rnea(model, data, q, qd, qdd));
  j["rnea_f_ext"] = vec(bodytwin::rnea(model, data, q, qd, qdd, f_ext));
  j["crba"] = mat(bodytwin::crba(model, data, q));
  j["aba"] = vec(bodytwin::aba(model, data, q, qd, tau));
  j["aba_f_ext"] = vec(bodytwin::aba(model, data, q, qd, tau, f_ext));
  j["nle"] = vec(bodytwin::nonlinear_effects(model, data, q, qd));
  j["gravity"] = vec(bodytwin::gravity_torques(model, data, q));
  bodytwin::AbaDerivatives w(model);
  bodytwin::forward_dynamics_derivatives(model, w, q, qd, tau);
  j["dqddot_dq"] = mat(w.dqdd_dq);
  j["dqddot_dqdot"] = mat(w.dqdd_dqd);
  j["dqddot_dtau"] = mat(w.dqdd_dtau);
  j["total_mass"] = model.total_mass();

  bodytwin::FullBodyMuscleOptions o;
  o.mass_kg = 80.0;
  o.height_m = 1.8;
  const bodytwin::MuscleSet set = bodytwin::fullbody_muscle_set(o);
  const Eigen::VectorXd a = (wave(set.size(), 0.5, 0.9).array() + 0.5).matrix();
  bodytwin::MuscleSetEval e;
  bodytwin::evaluate_muscle_set(set, bodytwin::muscle_dofs(set, model.dof_name), q, qd, a, e);
  j["activation"] = vec(a);
  j["muscle_tau"] = vec(e.tau);
  j["muscle_dtau_dq"] = vec(e.dtau_dq);
  j["muscle_dtau_dqdot"] = vec(e.dtau_dqdot);
  j["muscle_dtau_da"] = vec(e.dtau_da);
  return j;
}

Json recording(const std::string& path) {
  const bodytwin::calib::Recording r = bodytwin::calib::read_recording(path);
  Json j;
  j["frames"] = r.frames();
  j["point_rate"] = r.point_rate;
  j["analog_rate"] = r.analog_rate;
  Json names = Json::array(), samples = Json::array();
  const std::vector<Eigen::Index> frames = {0, r.frames() / 2, r.frames() - 1};
  for (const auto& m : r.markers) {
    names.push_back(m.name);
    Json per = Json::array();
    for (Eigen::Index f : frames) {
      const Eigen::Vector3d p = m.at(f);  // NaN (missing) becomes null
      per.push_back({std::isnan(p.x()) ? Json() : Json(p.x()), std::isnan(p.y()) ? Json() : Json(p.y()),
                     std::isnan(p.z()) ? Json() : Json(p.z())});
    }
    samples.push_back(per);
  }
  j["marker_names"] = names;
  j["sample_frames"] = frames;
  j["marker_samples"] = samples;
  Json plates = Json::array();
  for (const auto& p : r.force_plates) {
    const Eigen::Index s = p.force.cols() / 2;
    plates.push_back({{"sample", s}, {"force", vec(p.force.col(s))}, {"peak_normal_force", p.peak_normal_force()}});
  }
  j["plates"] = plates;
  Json events = Json::array();
  for (const auto& e : r.events) events.push_back({{"label", e.label}, {"context", e.context}, {"time", e.time}});
  j["events"] = events;
  Json analogs = Json::array();
  for (const auto& a : r.analogs)
    analogs.push_back(
        {{"label", a.label}, {"unit", a.unit}, {"middle", a.values.size() ? a.values[a.values.size() / 2] : 0.0f}});
  j["analogs"] = analogs;
  return j;
}

Json motion(const std::string& subject, const std::string& trial_path, long first, long last) {
  namespace bc = bodytwin::calib;
  const bc::ScaledSubject scaled = bc::scale_subject_files(bc::load_subject(subject));
  const bc::Recording trial = bc::read_recording(trial_path);
  bc::IkOptions o;
  o.first_frame = first;
  o.last_frame = last;
  const bc::IkSummary ik = bc::inverse_kinematics(scaled.model, trial, o);
  std::vector<double> time;
  for (const auto& f : ik.frames) time.push_back(f.time);
  const bc::IdSummary id = bc::inverse_dynamics(scaled.model, time, ik.q, trial);
  Json j;
  j["urdf"] = bodytwin::to_urdf(scaled.model);
  j["ik_q"] = mat(ik.q);
  j["ik_median_rms"] = ik.median_rms;
  j["id_tau"] = mat(id.tau);
  j["id_residual_force_rms"] = id.residual_force_rms;
  return j;
}

Json identification(const std::string& subject, const std::string& session) {
  namespace bi = bodytwin::identify;
  bi::IdentificationJob job;
  bi::DynamometerChannels ch;
  ch.angle_unit = "deg";
  ch.angle_sign = -1;
  ch.angle_offset = -M_PI / 2;
  ch.torque_sign = -1;
  job.sessions.push_back({session, bi::SessionKind::Isokinetic, ch});
  job.fix = {"omega_max"};
  const bi::IdentificationOutput out = bi::run_identification(bodytwin::calib::load_subject(subject), job);
  Json values = Json::array();
  for (const auto& v : out.values)
    values.push_back({{"muscle", v.muscle}, {"name", v.name}, {"value", v.value}, {"se", v.se}, {"source", v.source}});
  return {{"values", values}, {"lines", out.lines}};
}

Json optimal_control(const std::string& name) {
  namespace ex = bodytwin::ocp::examples;
  const ex::WorkedExample& e = ex::worked_example(name);
  bodytwin::ocp::InitialGuess guess;
  const bodytwin::ocp::Problem pb = e.make(e.default_intervals, &guess);
  const bodytwin::ocp::Solution sol =
      bodytwin::ocp::solve(pb, ex::worked_example_options(e, "auto", 3000, 0, "hessian"), guess);
  Json j = Json::parse(bodytwin::ocp::results_json(pb, sol));
  Json states = Json::array();
  for (const auto& row : sol.stages.front().states) states.push_back(row);
  j["first_stage_states"] = states;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "dynamics") {
      std::cout << dynamics().dump() << "\n";
    } else if (mode == "motion" && argc == 6) {
      std::cout << motion(argv[2], argv[3], std::stol(argv[4]), std::stol(argv[5])).dump() << "\n";
    } else if (mode == "identify" && argc == 4) {
      std::cout << identification(argv[2], argv[3]).dump() << "\n";
    } else if (mode == "ocp" && argc == 3) {
      std::cout << optimal_control(argv[2]).dump() << "\n";
    } else if (mode == "recording" && argc == 3) {
      std::cout << recording(argv[2]).dump() << "\n";
    } else {
      std::cerr << "usage: python_reference dynamics | recording FILE | motion SUBJECT TRIAL FIRST LAST | identify "
                   "SUBJECT SESSION\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "python_reference: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
