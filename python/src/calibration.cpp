// Functional joint centres and axes (SCoRE, sphere, SARA) with their
// uncertainty, and scaling a person's model from a subject file or a dict.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "calib/functional_joint.hpp"
#include "calib/scale_inputs.hpp"
#include "calib/subject.hpp"
#include "core/error.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_model.hpp"

namespace bodytwin::python {
namespace {

using namespace calib;

/// The trajectories (frames × 3, m) of `names`; `what` names the argument in
/// the InputError for a marker the trial lacks.
std::vector<MarkerTrajectory> trajectories(const Recording& rec, const std::vector<std::string>& names,
                                           const std::string& what) {
  std::vector<MarkerTrajectory> out;
  for (const auto& n : names) {
    if (rec.find_marker(n) < 0)
      throw InputError(what + ": marker '" + n + "' is not in " + rec.source + "; see Recording.marker_names");
    out.emplace_back(rec.marker(n).position.transpose().cast<double>());
  }
  return out;
}

py::dict summary_dict(const FunctionalJointSummary& r, const SegmentPoses& p, const SegmentPoses& c) {
  py::dict d;
  d["method"] = to_string(r.method);
  d["centre_parent"] = Eigen::Vector3d(r.centre_parent);
  d["centre_child"] = Eigen::Vector3d(r.centre_child);
  d["centre_lab"] = Eigen::Vector3d(r.centre_lab);
  if (r.has_axis) {
    d["axis_parent"] = Eigen::Vector3d(r.axis_parent);
    d["axis_child"] = Eigen::Vector3d(r.axis_child);
    d["axis_lab"] = Eigen::Vector3d(r.axis_lab);
  }
  d["residual"] = Eigen::VectorXd(r.residual);
  d["rms_residual"] = r.rms_residual;
  d["range_of_motion"] = Eigen::Vector3d(r.range_of_motion);
  d["conditioning"] = r.conditioning;
  d["ci95"] = py::dict(py::arg("samples") = r.ci95.samples, py::arg("radius") = r.ci95.radius,
                       py::arg("semi_axes") = Eigen::Vector3d(r.ci95.semi_axes),
                       py::arg("axes") = Eigen::Matrix3d(r.ci95.axes), py::arg("axis_angle") = r.ci95.axis_angle);
  d["frames"] = r.frames;
  d["frames_used"] = r.frames_used;
  d["parent_skipped"] = r.parent_skipped;
  d["child_skipped"] = r.child_skipped;
  d["pose_fit_rms"] = py::make_tuple(r.parent_fit_rms, r.child_fit_rms);
  d["refinement"] = r.refined ? py::cast(r.refinement.brief()) : py::none();
  // The segment frames' reference marker positions, so that a caller can
  // express the centre in an anatomical frame of its own.
  d["parent_geometry"] = Eigen::Matrix3Xd(p.geometry.local).transpose().eval();
  d["child_geometry"] = Eigen::Matrix3Xd(c.geometry.local).transpose().eval();
  d["parent_origin_lab"] = Eigen::Vector3d(p.geometry.origin_lab);
  d["warnings"] = r.warnings;
  return d;
}

py::dict joint_centre(const Recording& trial, const std::vector<std::string>& parent,
                      const std::vector<std::string>& child, const Recording* static_trial, const std::string& method,
                      bool refine, int bootstrap_samples, std::uint64_t seed) {
  FunctionalJointOptions o;
  o.method = parse_joint_method(method, "method");
  o.refine = refine;
  o.bootstrap_samples = bootstrap_samples;
  o.seed = seed;
  if (const std::string why = o.validate(); !why.empty()) throw InputError("bootstrap_samples: " + why);
  FunctionalJointSummary r;
  SegmentPoses p, c;
  {
    py::gil_scoped_release release;  // the bootstrap refits the whole trial hundreds of times
    const auto pm = trajectories(trial, parent, "parent"), cm = trajectories(trial, child, "child");
    SegmentGeometry pg, cg;
    if (static_trial) {
      pg =
          geometry_from_static(trajectories(*static_trial, parent, "static"), parent, "static " + static_trial->source);
      cg = geometry_from_static(trajectories(*static_trial, child, "static"), child, "static " + static_trial->source);
    } else {
      pg = geometry_from_first_frame(pm, parent, "parent (" + trial.source + ")");
      cg = geometry_from_first_frame(cm, child, "child (" + trial.source + ")");
    }
    p = fit_segment_poses(pm, pg);
    c = fit_segment_poses(cm, cg);
    r = estimate_functional_joint(p, c, cm, o);
  }
  return summary_dict(r, p, c);
}

SubjectDescription subject_of(const py::object& subject, const std::string& base_dir) {
  if (py::isinstance<py::dict>(subject))  // JSON is YAML: one parser, the same messages
    return parse_subject(from_python(subject).dump(), "<dict>", base_dir.empty() ? "." : base_dir);
  return load_subject(py::str(subject).cast<std::string>());
}

py::dict scaled_dict(ScaledSubject&& s) {
  py::list lengths, segments, centres, markers;
  for (const auto& l : s.lengths)
    lengths.append(py::dict(py::arg("name") = l.name, py::arg("value") = l.value, py::arg("reference") = l.reference,
                            py::arg("stature_default") = l.stature_default, py::arg("measured") = l.measured,
                            py::arg("source") = l.source));
  for (const auto& g : s.segments)
    segments.append(py::dict(py::arg("segment") = g.segment, py::arg("length") = g.length,
                             py::arg("length_source") = g.length_source, py::arg("deleva_row") = g.deleva_row,
                             py::arg("mass") = g.inertial.mass, py::arg("com") = Eigen::Vector3d(g.inertial.com),
                             py::arg("inertia_com") = Eigen::Matrix3d(g.inertial.inertia_com)));
  for (const auto& j : s.joint_centres)
    centres.append(
        py::dict(py::arg("joint") = j.joint, py::arg("lab") = Eigen::Vector3d(j.lab), py::arg("source") = j.source));
  for (const auto& m : s.markers)
    markers.append(py::dict(py::arg("name") = m.name, py::arg("segment") = m.segment,
                            py::arg("local") = Eigen::Vector3d(m.local), py::arg("lab") = Eigen::Vector3d(m.lab)));
  py::dict d;
  d["lengths"] = lengths;
  d["segments"] = segments;
  d["joint_centres"] = centres;
  d["markers"] = markers;
  d["default_segments"] = s.default_segments;
  d["stature_factor"] = s.stature_factor;
  d["mass_factor"] = s.mass_factor;
  d["warnings"] = s.warnings;
  d["model"] = std::make_unique<PyModel>(std::move(s.model));
  return d;
}

py::dict scale(const py::object& subject, bool functional, double max_asymmetry, const std::string& base_dir,
               const py::object& progress) {
  SubjectDescription sd = subject_of(subject, base_dir);
  if (!functional) sd.functional_trials.clear();
  ScalingOptions o;
  o.max_asymmetry = max_asymmetry;
  ScaledSubject s;
  {
    const Progress report = python_progress(progress);
    py::gil_scoped_release release;
    s = scale_subject_files(sd, o, report);
  }
  return scaled_dict(std::move(s));
}

}  // namespace

void bind_calibration(py::module_& m) {
  m.def("joint_centre", &joint_centre, py::arg("trial"), py::arg("parent"), py::arg("child"),
        py::arg("static_trial") = nullptr, py::arg("method") = "score", py::arg("refine") = true,
        py::arg("bootstrap_samples") = 200, py::arg("seed") = 20021,
        "Functional joint centre (method 'score' or 'sphere') or hinge axis ('sara') between the parent and "
        "child segments' markers (>= 3 names each) moving in `trial`, as `bodytwin joint-centre` but in SI: "
        "a dict centre_parent, centre_child (segment frames: origin at the reference marker centroid, lab "
        "axes at the reference instant; reference = static_trial's mean if given, else the trial's first "
        "fully visible frame), centre_lab (mean over frames) [m]; for sara axis_parent, axis_child, axis_lab "
        "(unit); residual (frames,) and rms_residual [m]; range_of_motion about parent x, y, z [rad]; "
        "conditioning; ci95 (moving-block bootstrap 95 % region: samples, radius [m], semi_axes [m], axes, "
        "axis_angle [rad]); frames, frames_used, parent_skipped, child_skipped; pose_fit_rms (parent, child) "
        "[m]; refinement (Ceres summary or None); parent_geometry, child_geometry (markers x 3, segment frame "
        "[m]); parent_origin_lab [m]; warnings. The GIL is released while it runs. Raises InputError for "
        "missing markers or too few frames, NumericalError for too little motion.");
  m.def("scale", &scale, py::arg("subject"), py::arg("functional") = true, py::arg("max_asymmetry") = 0.10,
        py::arg("base_dir") = "", py::arg("progress") = py::none(),
        "The person's 39-DoF model from a subject file (path) or the same content as a dict (relative paths "
        "against base_dir), as `bodytwin scale`: joint centres (functional trials unless functional=False, "
        "virtual markers, regressions), De Leva 1996 inertia, total mass exact. Returns a dict model (Model), "
        "lengths (name, value [m], reference [m], stature_default [m], measured, source), segments (segment, "
        "length [m], length_source, deleva_row, mass [kg], com [m], inertia_com [kg*m^2]), joint_centres "
        "(joint, lab [m], source), markers (name, segment, local [m], lab [m]), default_segments, "
        "stature_factor, mass_factor, warnings. progress: None or a callable receiving one line per step. "
        "The GIL is released while it runs; errors name the subject-file field.");
}

}  // namespace bodytwin::python
