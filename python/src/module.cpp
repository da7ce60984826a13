// The `_bodytwin` extension module; the `bodytwin` package (python/bodytwin/)
// re-exports it with the pure-Python helpers.
#include "python/src/bindings.hpp"

namespace bodytwin::python {

py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

nlohmann::json from_python(const py::object& o) {
  return nlohmann::json::parse(py::module_::import("json").attr("dumps")(o).cast<std::string>());
}

std::function<void(const std::string&)> python_progress(const py::object& callback) {
  if (callback.is_none()) return {};
  // A handle, not an object: the library may copy the function while the GIL
  // is released, and copying a handle touches no reference count. The caller's
  // argument keeps the callable alive for the call.
  const py::handle h = callback;
  return [h](const std::string& line) {
    py::gil_scoped_acquire gil;
    h(line);
  };
}

}  // namespace bodytwin::python

PYBIND11_MODULE(_bodytwin, m) {
  m.doc() =
      "bodytwin's C++ library for Python: models and dynamics, torque muscles, recordings. SI units "
      "throughout (m, kg, s, rad, N, N*m), as in C++.";
  bodytwin::python::bind_errors(m);
  bodytwin::python::bind_model(m);
  bodytwin::python::bind_muscles(m);
  bodytwin::python::bind_recording(m);
  bodytwin::python::bind_processing(m);
  bodytwin::python::bind_calibration(m);
  bodytwin::python::bind_motion(m);
}
