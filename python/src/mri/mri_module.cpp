// `bodytwin._bodytwin_mri`: MRI inertia from Python, a module of its own because
// it links OpenCV and PCL (through bodytwin_mri), which the rest of bodytwin
// never loads; `bodytwin.mri_inertia` imports it on its first call.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include "calib/mri/mri_inertia.hpp"
#include "calib/mri/nifti.hpp"
#include "core/error.hpp"
#include "python/src/py_model.hpp"

namespace py = pybind11;

namespace bodytwin::python {
namespace {

/// Runs `f`, turning bodytwin's C++ errors into the Python exceptions of
/// bodytwin._bodytwin (the same classes the rest of the package raises).
template <typename F>
auto translated(F&& f) -> decltype(f()) {
  const char* type = nullptr;
  std::string message;
  try {
    return f();
  } catch (const ParseError& e) {
    type = "ParseError", message = e.what();
  } catch (const InputError& e) {
    type = "InputError", message = e.what();
  } catch (const ModelError& e) {
    type = "ModelError", message = e.what();
  } catch (const NumericalError& e) {
    type = "NumericalError", message = e.what();
  } catch (const Error& e) {
    type = "Error", message = e.what();
  }
  const py::object cls = py::module_::import("bodytwin._bodytwin").attr(type);
  PyErr_SetString(cls.ptr(), message.c_str());
  throw py::error_already_set();
}

py::object mri_inertia(const std::string& labels, const std::string& label_map, const py::object& model, bool clean,
                       const py::object& progress) {
  const PyModel* m = model.is_none() ? nullptr : model.cast<const PyModel*>();
  mri::MriInertiaOptions o;
  o.clean = clean;
  if (!progress.is_none())
    o.progress = [progress](const std::string& line) {
      py::gil_scoped_acquire gil;
      progress(line);
    };
  std::string json, warnings_json;
  translated([&] {
    py::gil_scoped_release release;  // reading, clean-up, clouds and inertia
    std::vector<std::string> warnings;
    mri::LabelVolume volume = mri::read_nifti(labels, &warnings);
    const mri::LabelMap map = mri::load_label_map(label_map);
    mri::MriInertiaSummary s = mri::compute_mri_inertia(volume, map, o, m ? &m->model : nullptr);
    s.warnings.insert(s.warnings.begin(), warnings.begin(), warnings.end());
    json = mri::to_json(s);
    return 0;
  });
  const py::object result = py::module_::import("json").attr("loads")(json);
  for (const auto& w : result["warnings"])
    if (PyErr_WarnEx(PyExc_UserWarning, py::str(w).cast<std::string>().c_str(), 2) < 0) throw py::error_already_set();
  return result;
}

}  // namespace
}  // namespace bodytwin::python

PYBIND11_MODULE(_bodytwin_mri, m) {
  m.doc() = "MRI inertia (links OpenCV and PCL; loaded by bodytwin.mri_inertia on its first call).";
  m.def("mri_inertia", &bodytwin::python::mri_inertia, py::arg("labels"), py::arg("label_map"),
        py::arg("model") = py::none(), py::arg("clean") = true, py::arg("progress") = py::none(),
        "Segment inertia from a segmented MRI/CT label volume, as `bodytwin mri-inertia`: labels a NIfTI "
        "file (.nii or .nii.gz, spacing and orientation from its header, metres), label_map the YAML that "
        "maps labels to segments, tissues and densities [kg/m^3] and may give landmarks for registration "
        "(model: a Model whose markers the landmarks name); clean runs the slice-wise clean-up first. Returns "
        "the report of segments.json as a dict: per segment mass_kg, volume_m3, com_scanner_m, "
        "inertia_com_scanner_kgm2 (3x3, about the COM, scanner frame), principal moments and axes, tissues, "
        "the PCL cross-check and, when registered, com_segment_m and inertia_com_segment_kgm2 in the model's "
        "segment frame; warnings are also issued as UserWarning. The GIL is released while it runs; "
        "progress: None or a callable receiving one line per stage.");
}
