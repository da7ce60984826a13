// Marker processing (gap report and filling, zero-lag filtering, resampling)
// and OpenSim .mot/.sto tables.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "calib/filter.hpp"
#include "calib/gaps.hpp"
#include "calib/opensim_table.hpp"
#include "python/src/bindings.hpp"

namespace bodytwin::python {
namespace {

using calib::OpenSimTable;
using calib::Recording;

py::dict gap_report(const Recording& rec) {
  const calib::GapReport g = calib::gap_report(rec);
  py::list markers;
  for (const auto& m : g.markers) {
    py::list gaps;
    for (const auto& gap : m.gaps) gaps.append(py::make_tuple(gap.first, gap.length));
    markers.append(py::dict(py::arg("marker") = m.marker, py::arg("missing") = m.missing,
                            py::arg("longest") = m.longest, py::arg("gaps") = gaps));
  }
  return py::dict(py::arg("frames") = g.frames, py::arg("missing_samples") = g.missing_samples,
                  py::arg("markers") = markers);
}

py::dict fill_gaps(Recording& rec, Eigen::Index max_gap, Eigen::Index support,
                   const std::vector<std::vector<std::string>>& clusters, Eigen::Index max_rigid_gap) {
  calib::GapFillOptions o;
  o.max_gap = max_gap;
  o.support = support;
  o.clusters = clusters;
  o.max_rigid_gap = max_rigid_gap;
  const calib::GapFillSummary s = calib::fill_gaps(rec, o);
  return py::dict(py::arg("filled_rigid") = s.filled_rigid, py::arg("filled_spline") = s.filled_spline,
                  py::arg("still_missing") = s.still_missing, py::arg("brief") = s.brief());
}

calib::ButterworthOptions butterworth_options(double cutoff_hz, int order, bool analogs) {
  calib::ButterworthOptions o;
  o.cutoff_hz = cutoff_hz;
  o.order = order;
  o.analogs = analogs;
  return o;
}

void bind_markers(py::module_& m) {
  m.def("gap_report", &gap_report, py::arg("recording"),
        "Missing marker samples: a dict frames, missing_samples and markers (per marker: marker, missing and "
        "longest [frames], gaps as (first frame index, length [frames]) pairs).");
  m.def("fill_gaps", &fill_gaps, py::arg("recording"), py::arg("max_gap") = 10, py::arg("support") = 8,
        py::arg("clusters") = std::vector<std::vector<std::string>>{}, py::arg("max_rigid_gap") = 0,
        "Fills marker gaps in place: first from rigid clusters (lists of >= 4 marker names on one segment; "
        "gaps up to max_rigid_gap frames, 0 = any), then interior gaps up to max_gap frames by cubic splines "
        "through `support` visible frames each side (never extrapolated). Returns a dict filled_rigid, "
        "filled_spline, still_missing [samples] and brief (the one-line summary). As `bodytwin convert "
        "--fill-gaps N --cluster ...`.");
  m.def(
      "filter_recording",
      [](Recording& rec, double cutoff_hz, int order, bool analogs) {
        calib::filter_recording(rec, butterworth_options(cutoff_hz, order, analogs));
      },
      py::arg("recording"), py::arg("cutoff_hz") = 6.0, py::arg("order") = 4, py::arg("analogs") = false,
      "Zero-lag Butterworth low-pass of every marker coordinate in place (and of the analog channels if "
      "analogs): -3 dB at cutoff_hz [Hz], order of the combined forward-backward filter (even, 2..16), each "
      "visible run on its own. As `bodytwin convert --filter HZ --filter-order N`.");
  m.def(
      "butterworth",
      [](Eigen::VectorXd x, double rate_hz, double cutoff_hz, int order) {
        calib::butterworth_zero_lag(x, rate_hz, butterworth_options(cutoff_hz, order, false));
        return x;
      },
      py::arg("x"), py::arg("rate_hz"), py::arg("cutoff_hz") = 6.0, py::arg("order") = 4,
      "A zero-lag Butterworth low-pass of a uniformly sampled signal x (n,) (NaN-free) at rate_hz [Hz], -3 dB "
      "at cutoff_hz [Hz]; returns the filtered copy.");
  m.def(
      "resample",
      [](const Recording& rec, double rate_hz) {
        py::gil_scoped_release release;
        return calib::resample(rec, rate_hz);
      },
      py::arg("recording"), py::arg("rate_hz"),
      "A copy sampled at rate_hz [Hz]: markers by cubic splines through each visible run, analogs and plate "
      "outputs linearly. As `bodytwin convert --resample HZ`.");
}

OpenSimTable make_table(const std::string& name, const std::vector<std::string>& labels,
                        const std::vector<double>& time, const Eigen::MatrixXd& values,
                        std::optional<bool> in_degrees) {
  OpenSimTable t;
  t.name = name;
  t.labels = labels;
  t.time = time;
  t.values = values;
  t.in_degrees = in_degrees;
  return t;
}

void bind_tables(py::module_& m) {
  py::class_<OpenSimTable>(m, "OpenSimTable",
                           "An OpenSim motion (.mot) or storage (.sto) table: values as the file holds them "
                           "(rotations in degrees when in_degrees; translations m, forces N, moments N*m unless the "
                           "file says otherwise).")
      .def(py::init(&make_table), py::arg("name"), py::arg("labels"), py::arg("time"), py::arg("values"),
           py::arg("in_degrees") = std::nullopt,
           "A table: name (header's first line), column labels after time, time (rows,) [s] increasing, values "
           "(rows, labels), in_degrees True/False/None.")
      .def_readonly("name", &OpenSimTable::name, "The header's first line (e.g. 'Inverse Dynamics').")
      .def_readonly("labels", &OpenSimTable::labels, "Column labels after `time`.")
      .def_property_readonly(
          "time",
          [](const OpenSimTable& t) {
            return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(t.time.data(), t.time.size()));
          },
          "Time of every row (rows,) [s].")
      .def_readonly("values", &OpenSimTable::values, "Values (rows, labels); NaN = missing.")
      .def_readonly("in_degrees", &OpenSimTable::in_degrees, "The header's inDegrees (None in old files).")
      .def_readonly("header", &OpenSimTable::header, "Every key=value header line, as a dict of strings.")
      .def_readonly("warnings", &OpenSimTable::warnings, "Recoverable problems found while reading.")
      .def(
          "column",
          [](const OpenSimTable& t, const std::string& label) {
            const int c = t.column(label);
            if (c < 0) throw py::key_error("OpenSim table '" + t.name + "': no column '" + label + "'");
            return Eigen::VectorXd(t.values.col(c));
          },
          py::arg("label"), "One column's values (rows,) by label (its first if repeated).")
      .def(
          "write",
          [](const OpenSimTable& t, const std::string& path) {
            py::gil_scoped_release release;
            calib::write_opensim_table(t, path);
          },
          py::arg("path"), "Writes the table as OpenSim 4 does (exact round trip), atomically.");
  m.def(
      "read_opensim_table",
      [](const std::string& path) {
        OpenSimTable t;
        {
          py::gil_scoped_release release;
          t = calib::read_opensim_table(path);
        }
        warn_all(t.warnings);
        return t;
      },
      py::arg("path"),
      "Reads an OpenSim .mot/.sto table (OpenSim 4 or the old SIMM header); raises ParseError naming the file "
      "and line.");
}

}  // namespace

void bind_processing(py::module_& m) {
  bind_markers(m);
  bind_tables(m);
}

}  // namespace bodytwin::python
