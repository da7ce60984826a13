#include "calib/subject.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "calib/detail/yaml_keys.hpp"
#include "calib/joint_method.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "model/fullbody_template.hpp"

namespace bodytwin::calib {

namespace {

namespace fs = std::filesystem;

std::string num(double v) { return format_significant(v, 6); }

/// Largest frame number accepted (11 days at 1 kHz); a larger one is a typo,
/// and beyond 2^63 it would not even convert to a frame index.
constexpr double kMaxFrame = 1e9;

/// Reads one part of the file with the field path at hand for messages.
class Reader {
 public:
  Reader(std::string source, std::string base_dir) : source_(std::move(source)), base_(std::move(base_dir)) {}

  std::string field(const std::string& path) const { return source_ + ": " + path; }

  void only_keys(const YAML::Node& n, const std::string& path, const std::vector<std::string>& keys) const {
    if (!n.IsMap()) throw InputError(field(path) + ": expected a map with keys " + list(keys));
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (std::find(keys.begin(), keys.end(), k) == keys.end())
        throw InputError(field(path.empty() ? k : path + "." + k) + ": unknown key (use " + list(keys) + ")");
    }
  }

  const YAML::Node require(const YAML::Node& n, const std::string& key, const std::string& path) const {
    const YAML::Node v = n[key];
    if (!v) throw InputError(field(join(path, key)) + ": missing (required)");
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar() || n.as<std::string>().empty()) throw InputError(field(path) + ": expected a non-empty string");
    return n.as<std::string>();
  }

  double number(const YAML::Node& n, const std::string& path) const {
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
      throw InputError(field(path) + ": '" + (n.IsScalar() ? n.as<std::string>() : std::string("(not a scalar)")) +
                       "' is not a number");
    return v;
  }

  std::string path_of(const YAML::Node& n, const std::string& path) const {
    const fs::path p(text(n, path));
    return p.is_absolute() ? p.string() : (fs::path(base_) / p).lexically_normal().string();
  }

  FrameRange frames(const YAML::Node& n, const std::string& path) const {
    FrameRange r;
    if (!n) return r;
    if (!n.IsSequence() || n.size() != 2)
      throw InputError(field(path) + ": expected [first, last] (0-based frame numbers, inclusive)");
    const double a = number(n[0], path + "[0]"), b = number(n[1], path + "[1]");
    if (a < 0 || b < a || a != std::floor(a) || b != std::floor(b) || b > kMaxFrame)
      throw InputError(field(path) + ": [" + num(a) + ", " + num(b) +
                       "] is not a frame range (0 <= first <= last <= 1e9)");
    r.first = static_cast<long>(a);
    r.last = static_cast<long>(b);
    return r;
  }

  std::vector<std::string> names(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || n.size() == 0) throw InputError(field(path) + ": expected a list of marker names");
    std::vector<std::string> v;
    for (size_t i = 0; i < n.size(); ++i) v.push_back(text(n[i], path + "[" + std::to_string(i) + "]"));
    return v;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string list(const std::vector<std::string>& keys) {
    std::string s;
    for (size_t i = 0; i < keys.size(); ++i) s += (i ? ", " : "") + keys[i];
    return s;
  }

  const std::string& base() const { return base_; }

 private:
  std::string source_, base_;
};

std::optional<double> width(const Reader& r, const YAML::Node& m, const std::string& name, int side) {
  const std::string sided = name + (side == 0 ? "_l_m" : "_r_m"), both = name + "_m";
  const std::string key = m[sided] ? sided : (m[both] ? both : "");
  if (key.empty()) return std::nullopt;
  const double v = r.number(m[key], "measurements." + key);
  if (!(v > 0.01 && v < 0.5))
    throw InputError(r.field("measurements." + key) + ": " + num(v) + " is not a plausible width in metres (0.01-0.5)");
  return v;
}

}  // namespace

const std::vector<CalibratedJoint>& calibratable_joints() {
  static const std::vector<CalibratedJoint> v = {{"hip_l", "pelvis", "thigh_l"},
                                                 {"hip_r", "pelvis", "thigh_r"},
                                                 {"knee_l", "thigh_l", "shank_l"},
                                                 {"knee_r", "thigh_r", "shank_r"},
                                                 {"ankle_l", "shank_l", "foot_l"},
                                                 {"ankle_r", "shank_r", "foot_r"},
                                                 {"shoulder_l", "upper_trunk", "upper_arm_l"},
                                                 {"shoulder_r", "upper_trunk", "upper_arm_r"},
                                                 {"elbow_l", "upper_arm_l", "forearm_l"},
                                                 {"elbow_r", "upper_arm_r", "forearm_r"}};
  return v;
}

