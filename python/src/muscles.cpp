// Torque muscles (`bodytwin.TorqueMuscle`, `Curve`) and muscle sets (`MuscleSet`).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "model/muscle_plot.hpp"
#include "model/muscle_set.hpp"
#include "model/torque_muscle_data.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_model.hpp"

namespace bodytwin::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// f applied to every element of x; same shape as x (0-d for a scalar).
template <typename F>
py::array_t<double> map_array(const Array& x, F f) {
  py::array_t<double> out(std::vector<py::ssize_t>(x.shape(), x.shape() + x.ndim()));
  double* o = out.mutable_data();
  const double* in = x.data();
  for (py::ssize_t i = 0; i < x.size(); ++i) o[i] = f(in[i]);
  return out;
}

py::dict eval_dict(const TorqueMuscleEval& e) {
  py::dict d;
  d["joint_torque"] = e.joint_torque;
  d["fiber_torque"] = e.fiber_torque;
  d["ta"] = e.ta;
  d["tv"] = e.tv;
  d["tp"] = e.tp;
  d["fiber_angle"] = e.fiber_angle;
  d["omega_norm"] = e.omega_norm;
  d["dtau_dq"] = e.dtau_dq;
  d["dtau_dqdot"] = e.dtau_dqdot;
  d["dtau_da"] = e.dtau_da;
  return d;
}

/// The per-muscle entry of the muscle-set JSON file (units in the key names).
nlohmann::json muscle_json(const TorqueMuscle& m) {
  MuscleSet one;
  one.muscles.push_back(m);
  return muscle_set_to_json(one)["muscles"][0];
}

void bind_curve(py::module_& m) {
  py::class_<SegmentedQuinticBezier>(m, "Curve",
                                     "A normalized torque-muscle curve (a C2 chain of quintic Bezier sections), "
                                     "dimensionless; x is a fiber angle [rad] or a normalized velocity.")
      .def(
          "__call__",
          [](const SegmentedQuinticBezier& c, const Array& x) {
            return map_array(x, [&](double v) { return c.eval_slope(v).y; });
          },
          py::arg("x"), "f(x) for a number or an array of any shape (same shape out).")
      .def(
          "derivative",
          [](const SegmentedQuinticBezier& c, const Array& x) {
            return map_array(x, [&](double v) { return c.eval_slope(v).dy; });
          },
          py::arg("x"), "df/dx [1/unit of x] for a number or an array.")
      .def_property_readonly("x_min", &SegmentedQuinticBezier::x_min, "First knot's x; beyond it f is linear.")
      .def_property_readonly("x_max", &SegmentedQuinticBezier::x_max, "Last knot's x; beyond it f is linear.");
}

