#include "calib/scale_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "calib/functional_joint.hpp"
#include "calib/segment_pose.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::calib {

namespace {

/// Some exporters (e.g. Vicon Nexus for unlabelled or unused markers) write
/// gaps as exactly (0, 0, 0) instead of a negative residual; such samples
/// are treated as missing.
bool present(const Marker& m, long f) { return m.visible(f) && !m.position.col(f).isZero(0.0); }

std::string mm(double metres) { return format_significant(metres * 1000, 3); }

/// Trajectories (N × 3) of `names` in `rec` over `frames`. Errors name the
/// trial's field (`trial`.frames) or its marker list (`trial`.`list_key`).
std::vector<MarkerTrajectory> trajectories(const Recording& rec, const std::vector<std::string>& names,
                                           const FrameRange& frames, const std::string& trial,
                                           const std::string& list_key) {
  const std::string field = trial + "." + list_key;
  const long n = rec.frames();
  const long last = frames.last < 0 ? n - 1 : frames.last;
  if (frames.first >= n || last >= n)
    throw InputError(trial + ".frames: [" + std::to_string(frames.first) + ", " + std::to_string(last) +
                     "] is outside " + rec.source + " (" + std::to_string(n) + " frames, 0-based)");
  std::vector<MarkerTrajectory> out;
  for (const auto& name : names) {
    const int k = rec.find_marker(name);
    if (k < 0)
      throw InputError(field + ": marker '" + name + "' is not in " + rec.source + " (it has " +
                       std::to_string(rec.markers.size()) + " markers)");
    MarkerTrajectory t =
        rec.markers[k].position.middleCols(frames.first, last - frames.first + 1).transpose().cast<double>();
    for (long f = frames.first; f <= last; ++f)
      if (!present(rec.markers[k], f)) t.row(f - frames.first).setConstant(std::nan(""));
    out.push_back(t);
  }
  return out;
}

/// One-row "trajectories" of the static means, for the reference geometry.
std::vector<MarkerTrajectory> means_of(const StaticMarkers& means, const std::vector<std::string>& names,
                                       const std::string& field, const std::string& static_file) {
  std::vector<MarkerTrajectory> out;
  for (const auto& n : names) {
    auto it = means.find(n);
    if (it == means.end() || !it->second.allFinite())
      throw InputError(field + ": marker '" + n + "' is not visible in the static trial " + static_file +
                       " (the segment frames come from it)");
    out.emplace_back(it->second.transpose());
  }
  return out;
}

}  // namespace

StaticMarkers static_marker_means(const Recording& rec, const FrameRange& frames, const std::string& field) {
  const long n = rec.frames();
  const long last = frames.last < 0 ? n - 1 : frames.last;
  if (n == 0 || frames.first >= n || last >= n)
    throw InputError(field + ": frames [" + std::to_string(frames.first) + ", " + std::to_string(last) +
                     "] are outside " + rec.source + " (" + std::to_string(n) + " frames, 0-based)");
  StaticMarkers out;
  for (const auto& m : rec.markers) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (long f = frames.first; f <= last; ++f)
      if (present(m, f)) sum += m.at(f), ++count;
    out[m.name] = count ? Eigen::Vector3d(sum / count) : Eigen::Vector3d::Constant(std::nan(""));
  }
  return out;
}

