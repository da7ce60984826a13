// `bodytwin.Recording` (C3D, TRC, CSV) and its force plates, with markers as
// (frames × markers × 3) float64 arrays.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <limits>

#include "calib/recording.hpp"
#include "core/error.hpp"
#include "python/src/bindings.hpp"

namespace bodytwin::python {
namespace {

using calib::ForcePlate;
using calib::Recording;
using Positions = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A (3 × n) matrix as an (n × 3) array: samples first, as numpy users index.
py::array_t<double> samples_first(const Eigen::Matrix3Xd& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.cols()), py::ssize_t{3}});
  auto o = out.mutable_unchecked<2>();
  for (Eigen::Index s = 0; s < m.cols(); ++s)
    for (int k = 0; k < 3; ++k) o(s, k) = m(k, s);
  return out;
}

py::array_t<double> marker_array(const Recording& r) {
  const auto frames = static_cast<py::ssize_t>(r.frames());
  const auto n = static_cast<py::ssize_t>(r.markers.size());
  py::array_t<double> out({frames, n, py::ssize_t{3}});
  auto o = out.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Eigen::Matrix3Xf& p = r.markers[i].position;
    for (py::ssize_t f = 0; f < frames; ++f)
      for (int k = 0; k < 3; ++k) o(f, i, k) = p(k, f);
  }
  return out;
}

/// Stores positions (frames × markers × 3) [m] into the recording's markers
/// (single precision, as the files hold them; NaN = missing).
void set_marker_array(Recording& r, const Positions& a) {
  if (a.ndim() != 3 || a.shape(2) != 3 || a.shape(0) != r.frames() ||
      a.shape(1) != static_cast<py::ssize_t>(r.markers.size()))
    throw InputError("markers: give an array of shape (" + std::to_string(r.frames()) + ", " +
                     std::to_string(r.markers.size()) + ", 3), metres (frames x markers x xyz)");
  const auto v = a.unchecked<3>();
  for (py::ssize_t i = 0; i < a.shape(1); ++i)
    for (py::ssize_t f = 0; f < a.shape(0); ++f)
      for (int k = 0; k < 3; ++k) r.markers[i].position(k, f) = static_cast<float>(v(f, i, k));
}

Recording from_markers(const std::vector<std::string>& names, const Positions& a, double rate, long first_frame) {
  if (!(rate > 0)) throw InputError("rate: give the marker sampling rate in Hz (> 0)");
  if (a.ndim() != 3 || a.shape(2) != 3 || a.shape(1) != static_cast<py::ssize_t>(names.size()))
    throw InputError("positions: give an array of shape (frames, " + std::to_string(names.size()) +
                     ", 3), metres, one column per name");
  Recording r;
  r.point_rate = rate;
  r.first_frame = first_frame;
  r.allocate_markers(names, a.shape(0), false);
  set_marker_array(r, a);
  return r;
}

py::array_t<double> analog_array(const Recording& r) {
  const auto samples = static_cast<py::ssize_t>(r.analog_samples());
  const auto n = static_cast<py::ssize_t>(r.analogs.size());
  py::array_t<double> out({samples, n});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t c = 0; c < n; ++c)
    for (py::ssize_t s = 0; s < samples; ++s) o(s, c) = r.analogs[c].values[s];
  return out;
}

py::list events(const Recording& r) {
  py::list l;
  for (const auto& e : r.events)
    l.append(py::dict(py::arg("label") = e.label, py::arg("context") = e.context,
                      py::arg("description") = e.description, py::arg("subject") = e.subject,
                      py::arg("time") = e.time));
  return l;
}

/// A parameter's values: numbers as a list of floats, characters as a list of strings.
py::object parameter(const Recording& r, const std::string& group, const std::string& name) {
  const calib::Parameter* p = r.parameters.find(group, name);
  if (!p) return py::none();
  if (p->type == calib::Parameter::Type::Char) return py::cast(p->strings());
  return py::cast(p->numbers);
}

void bind_force_plate(py::module_& m) {
  py::class_<ForcePlate>(m, "ForcePlate",
                         "A force plate's ground reaction on the subject, lab frame, at every analog sample.")
      .def_readonly("type", &ForcePlate::type, "C3D plate type 1..4.")
      .def_readonly("channels", &ForcePlate::channels, "0-based indices of its analog channels.")
      .def_property_readonly(
          "corners", [](const ForcePlate& p) { return samples_first(p.corners); },
          "Corners (4, 3) [m], lab frame, C3D order.")
      .def_readonly("origin", &ForcePlate::origin, "FORCE_PLATFORM:ORIGIN [m], plate frame.")
      .def_readonly("normal", &ForcePlate::normal, "Unit upward surface normal (the plate's vertical), lab frame.")
      .def_property_readonly(
          "force", [](const ForcePlate& p) { return samples_first(p.force); },
          "Ground reaction force on the subject (samples, 3) [N], lab frame.")
      .def_property_readonly(
          "moment", [](const ForcePlate& p) { return samples_first(p.moment); },
          "Free moment about the centre of pressure (samples, 3) [N*m], lab frame; NaN where the COP is.")
      .def_property_readonly(
          "cop", [](const ForcePlate& p) { return samples_first(p.cop); },
          "Centre of pressure (samples, 3) [m], lab frame; NaN while the normal force is below the threshold.")
      .def_property_readonly(
          "normal_force",
          [](const ForcePlate& p) {
            Eigen::VectorXd f = (p.normal.transpose() * p.force).transpose();
            return f;
          },
          "Force along the normal, the vertical ground reaction (samples,) [N].")
      .def("peak_normal_force", &ForcePlate::peak_normal_force, "Largest normal force [N] (0 without samples).");
}