std::vector<std::string> SubjectDescription::input_files() const {
  std::vector<std::string> v = {source, static_trial.file};
  for (const auto& f : functional_trials) v.push_back(f.file);
  if (mri) {
    v.push_back(mri->labels);
    v.push_back(mri->label_map);
  }
  for (const auto& d : dynamometer) v.push_back(d.file);
  return v;
}

SubjectDescription parse_subject(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ParseError(source, "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const Reader r(source, base_dir);
  SubjectDescription s;
  s.source = source;
  s.base_dir = base_dir;
  try {
    detail::refuse_duplicate_keys(root, source);
    r.only_keys(root, "",
                {"subject", "measurements", "marker_set", "static_trial", "functional_trials", "mri", "dynamometer",
                 "muscle_identification", "exoskeleton", "motion_trials"});

    const YAML::Node subj = r.require(root, "subject", "");
    r.only_keys(subj, "subject", {"id", "mass_kg", "stature_m", "sex"});
    s.id = r.text(r.require(subj, "id", "subject"), "subject.id");
    s.mass_kg = r.number(r.require(subj, "mass_kg", "subject"), "subject.mass_kg");
    // The template's bounds (model/fullbody_template.hpp), so that a value
    // accepted here never fails later without naming this file.
    if (!(s.mass_kg >= kMinMass && s.mass_kg <= kMaxMass))
      throw InputError(r.field("subject.mass_kg") + ": " + num(s.mass_kg) + " is not a physical mass (kg, between " +
                       num(kMinMass) + " and " + num(kMaxMass) + ")");
    s.stature_m = r.number(r.require(subj, "stature_m", "subject"), "subject.stature_m");
    if (!(s.stature_m >= kMinStature && s.stature_m <= kMaxStature))
      throw InputError(
          r.field("subject.stature_m") + ": " + num(s.stature_m) + " is not a physical stature (metres, between " +
          num(kMinStature) + " and " + num(kMaxStature) +
          (s.stature_m > 100 * kMinStature && s.stature_m < 100 * kMaxStature ? "; centimetres given?)" : ")"));
    const std::string sex = r.text(r.require(subj, "sex", "subject"), "subject.sex");
    try {
      s.sex = parse_sex(sex);
    } catch (const InputError& e) {  // parse_sex names the value, not the file
      throw InputError(r.field("subject.sex") + ": " + e.what());
    }

    if (const YAML::Node m = root["measurements"]) {
      r.only_keys(m, "measurements",
                  {"marker_diameter_m", "knee_width_m", "knee_width_l_m", "knee_width_r_m", "ankle_width_m",
                   "ankle_width_l_m", "ankle_width_r_m", "elbow_width_m", "elbow_width_l_m", "elbow_width_r_m"});
      if (m["marker_diameter_m"]) {
        s.measurements.marker_diameter = r.number(m["marker_diameter_m"], "measurements.marker_diameter_m");
        if (!(s.measurements.marker_diameter >= 0 && s.measurements.marker_diameter < 0.1))
          throw InputError(r.field("measurements.marker_diameter_m") + ": " + num(s.measurements.marker_diameter) +
                           " is not a marker diameter in metres (0-0.1)");
      }
      for (int side = 0; side < 2; ++side) {
        s.measurements.knee_width[side] = width(r, m, "knee_width", side);
        s.measurements.ankle_width[side] = width(r, m, "ankle_width", side);
        s.measurements.elbow_width[side] = width(r, m, "elbow_width", side);
      }
    }

    const YAML::Node ms = r.require(root, "marker_set", "");
    if (ms.IsScalar()) {
      s.marker_set = load_marker_set(r.path_of(ms, "marker_set"));
    } else {
      s.marker_set = parse_marker_set(ms, r.field("marker_set"), r.base());
    }

    const YAML::Node st = r.require(root, "static_trial", "");
    r.only_keys(st, "static_trial", {"file", "frames"});
    s.static_trial.file = r.path_of(r.require(st, "file", "static_trial"), "static_trial.file");
    s.static_trial.frames = r.frames(st["frames"], "static_trial.frames");

    if (const YAML::Node ft = root["functional_trials"]) {
      if (!ft.IsSequence()) throw InputError(r.field("functional_trials") + ": expected a list of trials");
      for (size_t i = 0; i < ft.size(); ++i) {
        const std::string p = "functional_trials[" + std::to_string(i) + "]";
        const YAML::Node t = ft[i];
        r.only_keys(t, p, {"file", "joint", "method", "parent_markers", "child_markers", "frames"});
        FunctionalTrialSpec f;
        f.field = r.field(p);
        f.file = r.path_of(r.require(t, "file", p), p + ".file");
        f.joint = r.text(r.require(t, "joint", p), p + ".joint");
        const auto& joints = calibratable_joints();
        auto j =
            std::find_if(joints.begin(), joints.end(), [&](const CalibratedJoint& c) { return c.joint == f.joint; });
        if (j == joints.end()) {
          std::vector<std::string> names;
          for (const auto& c : joints) names.push_back(c.joint);
          throw InputError(r.field(p + ".joint") + ": '" + f.joint + "' is not a calibratable joint (use " +
                           Reader::list(names) + ")");
        }
        f.method = t["method"] ? r.text(t["method"], p + ".method")
                               : (f.joint.rfind("knee", 0) == 0 || f.joint.rfind("elbow", 0) == 0 ? "sara" : "score");
        parse_joint_method(f.method, r.field(p + ".method"));
        auto cluster = [&](const char* key, const std::string& segment) {
          if (t[key]) return r.names(t[key], p + "." + key);
          auto it = s.marker_set.segments.find(segment);
          if (it == s.marker_set.segments.end() || it->second.size() < 3)
            throw InputError(r.field(p + "." + key) + ": missing, and the marker set has fewer than 3 markers on '" +
                             segment + "' (" + s.marker_set.segment_field(segment) + "); list the markers here");
          return it->second;
        };
        f.parent_markers = cluster("parent_markers", j->parent);
        f.child_markers = cluster("child_markers", j->child);
        f.frames = r.frames(t["frames"], p + ".frames");
        s.functional_trials.push_back(f);
      }
    }

    if (const YAML::Node mri = root["mri"]) {
      r.only_keys(mri, "mri", {"labels", "label_map", "clean", "total_mass", "provenance"});
      s.mri = MriSpec{r.path_of(r.require(mri, "labels", "mri"), "mri.labels"),
                      r.path_of(r.require(mri, "label_map", "mri"), "mri.label_map")};
      if (const YAML::Node clean = mri["clean"]; clean && !YAML::convert<bool>::decode(clean, s.mri->clean))
        throw InputError(r.field("mri.clean") + ": expected true or false");
      if (const YAML::Node tm = mri["total_mass"]; tm) {
        s.mri->total_mass = tm.IsScalar() ? tm.Scalar() : "";
        if (s.mri->total_mass != "keep" && s.mri->total_mass != "scan")
          throw InputError(r.field("mri.total_mass") + ": '" + s.mri->total_mass +
                           "': choose keep (rescale the segments the scan does not cover to the measured mass) or "
                           "scan");
      }
    }
    if (const YAML::Node dyn = root["dynamometer"]) {
      if (!dyn.IsSequence()) throw InputError(r.field("dynamometer") + ": expected a list of tests");
      for (size_t i = 0; i < dyn.size(); ++i) {
        const std::string p = "dynamometer[" + std::to_string(i) + "]";
        r.only_keys(dyn[i], p, {"file", "joint", "angle_channel", "torque_channel"});
        s.dynamometer.push_back({r.path_of(r.require(dyn[i], "file", p), p + ".file"),
                                 r.text(r.require(dyn[i], "joint", p), p + ".joint"),
                                 r.text(r.require(dyn[i], "angle_channel", p), p + ".angle_channel"),
                                 r.text(r.require(dyn[i], "torque_channel", p), p + ".torque_channel")});
      }
    }
  } catch (const YAML::Exception& e) {
    throw ParseError(source, "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return s;
}

SubjectDescription load_subject(const std::string& path) {
  const std::string dir = fs::path(path).parent_path().string();
  return parse_subject(read_file(path), path, dir.empty() ? "." : dir);
}

}  // namespace bodytwin::calib