std::vector<FunctionalTrialFit> fit_functional_trials(const SubjectDescription& subject, const Recording& static_rec,
                                                      const StaticMarkers& static_means, const Progress& progress) {
  std::vector<FunctionalTrialFit> out;
  for (const auto& t : subject.functional_trials) {
    const Recording rec = read_recording(t.file);
    const auto parent = trajectories(rec, t.parent_markers, t.frames, t.field, "parent_markers");
    const auto child = trajectories(rec, t.child_markers, t.frames, t.field, "child_markers");
    const SegmentGeometry pg =
        geometry_from_static(means_of(static_means, t.parent_markers, t.field + ".parent_markers", static_rec.source),
                             t.parent_markers, t.field + ".parent_markers");
    const SegmentGeometry cg =
        geometry_from_static(means_of(static_means, t.child_markers, t.field + ".child_markers", static_rec.source),
                             t.child_markers, t.field + ".child_markers");
    FunctionalJointOptions opt;
    opt.method = parse_joint_method(t.method, t.field + ".method");
    const SegmentPoses pp = fit_segment_poses(parent, pg), cp = fit_segment_poses(child, cg);
    const FunctionalJointSummary r = estimate_functional_joint(pp, cp, child, opt);
    // Parent frame = lab axes at the static trial, origin at the static centroid.
    Eigen::Vector3d c = pg.origin_lab + r.centre_parent;
    std::string how = "functional " + to_string(r.method) + " from " + t.file + " (" + std::to_string(r.frames_used) +
                      " frames, RMS residual " + mm(r.rms_residual) + " mm, 95 % radius " + mm(r.ci95.radius) + " mm)";
    if (r.has_axis) {
      // A hinge gives an axis: take its point closest to the landmark-based centre
      // (epicondyle markers), or to the child cluster's centroid without them.
      const std::string side = t.joint.substr(t.joint.size() - 2), base = t.joint.substr(0, t.joint.size() - 2);
      Eigen::Vector3d hint = cg.origin_lab;
      const std::string lat = subject.marker_set.marker_of(base + "_lateral" + side),
                        med = subject.marker_set.marker_of(base + "_medial" + side);
      if (!lat.empty() && !med.empty() && static_means.count(lat) && static_means.count(med))
        hint = 0.5 * (static_means.at(lat) + static_means.at(med));
      const Eigen::Vector3d a = r.axis_parent.normalized();
      c += a * a.dot(hint - c);
      how += "; point of the axis closest to the epicondyle mid-point";
    }
    for (const auto& w : r.warnings) how += "; warning: " + w;
    if (progress) progress(t.joint + ": " + how);
    out.push_back(FunctionalTrialFit{t.joint, t.file, r, KnownJointCentre{c, how}});
  }
  return out;
}

std::map<std::string, KnownJointCentre> functional_joint_centres(const SubjectDescription& subject,
                                                                 const Recording& static_rec,
                                                                 const StaticMarkers& static_means,
                                                                 const Progress& progress) {
  std::map<std::string, KnownJointCentre> out;
  for (auto& fit : fit_functional_trials(subject, static_rec, static_means, progress)) out[fit.joint] = fit.center;
  return out;
}

void check_static_extent(const SubjectDescription& subject, const StaticMarkers& means) {
  std::vector<Eigen::Vector3d> p;
  for (const auto& [name, x] : means)
    if (x.allFinite()) p.push_back(x);
  double widest = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) widest = std::max(widest, (p[i] - p[j]).norm());
  const double h = subject.stature_m;
  if (p.size() < 2 || !(h > 0) || (widest <= 3 * h && widest >= 0.02 * h)) return;
  const bool large = widest > 3 * h;
  throw InputError(subject.static_trial.file + ": the static markers span " + format_significant(widest, 3) +
                   " m for a person of " + format_significant(h, 3) + " m (" + subject.field("subject.stature_m") +
                   "): the file's length unit looks wrong (" + (large ? "mm labelled as m?" : "m labelled as mm?") +
                   "); fix the unit in its header (TRC Units, C3D POINT:UNITS)");
}

ScaledSubject scale_subject_files(const SubjectDescription& subject, const ScalingOptions& options,
                                  const Progress& progress) {
  if (progress) progress("reading static trial " + subject.static_trial.file);
  const Recording st = read_recording(subject.static_trial.file);
  const StaticMarkers means =
      static_marker_means(st, subject.static_trial.frames, subject.field("static_trial.frames"));
  check_static_extent(subject, means);
  const auto known = functional_joint_centres(subject, st, means, progress);
  return scale_subject(subject, means, known, options);
}

}  // namespace bodytwin::calib
