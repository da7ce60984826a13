// `bodytwin.Model`: URDF and template models, their description and the
// dynamics algorithms on numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>

#include "model/aba_derivatives.hpp"
#include "model/crba.hpp"
#include "model/fullbody_template.hpp"
#include "model/model_info.hpp"
#include "model/nle.hpp"
#include "model/urdf.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_model.hpp"

namespace bodytwin::python {

PyModel::PyModel(Model m) : model(std::move(m)), data(model) {}
PyModel::~PyModel() = default;

namespace {

// Read-only views: numpy float64 1-D arrays pass without a copy; lists and
// other dtypes are converted once.
using VecIn = Eigen::Ref<const Eigen::VectorXd>;

UrdfOptions urdf_options(const std::string& base) {
  UrdfOptions o;
  o.base = parse_urdf_base(base, "base");
  return o;
}

/// External forces: None, or an (nv × 6) array of one spatial force per body,
/// [moment about the world origin (N·m); force (N)], world frame.
std::vector<Vec6<double>> external_forces(const py::object& f_ext, int nv) {
  std::vector<Vec6<double>> f;
  if (f_ext.is_none()) return f;
  const auto a = f_ext.cast<Eigen::MatrixXd>();
  if (a.cols() != 6 || a.rows() != nv)
    throw InputError("f_ext: has shape (" + std::to_string(a.rows()) + ", " + std::to_string(a.cols()) +
                     ") but the model needs (" + std::to_string(nv) +
                     ", 6): one [moment; force] row per body, world frame");
  f.resize(nv);
  for (int i = 0; i < nv; ++i) f[i] = a.row(i).transpose();
  return f;
}

py::array_t<double> array_of(const std::vector<double>& v) { return py::array_t<double>(v.size(), v.data()); }

std::unique_ptr<PyModel> read_urdf(const std::string& path, const std::string& base) {
  std::vector<std::string> warnings;
  Model m;
  {
    py::gil_scoped_release release;  // file reading and urdfdom parsing
    m = load_urdf(path, urdf_options(base), &warnings);
  }
  auto out = std::make_unique<PyModel>(std::move(m));
  out->warnings = warnings;
  warn_all(warnings);
  return out;
}

std::unique_ptr<PyModel> make_template(double stature, double mass, const std::string& sex) {
  return std::make_unique<PyModel>(build_fullbody_model(generic_dimensions(stature, mass, parse_sex(sex))));
}

void bind_description(py::class_<PyModel>& c) {
  c.def_property_readonly(
       "name", [](const PyModel& p) { return p.model.name; }, "Model name (URDF robot name).")
      .def_property_readonly(
          "nq", [](const PyModel& p) { return p.model.nq(); }, "Number of joint coordinates.")
      .def_property_readonly(
          "nv", [](const PyModel& p) { return p.model.nv(); }, "Number of DoFs (= nq: one single-DoF joint per body).")
      .def_property_readonly(
          "dof_names", [](const PyModel& p) { return p.model.dof_name; },
          "Coordinate names in model order (the order of every q, qdot, tau vector).")
      .def_property_readonly(
          "body_names", [](const PyModel& p) { return p.model.body_name; },
          "Movable body (URDF child link) names, one per DoF.")
      .def_property_readonly(
          "marker_names", [](const PyModel& p) { return names_of(p.model.markers, &MarkerTpl<double>::name); },
          "Names of the model's markers.")
      .def_property_readonly(
          "segment_names", [](const PyModel& p) { return names_of(p.model.segments, &Segment::name); },
          "Names of the anatomical segments (e.g. thigh_r).")
      .def_property_readonly(
          "total_mass", [](const PyModel& p) { return p.model.total_mass(); }, "Total mass [kg].")
      .def_property_readonly(
          "q_min", [](const PyModel& p) { return array_of(p.model.q_min); },
          "Lower position limits [rad | m], -inf where none.")
      .def_property_readonly(
          "q_max", [](const PyModel& p) { return array_of(p.model.q_max); },
          "Upper position limits [rad | m], +inf where none.")
      .def_property_readonly(
          "qdot_max", [](const PyModel& p) { return array_of(p.model.qd_max); },
          "Velocity limits [rad/s | m/s], inf where none.")
      .def_property_readonly(
          "tau_max", [](const PyModel& p) { return array_of(p.model.tau_max); },
          "Effort limits [N*m | N], inf where none.")
      .def_property(
          "gravity", [](const PyModel& p) { return Eigen::Vector3d(p.model.gravity); },
          [](PyModel& p, const Eigen::Vector3d& g) { p.model.gravity = g; },
          "Gravity in the world frame [m/s^2] (default (0, 0, -9.81)).")
      .def_property_readonly(
          "warnings", [](const PyModel& p) { return p.warnings; },
          "What the URDF reader reported while loading (one line each).")
      .def(
          "dof_index", [](const PyModel& p, const std::string& dof) { return p.model.require_dof(dof); },
          py::arg("dof"), "Index of a DoF by name; raises ModelError naming the model's DoFs if absent.")
      .def(
          "info", [](const PyModel& p) { return to_python(model_info_json(p.model)); },
          "Description as a dict with the keys of `bodytwin model info --json`: name, nv, dof_names, bodies, "
          "total_mass_kg [kg], markers, segments (name, link, mass_kg), groups (name, dofs, order).")
      .def(
          "to_urdf", [](const PyModel& p) { return to_urdf(p.model); },
          "The URDF text (lengths m, masses kg, inertias kg*m^2; 17 significant digits, exact round trip).")
      .def(
          "save_urdf",
          [](const PyModel& p, const std::string& path) {
            py::gil_scoped_release release;
            save_urdf(p.model, path);
          },
          py::arg("path"), "Writes the model as URDF to `path` atomically (SI units, exact round trip).")
      .def("__repr__", [](const PyModel& p) {
        return "<bodytwin.Model '" + p.model.name + "': " + std::to_string(p.model.nv()) + " DoFs, " +
               std::to_string(p.model.total_mass()) + " kg>";
      });
}

void bind_dynamics(py::class_<PyModel>& c) {
  // The GIL stays held: the calls take microseconds, and holding it keeps two
  // Python threads from sharing the model's workspace mid-call.
  c.def(
       "rnea",
       [](PyModel& p, const VecIn& q, const VecIn& qd, const VecIn& qdd, const py::object& f_ext) {
         if (f_ext.is_none()) return Eigen::VectorXd(rnea(p.model, p.data, q, qd, qdd));
         return Eigen::VectorXd(rnea(p.model, p.data, q, qd, qdd, external_forces(f_ext, p.model.nv())));
       },
       py::arg("q"), py::arg("qdot"), py::arg("qddot"), py::arg("f_ext") = py::none(),
       "Inverse dynamics (recursive Newton-Euler): joint torques tau [N*m | N] (nv,) for positions q "
       "[rad | m], velocities qdot [rad/s | m/s] and accelerations qddot [rad/s^2 | m/s^2] (each (nv,), model "
       "order). f_ext: None or (nv, 6), one external spatial force per body, [moment about the world origin "
       "(N*m); force (N)] in the world frame.")
      .def(
          "_time_rnea",
          [](PyModel& p, const VecIn& q, const VecIn& qd, const VecIn& qdd, int calls) {
            const auto start = std::chrono::steady_clock::now();
            for (int k = 0; k < calls; ++k) rnea(p.model, p.data, q, qd, qdd);
            const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
            return elapsed.count() / std::max(calls, 1);
          },
          py::arg("q"), py::arg("qdot"), py::arg("qddot"), py::arg("calls"),
          "Seconds per rnea call timed in a C++ loop (no Python in between): the baseline of "
          "bench/bench_python_rnea.py, which subtracts it from the time per call from Python.")
      .def(
          "crba", [](PyModel& p, const VecIn& q) { return Eigen::MatrixXd(crba(p.model, p.data, q)); }, py::arg("q"),
          "Joint-space mass matrix M(q) (nv, nv), symmetric positive definite [kg, kg*m, kg*m^2], for "
          "positions q [rad | m] (composite rigid-body algorithm).")
      .def(
          "aba",
          [](PyModel& p, const VecIn& q, const VecIn& qd, const VecIn& tau, const py::object& f_ext) {
            if (f_ext.is_none()) return Eigen::VectorXd(aba(p.model, p.data, q, qd, tau));
            return Eigen::VectorXd(aba(p.model, p.data, q, qd, tau, external_forces(f_ext, p.model.nv())));
          },
          py::arg("q"), py::arg("qdot"), py::arg("tau"), py::arg("f_ext") = py::none(),
          "Forward dynamics (articulated-body algorithm): accelerations qddot [rad/s^2 | m/s^2] (nv,) for q "
          "[rad | m], qdot [rad/s | m/s] and joint torques tau [N*m | N]; f_ext as in rnea.")
      .def(
          "nonlinear_effects",
          [](PyModel& p, const VecIn& q, const VecIn& qd) {
            return Eigen::VectorXd(nonlinear_effects(p.model, p.data, q, qd));
          },
          py::arg("q"), py::arg("qdot"),
          "Coriolis, centrifugal and gravity torques C(q, qdot) qdot + g(q) [N*m | N] (nv,) for q [rad | m] and "
          "qdot [rad/s | m/s].")
      .def(
          "gravity_torques",
          [](PyModel& p, const VecIn& q) { return Eigen::VectorXd(gravity_torques(p.model, p.data, q)); }, py::arg("q"),
          "Gravity torques g(q) [N*m | N] (nv,) for positions q [rad | m].")
      .def(
          "aba_derivatives",
          [](PyModel& p, const VecIn& q, const VecIn& qd, const VecIn& tau, const py::object& f_ext) {
            if (!p.derivatives) p.derivatives = std::make_unique<AbaDerivatives>(p.model);
            AbaDerivatives& w = *p.derivatives;
            forward_dynamics_derivatives(p.model, w, q, qd, tau, external_forces(f_ext, p.model.nv()));
            return py::make_tuple(Eigen::VectorXd(w.qdd), Eigen::MatrixXd(w.dqdd_dq), Eigen::MatrixXd(w.dqdd_dqd),
                                  Eigen::MatrixXd(w.dqdd_dtau));
          },
          py::arg("q"), py::arg("qdot"), py::arg("tau"), py::arg("f_ext") = py::none(),
          "Forward dynamics and its Jacobians, analytically: a tuple (qddot (nv,) [rad/s^2 | m/s^2], "
          "d qddot/d q (nv, nv) [1/s^2], d qddot/d qdot (nv, nv) [1/s], d qddot/d tau = M^-1 (nv, nv) "
          "[1/kg, 1/(kg*m^2)]) for q [rad | m], qdot [rad/s | m/s], tau [N*m | N]; f_ext as in rnea, held fixed "
          "in the world. Raises NumericalError if M(q) is not positive definite.");
}

}  // namespace

void bind_model(py::module_& m) {
  py::class_<PyModel> c(m, "Model",
                        "A multibody model (a constant description) with its own workspace for the dynamics. SI "
                        "units; every vector is in model order (dof_names). A Model serves one call at a time: "
                        "do not share one between threads.");
  bind_description(c);
  bind_dynamics(c);
  m.def("load_urdf", &read_urdf, py::arg("path"), py::arg("base") = "auto",
        "Reads a URDF model (lengths m, masses kg, inertias kg*m^2, angles rad). base: 'auto' (a root link with "
        "mass floats on a 6-DoF root, a massless one is fixed), 'fixed' or 'floating'. Raises InputError / "
        "ParseError naming the file and line, ModelError for non-physical inertias.");
  m.def(
      "parse_urdf",
      [](const std::string& xml, const std::string& source, const std::string& base) {
        std::vector<std::string> warnings;
        auto out = std::make_unique<PyModel>(parse_urdf(xml, source, urdf_options(base), &warnings));
        out->warnings = warnings;
        warn_all(warnings);
        return out;
      },
      py::arg("xml"), py::arg("source") = "<string>", py::arg("base") = "auto",
      "A model from URDF text; `source` names it in error messages; base as in load_urdf.");
  m.def("fullbody_template", &make_template, py::arg("stature") = 1.75, py::arg("mass") = 75.0, py::arg("sex") = "male",
        "The generic 39-DoF full-body model (33 rotational DoFs and a 6-DoF floating root), De Leva 1996 "
        "proportions and inertia for stature [m] (0.5-2.6) and mass [kg] (5-400); sex 'male' or 'female'. As "
        "`bodytwin model template`.");
}

}  // namespace bodytwin::python