void bind_torque_muscle(py::module_& m) {
  py::class_<TorqueMuscle> c(m, "TorqueMuscle",
                             "One torque muscle: the lumped torque of the muscles turning one DoF one way, "
                             "tau = s_tau * tau_iso * [a*tA*tV + tP*(1 - beta*wn)] [N*m] (Millard's form of "
                             "Anderson et al. 2007).");
  c.def_property_readonly("name", &TorqueMuscle::name, "Muscle name, e.g. hip_flexion_r.extensor.")
      .def_property_readonly(
          "dof", [](const TorqueMuscle& t) { return t.params().dof; }, "DoF it acts on.")
      .def_property_readonly(
          "source", [](const TorqueMuscle& t) { return t.params().source; }, "Where its numbers come from (citation).")
      .def_property_readonly(
          "tau_iso", [](const TorqueMuscle& t) { return t.params().tau_iso; }, "Maximum isometric torque [N*m].")
      .def_property_readonly(
          "omega_max", [](const TorqueMuscle& t) { return t.params().omega_max; },
          "Maximum concentric angular velocity [rad/s].")
      .def_property_readonly(
          "torque_sign", [](const TorqueMuscle& t) { return t.params().torque_sign; },
          "+1 if it drives its DoF positive, -1 if negative.")
      .def(
          "to_dict", [](const TorqueMuscle& t) { return to_python(muscle_json(t)); },
          "Every parameter as in the muscle-set JSON file (units in the keys: tau_iso_Nm, omega_max_rad_s, ..._rad).")
      .def_property_readonly("active_curve", &TorqueMuscle::active_curve,
                             "Active torque-angle curve A(theta) against the active fiber angle [rad].")
      .def_property_readonly("velocity_curve", &TorqueMuscle::velocity_curve,
                             "Torque-velocity curve V(wn) against the normalized velocity wn = omega/omega_max.")
      .def_property_readonly(
          "passive_curve",
          [](const TorqueMuscle& t) -> py::object {
            if (t.passive_curve().empty()) return py::none();
            return py::cast(t.passive_curve());
          },
          "Passive torque-angle curve P(theta) against the fiber angle [rad], None if the muscle has none.")
      .def("joint_torque", py::vectorize([](const TorqueMuscle* t, double q, double qdot, double a) {
             return t->joint_torque(q, qdot, a);
           }),
           py::arg("q"), py::arg("qdot"), py::arg("activation"),
           "Joint torque [N*m] at angle q [rad], velocity qdot [rad/s] and activation in [0, 1]; numbers or "
           "arrays (broadcast).")
      .def(
          "evaluate",
          [](const TorqueMuscle& t, double q, double qdot, double a) { return eval_dict(t.evaluate(q, qdot, a)); },
          py::arg("q"), py::arg("qdot") = 0.0, py::arg("activation") = 1.0,
          "One evaluation as a dict with the keys of `bodytwin muscle eval`: joint_torque and fiber_torque "
          "[N*m], ta, tv, tp (blended normalized curves), fiber_angle [rad], omega_norm, dtau_dq [N*m/rad], "
          "dtau_dqdot [N*m*s/rad], dtau_da [N*m]; q [rad], qdot [rad/s], activation in [0, 1].")
      .def(
          "curves",
          [](const TorqueMuscle& t, const Array& q, double qdot) {
            const auto part = [&](double TorqueMuscleEval::*field) {
              return map_array(q, [&](double v) { return t.evaluate(v, qdot, 1.0).*field; });
            };
            py::dict d;
            d["fiber_angle"] = part(&TorqueMuscleEval::fiber_angle);
            d["ta"] = part(&TorqueMuscleEval::ta);
            d["tv"] = part(&TorqueMuscleEval::tv);
            d["tp"] = part(&TorqueMuscleEval::tp);
            return d;
          },
          py::arg("q"), py::arg("qdot") = 0.0,
          "The blended curves over joint angles q [rad] (array) at velocity qdot [rad/s]: a dict of arrays "
          "fiber_angle [rad], ta, tv, tp (dimensionless), for plotting.")
      .def(
          "activation_for_torque",
          [](const TorqueMuscle& t, double tau, double q, double qdot) {
            const ActivationForTorque r = t.activation_for_torque(tau, q, qdot);
            py::dict d;
            d["activation"] = r.valid ? py::cast(r.activation) : py::none();
            d["valid"] = r.valid;
            d["feasible"] = r.feasible;
            return d;
          },
          py::arg("tau"), py::arg("q"), py::arg("qdot") = 0.0,
          "The activation that produces joint torque tau [N*m] at q [rad], qdot [rad/s]: a dict activation "
          "(None when no activation changes the torque), valid, feasible (0 <= a <= 1).")
      .def("curves_svg", &muscle_curves_svg, "SVG picture of the three curves (as `bodytwin muscle plot`), as text.")
      .def("__repr__", [](const TorqueMuscle& t) {
        return "<bodytwin.TorqueMuscle '" + t.name() + "': tau_iso " + std::to_string(t.params().tau_iso) + " N*m>";
      });
  m.def("muscle_data_sets", &muscle_data_sets, "Names of the published muscle data sets.");
  m.def("muscle_data_set_muscles", &muscle_data_set_muscles, py::arg("set"),
        "Muscle names of one data set; raises InputError for an unknown set.");
  m.def(
      "muscle_from_data_set",
      [](const std::string& set, const std::string& muscle, double mass, double height) {
        return TorqueMuscle(muscle_from_data_set(set, muscle, mass, height));
      },
      py::arg("set"), py::arg("muscle"), py::arg("mass") = 75.0, py::arg("height") = 1.75,
      "One muscle of a data set (anderson2007, gymnast, lifting2017, unit), anderson2007 scaled to the "
      "subject's mass [kg] and height [m]; as `bodytwin muscle eval --set SET --muscle NAME`.");
}

