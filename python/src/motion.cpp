// Inverse kinematics and inverse dynamics of measured motions.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "calib/inverse_dynamics.hpp"
#include "calib/inverse_kinematics.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_model.hpp"

namespace bodytwin::python {
namespace {

using namespace calib;

py::dict ik(const PyModel& model, const Recording& trial, const std::map<std::string, double>& weights,
            long first_frame, long last_frame, bool sagittal, int max_iterations, const py::object& progress) {
  IkOptions o;
  o.weights = weights;
  o.first_frame = first_frame;
  o.last_frame = last_frame;
  o.sagittal = sagittal;
  o.max_iterations = max_iterations;
  IkSummary s;
  {
    const Progress report = python_progress(progress);
    py::gil_scoped_release release;
    s = inverse_kinematics(model.model, trial, o, report);
  }
  const auto n = static_cast<Eigen::Index>(s.frames.size());
  Eigen::VectorXd time(n), rms(n), largest(n);
  std::vector<bool> solved(n), converged(n);
  std::vector<std::string> worst(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const IkFrame& f = s.frames[i];
    time[i] = f.time;
    rms[i] = f.rms;
    largest[i] = f.max;
    solved[i] = f.solved;
    converged[i] = f.converged;
    worst[i] = f.worst;
  }
  py::dict d;
  d["dofs"] = s.dofs;
  d["time"] = time;
  d["q"] = s.q;
  d["rms"] = rms;
  d["max"] = largest;
  d["worst"] = worst;
  d["solved"] = solved;
  d["converged"] = converged;
  d["markers"] = s.markers;
  d["held"] = s.held;
  d["median_rms"] = s.median_rms;
  d["worst_rms"] = s.worst_rms;
  d["warnings"] = s.warnings;
  return d;
}

py::dict id(const PyModel& model, const std::vector<double>& time, const Eigen::MatrixXd& q, const Recording* forces,
            double filter_hz, int filter_order, double contact_force, double max_cop_distance) {
  IdOptions o;
  o.filter_hz = filter_hz;
  o.filter_order = filter_order;
  o.contact_force = contact_force;
  o.max_cop_distance = max_cop_distance;
  const Recording none;
  IdSummary s;
  {
    py::gil_scoped_release release;
    s = inverse_dynamics(model.model, time, q, forces ? *forces : none, o);
  }
  py::list contacts;
  for (const auto& c : s.contacts)
    contacts.append(py::dict(py::arg("plate") = c.plate, py::arg("body") = c.body, py::arg("samples") = c.samples,
                             py::arg("unassigned") = c.unassigned));
  py::dict d;
  d["dofs"] = s.dofs;
  d["time"] = Eigen::Map<const Eigen::VectorXd>(s.time.data(), s.time.size()).eval();
  d["q"] = s.q;
  d["qdot"] = s.qd;
  d["qddot"] = s.qdd;
  d["tau"] = s.tau;
  d["contacts"] = contacts;
  d["residual_force_rms"] = s.residual_force_rms;
  d["residual_moment_rms"] = s.residual_moment_rms;
  d["supported_force_rms"] = s.supported_force_rms;
  d["supported_moment_rms"] = s.supported_moment_rms;
  d["supported_samples"] = s.supported_samples;
  d["body_weight"] = s.body_weight;
  d["model_mass"] = s.model_mass;
  d["plate_mass"] = s.plate_mass;
  d["plate_mass_samples"] = s.plate_mass_samples;
  d["warnings"] = s.warnings;
  return d;
}

}  // namespace

void bind_motion(py::module_& m) {
  m.def("inverse_kinematics", &ik, py::arg("model"), py::arg("trial"),
        py::arg("weights") = std::map<std::string, double>{}, py::arg("first_frame") = 0, py::arg("last_frame") = -1,
        py::arg("sagittal") = false, py::arg("max_iterations") = 100, py::arg("progress") = py::none(),
        "Inverse kinematics, as `bodytwin ik`: the model's markers fitted to the trial's frame by frame "
        "(weighted least squares, joint limits as bounds, warm start); weights by marker name (default 1); "
        "frames first_frame..last_frame (0-based, inclusive; -1 = the last); sagittal fits x and z only and "
        "holds the out-of-plane DoFs at 0. Returns a dict dofs, time (frames,) [s], q (frames, nv) [rad | m] "
        "(NaN rows for unsolved frames), rms and max marker error per frame [m], worst (marker), solved, "
        "converged, markers used, held DoFs, median_rms and worst_rms [m], warnings. The GIL is released "
        "while it runs; progress: None or a callable receiving one line at a time.");
  m.def("inverse_dynamics", &id, py::arg("model"), py::arg("time"), py::arg("q"), py::arg("forces") = nullptr,
        py::arg("filter_hz") = 6.0, py::arg("filter_order") = 4, py::arg("contact_force") = 20.0,
        py::arg("max_cop_distance") = 0.25,
        "Inverse dynamics of a motion, as `bodytwin id`: time (samples,) [s] uniform, q (samples, nv) [rad | m] "
        "from inverse_kinematics (finite rows), forces a Recording with the force plates (None: gravity and "
        "inertia only), each plate applied to the foot nearest its centre of pressure (within "
        "max_cop_distance [m], above contact_force [N]); motion and plates low-passed at filter_hz [Hz] "
        "(0 = none). Returns a dict dofs, time, q, qdot, qddot, tau (samples, nv) [SI], contacts (plate, body, "
        "samples, unassigned), residual_force_rms [N], residual_moment_rms [N*m] (the root's residuals), "
        "supported_force_rms [N], supported_moment_rms [N*m] and supported_samples (over the samples in which "
        "the plates see every foot on the ground), body_weight [N], model_mass [kg], plate_mass [kg] (the mass "
        "the plates imply over those samples, F = m (g + a_com); NaN without them), plate_mass_samples, "
        "warnings.");
}

}  // namespace bodytwin::python
