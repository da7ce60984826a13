// The `_bodytwin` extension module, its exceptions (mirroring core/error.hpp,
// with the same one-line messages) and the helpers the binding files share;
// the `bodytwin` package (python/bodytwin/) re-exports it.
#include "core/error.hpp"
#include "python/src/bindings.hpp"

namespace bodytwin::python {

namespace {

/// The Python types, created once in bind_errors (module-lifetime objects).
struct ErrorTypes {
  PyObject* error = nullptr;
  PyObject* input = nullptr;
  PyObject* parse = nullptr;
  PyObject* model = nullptr;
  PyObject* numerical = nullptr;
};
ErrorTypes& types() {
  static ErrorTypes t;
  return t;
}

PyObject* new_type(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("bodytwin.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps a reference
  return type;
}

}  // namespace

void bind_errors(py::module_& m) {
  ErrorTypes& t = types();
  t.error = new_type(m, "Error", PyExc_Exception, "Base of every error bodytwin reports (one-line message).");
  t.input = new_type(m, "InputError", t.error, "A file, argument or value cannot be used as it is.");
  t.parse = new_type(m, "ParseError", t.input,
                     "A file could not be read or parsed; the message names the file and the line or offset.");
  t.model = new_type(m, "ModelError", t.error, "A model is inconsistent (unknown name, bad parent, bad inertia).");
  t.numerical = new_type(m, "NumericalError", t.error,
                         "A numerical method could not produce a usable answer; the message says what was tried.");
  // One translator that tries the most derived type first, so a ParseError is
  // never reported as its base InputError.
  py::register_exception_translator([](std::exception_ptr p) {
    const ErrorTypes& e = types();
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParseError& x) {
      PyErr_SetString(e.parse, x.what());
    } catch (const InputError& x) {
      PyErr_SetString(e.input, x.what());
    } catch (const ModelError& x) {
      PyErr_SetString(e.model, x.what());
    } catch (const NumericalError& x) {
      PyErr_SetString(e.numerical, x.what());
    } catch (const Error& x) {
      PyErr_SetString(e.error, x.what());
    }
  });
}

void warn_all(const std::vector<std::string>& warnings) {
  for (const auto& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 2) < 0) throw py::error_already_set();
}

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
  bodytwin::python::bind_identification(m);
  bodytwin::python::bind_optimal_control(m);
  bodytwin::python::bind_studies(m);
}
