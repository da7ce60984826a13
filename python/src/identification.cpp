// Identification of a person's torque-muscle pair from dynamometer sessions
// or inverse-dynamics motion trials (identify/identification_job.hpp).
#include <pybind11/stl.h>

#include "calib/subject.hpp"
#include "core/error.hpp"
#include "identify/identification_job.hpp"
#include "model/muscle_set.hpp"
#include "python/src/bindings.hpp"

namespace bodytwin::python {
namespace {

using identify::SessionKind;

/// Runs `job` for the subject file and returns the result as a dict (see the docstring).
py::dict identification(const std::string& subject_path, const identify::IdentificationJob& job,
                        const py::object& progress) {
  const calib::SubjectDescription subject = calib::load_subject(subject_path);
  if (job.sessions.empty() == job.inverse_dynamics.empty())
    throw InputError(
        "identify_muscles: give dynamometer sessions (isokinetic, isometric, passive) or "
        "inverse_dynamics motion files, one of the two");
  identify::IdentificationOutput out;
  {
    const Progress report = python_progress(progress);
    py::gil_scoped_release release;  // Ceres fits and their covariance
    out = identify::run_identification(subject, job, report);
  }
  py::list values;
  for (const auto& v : out.values)
    values.append(py::dict(py::arg("muscle") = v.muscle, py::arg("name") = v.name, py::arg("value") = v.value,
                           py::arg("start") = v.start, py::arg("se") = v.se, py::arg("data_se") = v.data_se,
                           py::arg("source") = v.source, py::arg("identifiable") = v.identifiable,
                           py::arg("test") = v.test));
  py::dict d;
  d["method"] = out.method;
  d["values"] = values;
  d["summary"] = to_python(out.summary);
  d["lines"] = out.lines;
  d["warnings"] = out.warnings;
  d["files"] = out.files;
  const auto muscles = out.files.find("muscles.json");
  if (muscles != out.files.end())
    d["muscles"] = py::cast(muscle_set_from_json(nlohmann::json::parse(muscles->second), "muscles.json"));
  return d;
}

}  // namespace

void bind_identification(py::module_& m) {
  m.def(
      "identify_muscles",
      [](const std::string& subject, const std::string& joint, const std::string& side,
         const std::vector<std::string>& isokinetic, const std::vector<std::string>& isometric,
         const std::vector<std::string>& passive, const std::vector<std::string>& inverse_dynamics,
         const std::string& angle_channel, const std::string& torque_channel, const std::string& angle_unit,
         const std::string& torque_unit, int angle_sign, double angle_offset, int torque_sign,
         const std::string& gravity, double prior_weight, double torque_sd, const std::vector<std::string>& fix,
         const std::string& set, const py::object& progress) {
        identify::DynamometerChannels ch;
        ch.angle = angle_channel;
        ch.torque = torque_channel;
        ch.angle_unit = angle_unit;
        ch.torque_unit = torque_unit;
        ch.angle_sign = angle_sign;
        ch.angle_offset = angle_offset;
        ch.torque_sign = torque_sign;
        identify::IdentificationJob job;
        job.joint = joint;
        job.side = side;
        job.set = set;
        job.gravity = gravity;
        job.prior_weight = prior_weight;
        job.torque_sd = torque_sd;
        job.fix = fix;
        job.inverse_dynamics = inverse_dynamics;
        job.motion.angle_sign = angle_sign;
        job.motion.torque_sign = torque_sign;
        job.motion.angle_offset = angle_offset;
        for (const auto& f : isokinetic) job.sessions.push_back({f, SessionKind::Isokinetic, ch});
        for (const auto& f : isometric) job.sessions.push_back({f, SessionKind::Isometric, ch});
        for (const auto& f : passive) job.sessions.push_back({f, SessionKind::Passive, ch});
        return identification(subject, job, progress);
      },
      py::arg("subject"), py::arg("joint") = "knee", py::arg("side") = "right",
      py::arg("isokinetic") = std::vector<std::string>{}, py::arg("isometric") = std::vector<std::string>{},
      py::arg("passive") = std::vector<std::string>{}, py::arg("inverse_dynamics") = std::vector<std::string>{},
      py::arg("angle_channel") = "Angle", py::arg("torque_channel") = "Torque", py::arg("angle_unit") = "",
      py::arg("torque_unit") = "", py::arg("angle_sign") = 1, py::arg("angle_offset") = 0.0, py::arg("torque_sign") = 1,
      py::arg("gravity") = "limb", py::arg("prior_weight") = 1.0, py::arg("torque_sd") = 3.0,
      py::arg("fix") = std::vector<std::string>{}, py::arg("set") = "anderson2007", py::arg("progress") = py::none(),
      "A person's torque-muscle pair of DoF <joint>_flexion_<r|l> (joint knee, hip, ankle or lumbar) fitted with "
      "Ceres, as `bodytwin identify-muscles`: to dynamometer sessions (isokinetic, isometric, passive: C3D "
      "analog channels or CSV files; channel names, angle_unit 'deg'|'rad', torque_unit 'Nm'|'Nmm'|'kNm' ('' = "
      "as the file states), signs, angle_offset [rad] subtracted after sign and unit; gravity 'limb'|'fit'|'none'; "
      "fix: parameter names kept at the population value) or to inverse_dynamics motion CSVs (time [s], q_DOF "
      "[rad], qdot_DOF [rad/s], tau_DOF [N*m]; the same signs and offset; torque_sd [N*m]). The subject file "
      "gives mass [kg] and stature [m]; priors from `set` (anderson2007 or gymnast; lumbar: gymnast). Returns "
      "a dict method, values (muscle, name, value, start, se and data_se (standard errors, in the parameter's "
      "unit: N*m, rad/s, rad or 1), source 'fit'|'prior'|'fixed', identifiable, test), summary (the "
      "'identification' object of muscles.json), lines (the CLI's summary lines), warnings, files (muscles.json "
      "and the SVG plots, name -> text) and muscles (the identified MuscleSet). The GIL is released during the "
      "fit; progress: None or a callable receiving one line per stage.");
}

}  // namespace bodytwin::python
