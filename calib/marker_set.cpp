#include "calib/marker_set.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "calib/detail/yaml_keys.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/fullbody_template.hpp"

namespace bodytwin::calib {

namespace {

std::vector<LandmarkInfo> make_landmarks() {
  std::vector<LandmarkInfo> v = {
      {"asis_l", "pelvis", "left anterior superior iliac spine"},
      {"asis_r", "pelvis", "right anterior superior iliac spine"},
      {"psis_l", "pelvis", "left posterior superior iliac spine"},
      {"psis_r", "pelvis", "right posterior superior iliac spine"},
      {"sacrum", "pelvis", "mid-point of the posterior superior iliac spines (used when psis_l/psis_r are absent)"},
      {"c7", "upper_trunk", "spinous process of the 7th cervical vertebra"},
      {"t10", "middle_trunk", "spinous process of the 10th thoracic vertebra"},
      {"suprasternale", "upper_trunk", "jugular notch of the sternum (De Leva SUPR)"},
      {"xiphoid", "upper_trunk", "xiphoid process (De Leva XYPH)"},
      {"vertex", "head", "top of the head (De Leva VERT)"},
      {"mid_gonion", "head", "mid-point of the mandibular angles (De Leva MIDG)"},
  };
  struct Sided {
    const char* id;
    const char* segment;
    const char* description;
  };
  const Sided sided[] = {
      {"acromion", "upper_trunk", "acromion (shoulder marker)"},
      {"shoulder_center", "upper_arm", "glenohumeral joint centre (virtual marker)"},
      {"elbow_lateral", "upper_arm", "lateral humeral epicondyle"},
      {"elbow_medial", "upper_arm", "medial humeral epicondyle"},
      {"elbow_center", "forearm", "elbow joint centre (virtual marker)"},
      {"wrist_radial", "forearm", "radial styloid (wrist bar, thumb side)"},
      {"wrist_ulnar", "forearm", "ulnar styloid (wrist bar, little-finger side)"},
      {"wrist_center", "hand", "wrist joint centre (virtual marker)"},
      {"hand_end", "hand", "head of the 2nd/3rd metacarpal (De Leva MET3)"},
      {"hip_center", "thigh", "hip joint centre (virtual marker)"},
      {"knee_lateral", "thigh", "lateral femoral epicondyle"},
      {"knee_medial", "thigh", "medial femoral epicondyle"},
      {"knee_center", "shank", "knee joint centre (virtual marker)"},
      {"ankle_lateral", "shank", "lateral malleolus"},
      {"ankle_medial", "shank", "medial malleolus"},
      {"ankle_center", "foot", "ankle joint centre (virtual marker)"},
      {"heel", "foot", "posterior calcaneus, at the height of the toe marker"},
      {"toe", "foot", "head of the 2nd metatarsal"},
      {"toe_tip", "foot", "tip of the longest toe (De Leva TTIP)"},
  };
  for (const char* sfx : {"_l", "_r"})
    for (const auto& s : sided) {
      const std::string seg = std::string(s.segment) == "upper_trunk" ? s.segment : std::string(s.segment) + sfx;
      v.push_back(
          {std::string(s.id) + sfx, seg,
           std::string(sfx) == "_l" ? std::string("left ") + s.description : std::string("right ") + s.description});
    }
  return v;
}

std::string join(const std::vector<std::string>& v, size_t max_items = 1000) {
  std::string out;
  for (size_t i = 0; i < v.size() && i < max_items; ++i) out += (i ? ", " : "") + v[i];
  if (v.size() > max_items) out += ", ...";
  return out;
}

std::string scalar_string(const YAML::Node& n, const std::string& field) {
  if (!n.IsScalar()) throw InputError(field + ": expected a marker name (a string)");
  const std::string s = n.as<std::string>();
  if (s.empty()) throw InputError(field + ": empty marker name");
  return s;
}

}  // namespace

const std::vector<LandmarkInfo>& landmark_ids() {
  static const std::vector<LandmarkInfo> v = make_landmarks();
  return v;
}

const LandmarkInfo* find_landmark(const std::string& id) {
  for (const auto& l : landmark_ids())
    if (l.id == id) return &l;
  return nullptr;
}

std::string MarkerSet::marker_of(const std::string& id) const {
  auto it = landmarks.find(id);
  return it == landmarks.end() ? "" : it->second;
}

std::string MarkerSet::segment_of(const std::string& marker) const {
  for (const auto& [seg, markers] : segments)
    if (std::find(markers.begin(), markers.end(), marker) != markers.end()) return seg;
  return "";
}

std::vector<std::string> MarkerSet::all_markers() const {
  std::set<std::string> s;
  for (const auto& [id, m] : landmarks) s.insert(m);
  for (const auto& [seg, markers] : segments) s.insert(markers.begin(), markers.end());
  return {s.begin(), s.end()};
}

MarkerSet parse_marker_set(const YAML::Node& node, const std::string& where, const std::string& base_dir) {
  const char* keys = "extends, exclude, name, description, landmarks, segments";
  if (!node.IsMap()) throw InputError(where + ": expected a map with keys " + keys);
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key != "extends" && key != "exclude" && key != "name" && key != "description" && key != "landmarks" &&
        key != "segments")
      throw InputError(where + "." + key + ": unknown key (use " + keys + ")");
  }
  MarkerSet ms;
  if (const YAML::Node ext = node["extends"]) {
    // A file that extends itself (directly or in a loop) must not recurse forever.
    static thread_local int depth = 0;
    if (depth >= 8) throw InputError(where + ".extends: more than 8 nested marker sets (a loop?)");
    const std::filesystem::path p(scalar_string(ext, where + ".extends"));
    ++depth;
    try {
      ms = load_marker_set(p.is_absolute() ? p.string()
                                           : (std::filesystem::path(base_dir) / p).lexically_normal().string());
    } catch (...) {
      --depth;
      throw;
    }
    --depth;
  }
  ms.where = where;
  if (const YAML::Node ex = node["exclude"]) {
    if (!ex.IsSequence()) throw InputError(where + ".exclude: expected a list of marker names");
    for (size_t i = 0; i < ex.size(); ++i) {
      const std::string m = scalar_string(ex[i], where + ".exclude[" + std::to_string(i) + "]");
      bool found = false;
      for (auto it = ms.landmarks.begin(); it != ms.landmarks.end();)
        if (it->second == m) {
          it = ms.landmarks.erase(it);
          found = true;
        } else {
          ++it;
        }
      for (auto& [seg, list] : ms.segments) {
        const auto n = list.size();
        list.erase(std::remove(list.begin(), list.end(), m), list.end());
        found = found || list.size() != n;
      }
      if (!found) throw InputError(where + ".exclude[" + std::to_string(i) + "]: marker '" + m + "' is not in the set");
    }
  }
  if (node["name"]) ms.name = node["name"].as<std::string>();
  if (node["description"]) ms.description = node["description"].as<std::string>();

  if (const YAML::Node lm = node["landmarks"]) {
    if (!lm.IsMap()) throw InputError(where + ".landmarks: expected a map landmark id -> marker name");
    for (const auto& kv : lm) {
      const std::string id = kv.first.as<std::string>();
      const std::string field = ms.landmark_field(id);
      if (!find_landmark(id)) {
        std::vector<std::string> ids;
        for (const auto& l : landmark_ids()) ids.push_back(l.id);
        throw InputError(field + ": unknown landmark (known: " + join(ids) + ")");
      }
      ms.landmarks[id] = scalar_string(kv.second, field);
    }
  }

  if (const YAML::Node segs = node["segments"]) {
    if (!segs.IsMap()) throw InputError(where + ".segments: expected a map segment -> list of markers");
    const auto& names = fullbody_segment_names();
    std::map<std::string, std::string> owner;  // marker -> segment
    for (const auto& [seg, list] : ms.segments)
      for (const auto& m : list) owner.emplace(m, seg);
    for (const auto& kv : segs) {
      const std::string seg = kv.first.as<std::string>();
      const std::string field = ms.segment_field(seg);
      if (std::find(names.begin(), names.end(), seg) == names.end())
        throw InputError(field + ": unknown segment (use " +
                         join(std::vector<std::string>(names.begin(), names.end())) + ")");
      if (!kv.second.IsSequence()) throw InputError(field + ": expected a list of marker names");
      auto& list = ms.segments[seg];
      for (size_t i = 0; i < kv.second.size(); ++i) {
        const std::string m = scalar_string(kv.second[i], field + "[" + std::to_string(i) + "]");
        auto [it, fresh] = owner.emplace(m, seg);
        if (!fresh)
          throw InputError(field + ": marker '" + m + "' is already on segment '" + it->second +
                           "' (a marker rides on one segment)");
        list.push_back(m);
      }
    }
  }
  return ms;
}

MarkerSet load_marker_set(const std::string& path) {
  const std::string text = read_file(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ParseError(path, "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap() || !root["marker_set"])
    throw ParseError(path, "expected a top-level key 'marker_set' (see data/marker_sets/plug_in_gait.yaml)");
  try {
    detail::refuse_duplicate_keys(root, path);
    const std::string dir = std::filesystem::path(path).parent_path().string();
    return parse_marker_set(root["marker_set"], path + ": marker_set", dir.empty() ? "." : dir);
  } catch (const YAML::Exception& e) {
    throw ParseError(path, "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

}  // namespace bodytwin::calib