void bind_recording_class(py::module_& m) {
  py::class_<Recording>(m, "Recording",
                        "A motion recording (C3D, TRC or CSV): markers [m, lab frame, NaN = missing], times [s], "
                        "analog channels (in the unit the file states), events, force plates and the C3D "
                        "parameters.")
      .def_static("from_markers", &from_markers, py::arg("names"), py::arg("positions"), py::arg("rate"),
                  py::arg("first_frame") = 1,
                  "A recording of markers only: names, positions (frames, markers, 3) [m] (NaN = missing), "
                  "rate [Hz], first_frame (the number of the first frame, 1 in C3D and TRC).")
      .def_readonly("source", &Recording::source, "Path it was read from ('' if built in memory).")
      .def_readonly("format", &Recording::format, "'c3d', 'trc' or 'csv' ('' if built in memory).")
      .def_property_readonly("frames", &Recording::frames, "Number of marker frames.")
      .def_property_readonly(
          "marker_names", [](const Recording& r) { return names_of(r.markers, &calib::Marker::name); },
          "Marker names (unique), in the order of the markers array's second axis.")
      .def_property("markers", &marker_array, &set_marker_array,
                    "Marker positions (frames, markers, 3) [m], lab frame, NaN where missing. A copy: assign an "
                    "array of the same shape to change them.")
      .def(
          "marker",
          [](const Recording& r, const std::string& name) {
            return samples_first(r.marker(name).position.cast<double>());
          },
          py::arg("name"), "One marker's positions (frames, 3) [m]; raises InputError naming the marker if absent.")
      .def_property_readonly(
          "residuals",
          [](const Recording& r) -> py::object {
            const auto frames = static_cast<py::ssize_t>(r.frames());
            py::array_t<double> out({frames, static_cast<py::ssize_t>(r.markers.size())});
            auto o = out.mutable_unchecked<2>();
            for (size_t i = 0; i < r.markers.size(); ++i)
              for (py::ssize_t f = 0; f < frames; ++f)
                o(f, i) =
                    r.markers[i].residual.size() ? r.markers[i].residual[f] : std::numeric_limits<double>::quiet_NaN();
            return std::move(out);
          },
          "C3D residuals (frames, markers) [m]; NaN where missing or when the file has none.")
      .def_readonly("point_rate", &Recording::point_rate, "Marker sampling rate [Hz].")
      .def_readonly("first_frame", &Recording::first_frame, "Number of the first frame in the file.")
      .def_readonly("time", &Recording::time, "Time of every frame (frames,) [s].")
      .def_readonly("source_units", &Recording::source_units, "The file's length unit (positions are in m).")
      .def_readonly("analog_rate", &Recording::analog_rate, "Analog sampling rate [Hz] (0 without analogs).")
      .def_property_readonly(
          "analog_labels", [](const Recording& r) { return names_of(r.analogs, &calib::AnalogChannel::label); },
          "Analog channel labels, in the order of the analogs array's columns.")
      .def_property_readonly(
          "analog_units", [](const Recording& r) { return names_of(r.analogs, &calib::AnalogChannel::unit); },
          "Each analog channel's unit as the file states it (e.g. 'V', 'N', 'Nmm').")
      .def_property_readonly("analogs", &analog_array,
                             "Analog samples (samples, channels), each in its channel's unit, at analog_rate.")
      .def_property_readonly("events", &events,
                             "Events: a list of dicts label, context, description, subject, time [s].")
      .def_readonly("force_plates", &Recording::force_plates, "The force plates (ForcePlate), ground reactions.")
      .def_readonly("warnings", &Recording::warnings, "Recoverable problems the reader met, one line each.")
      .def_property_readonly("missing_samples", &Recording::missing_samples,
                             "Number of (marker, frame) samples missing.")
      .def("parameter", &parameter, py::arg("group"), py::arg("name"),
           "A C3D parameter GROUP:NAME (case-insensitive; TRC header keys under group TRC): numbers as a list of "
           "floats, text as a list of strings, None if absent.")
      .def(
          "write",
          [](const Recording& r, const std::string& path) {
            py::gil_scoped_release release;
            calib::write_recording(r, path);
          },
          py::arg("path"),
          "Writes the recording by the extension of `path` (.c3d, .trc, .csv), atomically; refuses to overwrite "
          "the file it was read from.")
      .def("__repr__", [](const Recording& r) {
        return "<bodytwin.Recording " + (r.source.empty() ? std::string("(in memory)") : r.source) + ": " +
               std::to_string(r.markers.size()) + " markers, " + std::to_string(r.frames()) + " frames>";
      });
}

}  // namespace

void bind_recording(py::module_& m) {
  bind_force_plate(m);
  bind_recording_class(m);
  m.def(
      "read_recording",
      [](const std::string& path) {
        Recording r;
        {
          py::gil_scoped_release release;  // large files take a while
          r = calib::read_recording(path);
        }
        warn_all(r.warnings);
        return r;
      },
      py::arg("path"),
      "Reads a C3D, TRC or CSV recording by extension. Markers in metres whatever the file's unit. Recoverable "
      "problems become Python warnings (and Recording.warnings); raises InputError for an unknown extension, "
      "ParseError naming the file and the byte offset or line.");
}

}  // namespace bodytwin::python
