#pragma once
/// \file
/// The parts of the `_bodytwin` extension module, one bind function per
/// source file, called in this order by module.cpp (errors first: the later
/// parts raise them), and the helpers they share.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace bodytwin::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_model(py::module_& m);
void bind_muscles(py::module_& m);
void bind_recording(py::module_& m);
void bind_processing(py::module_& m);
void bind_calibration(py::module_& m);
void bind_motion(py::module_& m);
void bind_identification(py::module_& m);
void bind_optimal_control(py::module_& m);
void bind_studies(py::module_& m);

/// nlohmann JSON as Python objects and back (through Python's json module:
/// one parser for every nesting and number type).
py::object to_python(const nlohmann::json& j);
nlohmann::json from_python(const py::object& o);

/// The `name` (or any string member) of every element, in order: the names
/// lists of models, recordings and muscle sets.
template <typename T>
std::vector<std::string> names_of(const std::vector<T>& items, std::string T::*member) {
  std::vector<std::string> out;
  out.reserve(items.size());
  for (const auto& item : items) out.push_back(item.*member);
  return out;
}

/// A Python callable (or None) as a library Progress: each line is passed to
/// it with the GIL held, so it may be called from a section that released it.
std::function<void(const std::string&)> python_progress(const py::object& callback);

/// Warnings a reader collected, given to Python's `warnings.warn` (category
/// UserWarning) so that a script sees them as the CLI user does on stderr.
void warn_all(const std::vector<std::string>& warnings);

}  // namespace bodytwin::python