TorqueMuscle muscle_at(const MuscleSet& s, const py::object& key) {
  int i = -1;
  if (py::isinstance<py::str>(key)) {
    const auto name = key.cast<std::string>();
    i = s.index(name);
    if (i < 0) throw py::key_error("muscle set: no muscle '" + name + "'; see MuscleSet.names");
  } else {
    i = key.cast<int>();
    if (i < 0) i += s.size();
    if (i < 0 || i >= s.size()) throw py::index_error("muscle set: index out of range");
  }
  return s.muscles[i];
}

void bind_muscle_set(py::module_& m) {
  py::class_<MuscleSet>(m, "MuscleSet", "Torque muscles for a model's DoFs (the 39-DoF template: 66).")
      .def("__len__", &MuscleSet::size, "Number of muscles.")
      .def("__getitem__", &muscle_at, py::arg("key"), "A muscle (a copy) by name or index.")
      .def_property_readonly(
          "names",
          [](const MuscleSet& s) {
            std::vector<std::string> n;
            for (const auto& mu : s.muscles) n.push_back(mu.name());
            return n;
          },
          "Muscle names in set order (the order of activation vectors).")
      .def_readonly("subject_mass", &MuscleSet::subject_mass, "Mass the set was made for [kg] (0 = unknown).")
      .def_readonly("subject_height", &MuscleSet::subject_height, "Height the set was made for [m] (0 = unknown).")
      .def(
          "evaluate",
          [](const MuscleSet& s, const PyModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& a) {
            MuscleSetEval e;
            evaluate_muscle_set(s, muscle_dofs(s, model.model.dof_name), q, qd, a, e);
            return py::make_tuple(e.tau, e.dtau_dq, e.dtau_dqdot, e.dtau_da);
          },
          py::arg("model"), py::arg("q"), py::arg("qdot"), py::arg("activation"),
          "All muscles on `model`'s DoFs: a tuple (tau (nv,) [N*m], dtau/dq diagonal (nv,) [N*m/rad], "
          "dtau/dqdot diagonal (nv,) [N*m*s/rad], dtau/da (len(set),) [N*m]) for q [rad], qdot [rad/s] (nv,) and "
          "activations (len(set),) in [0, 1]. Raises ModelError for a muscle whose DoF the model lacks.")
      .def(
          "to_dict", [](const MuscleSet& s) { return to_python(muscle_set_to_json(s)); },
          "The set as the muscle-set JSON file's object (format bodytwin-muscles v1, SI units in the keys).")
      .def(
          "save", [](const MuscleSet& s, const std::string& path) { save_muscle_set(s, path); }, py::arg("path"),
          "Writes the set as JSON (bodytwin-muscles v1) to `path` atomically.")
      .def_static(
          "from_dict",
          [](const py::object& d, const std::string& where) { return muscle_set_from_json(from_python(d), where); },
          py::arg("d"), py::arg("where") = "<dict>",
          "A set from the JSON file's object (as to_dict gives); raises ParseError naming `where` and the field.");
  m.def(
      "fullbody_muscle_set",
      [](double mass, double height, const std::string& leg_set) {
        FullBodyMuscleOptions o;
        o.mass_kg = mass;
        o.height_m = height;
        o.leg_set = leg_set;
        return fullbody_muscle_set(o);
      },
      py::arg("mass") = 75.0, py::arg("height") = 1.75, py::arg("leg_set") = "anderson2007",
      "The 66-muscle set of the 39-DoF template for a subject's mass [kg] and height [m]; leg_set "
      "'anderson2007' or 'gymnast' (hip, knee, ankle flexion). As `bodytwin muscle set`.");
  m.def("load_muscle_set", &load_muscle_set, py::arg("path"),
        "Reads a muscle-set JSON file (bodytwin-muscles v1); raises InputError / ParseError naming the file.");
}

}  // namespace

void bind_muscles(py::module_& m) {
  bind_curve(m);
  bind_torque_muscle(m);
  bind_muscle_set(m);
}

}  // namespace bodytwin::python
