#include "calib/mri/label_map.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::mri {
namespace {

std::string at(const YAML::Node& n, const std::string& path) {
  return path + (n.Mark().line >= 0 ? " (line " + std::to_string(n.Mark().line + 1) + ")" : "");
}

std::string text(const YAML::Node& parent, const char* key, const std::string& source, const std::string& path) {
  const YAML::Node n = parent[key];
  if (!n || !n.IsScalar() || n.as<std::string>().empty())
    throw ParseError(source, at(parent, path) + ": needs '" + key + ": NAME'");
  return n.as<std::string>();
}

Eigen::Vector3d vec3(const YAML::Node& parent, const char* key, const std::string& source, const std::string& path) {
  const YAML::Node n = parent[key];
  if (!n || !n.IsSequence() || n.size() != 3)
    throw ParseError(source, at(parent, path) + ": needs '" + key + ": [x, y, z]'");
  Eigen::Vector3d v;
  for (int d = 0; d < 3; ++d) {
    try {
      v[d] = n[d].as<double>();
    } catch (const YAML::Exception&) {
      throw ParseError(source, at(n, path + "/" + key) + ": '" + n[d].as<std::string>("?") + "' is not a number");
    }
    if (!std::isfinite(v[d])) throw ParseError(source, at(n, path + "/" + key) + ": values must be finite");
  }
  return v;
}

std::string known_tissues(const std::map<std::string, double>& d) {
  std::string s;
  for (const auto& [k, v] : d) s += (s.empty() ? "" : ", ") + k;
  return s;
}

}  // namespace

// Densities of adult tissues at body temperature [kg/m³]:
// - 1920 for cortical_bone, 1030 red_marrow, 980 yellow_marrow, 1050 muscle,
//   950 adipose, 1090 skin, 1030 soft_tissue: the ICRU 1992 compilation of
//   body-tissue interaction data, with the compositions of White, Woodard and
//   Hammond 1987 (Br J Radiol 60:907-913); ICRP's 2009 adult reference
//   phantoms use the same media densities.
// - whole_bone 1330: a whole bone with its marrow, as a CT segmentation label
//   covers it: the whole femur of Woodard and White 1986 (Br J Radiol
//   59:1209-1218), as the ICRU 1992 compilation reproduces it. Bone mineral
//   varies much between people: override it for a patient when known.
// - water 1000 (reference; 993 at 37 °C), for fluid-filled labels.
const std::map<std::string, double>& default_tissue_densities() {
  static const std::map<std::string, double> d = {
      {"cortical_bone", 1920.0}, {"whole_bone", 1330.0},  {"red_marrow", 1030.0},
      {"yellow_marrow", 980.0},  {"muscle", 1050.0},      {"adipose", 950.0},
      {"skin", 1090.0},          {"soft_tissue", 1030.0}, {"water", 1000.0}};
  return d;
}

double LabelMap::density(const std::string& tissue) const {
  const auto it = densities.find(tissue);
  if (it == densities.end())
    throw InputError((source.empty() ? std::string("label map") : source) + ": unknown tissue '" + tissue +
                     "'; add it under 'densities:' or use one of: " + known_tissues(densities));
  return it->second;
}

namespace {

LabelMap parse_document(const YAML::Node& root, const std::string& source) {
  if (!root.IsMap()) throw ParseError(source, "expected a YAML mapping with 'labels:' at the top");
  LabelMap map;
  map.source = source;
  map.densities = default_tissue_densities();
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "labels" && key != "densities" && key != "cuts" && key != "landmarks")
      throw ParseError(source, at(kv.first, key) + ": unknown section; expected labels, densities, cuts, landmarks");
  }
  if (const YAML::Node d = root["densities"]) {
    if (!d.IsMap()) throw ParseError(source, at(d, "densities") + ": expected 'TISSUE: kg/m^3' entries");
    for (const auto& kv : d) {
      const std::string tissue = kv.first.as<std::string>();
      double rho = 0;
      try {
        rho = kv.second.as<double>();
      } catch (const YAML::Exception&) {
        throw ParseError(source, at(kv.second, "densities/" + tissue) + ": not a number");
      }
      if (!(rho > 0 && rho < 25000))
        throw ParseError(source, at(kv.second, "densities/" + tissue) + ": density " + kv.second.as<std::string>() +
                                     " kg/m^3 is not physical (expected about 900-2000)");
      map.densities[tissue] = rho;
    }
  }
  const YAML::Node labels = root["labels"];
  if (!labels || !labels.IsMap() || labels.size() == 0)
    throw ParseError(source, "needs a non-empty 'labels:' mapping (LABEL: {segment: NAME, tissue: NAME})");
  for (const auto& kv : labels) {
    const std::string key = kv.first.as<std::string>();
    long label = 0;
    try {
      std::size_t used = 0;
      label = std::stol(key, &used);
      if (used != key.size()) throw std::invalid_argument(key);
    } catch (const std::exception&) {
      throw ParseError(source, at(kv.first, "labels/" + key) + ": a label must be a whole number");
    }
    if (label <= 0 || label > 2147483647L)
      throw ParseError(source, at(kv.first, "labels/" + key) + ": labels must be positive (0 is background)");
    const std::string path = "labels/" + key;
    if (!kv.second.IsMap()) throw ParseError(source, at(kv.second, path) + ": expected {segment: NAME, tissue: NAME}");
    LabelEntry e{text(kv.second, "segment", source, path), text(kv.second, "tissue", source, path)};
    if (!map.densities.count(e.tissue))
      throw ParseError(source, at(kv.second, path) + ": unknown tissue '" + e.tissue +
                                   "'; add it under 'densities:' or use one of: " + known_tissues(map.densities));
    map.labels[static_cast<std::int32_t>(label)] = e;
  }
  if (const YAML::Node cuts = root["cuts"]) {
    if (!cuts.IsSequence()) throw ParseError(source, at(cuts, "cuts") + ": expected a list");
    for (std::size_t c = 0; c < cuts.size(); ++c) {
      const std::string path = "cuts/" + std::to_string(c);
      const YAML::Node n = cuts[c];
      if (!n.IsMap())
        throw ParseError(source, at(n, path) + ": expected {segment, point_m, normal, positive, negative}");
      SegmentCut cut{text(n, "segment", source, path), vec3(n, "point_m", source, path),
                     vec3(n, "normal", source, path), text(n, "positive", source, path),
                     text(n, "negative", source, path)};
      if (!(cut.normal.norm() > 0)) throw ParseError(source, at(n, path) + ": the normal must not be zero");
      cut.normal.normalize();
      map.cuts.push_back(cut);
    }
  }
  if (const YAML::Node lm = root["landmarks"]) {
    if (!lm.IsMap()) throw ParseError(source, at(lm, "landmarks") + ": expected 'SEGMENT: [points]' entries");
    for (const auto& kv : lm) {
      const std::string seg = kv.first.as<std::string>();
      if (!kv.second.IsSequence())
        throw ParseError(source, at(kv.second, "landmarks/" + seg) + ": expected a list of points");
      auto& list = map.landmarks[seg];
      for (std::size_t p = 0; p < kv.second.size(); ++p) {
        const std::string path = "landmarks/" + seg + "/" + std::to_string(p);
        const YAML::Node n = kv.second[p];
        Landmark l;
        l.scanner = vec3(n, "scanner_m", source, path);
        if (n["model_m"]) {
          l.model = vec3(n, "model_m", source, path);
          l.has_model_point = true;
        } else if (n["marker"]) {
          l.marker = text(n, "marker", source, path);
        } else {
          throw ParseError(source, at(n, path) + ": needs 'model_m: [x, y, z]' or 'marker: NAME'");
        }
        list.push_back(l);
      }
    }
  }
  return map;
}

}  // namespace

LabelMap parse_label_map(const std::string& yaml, const std::string& source) {
  // yaml-cpp throws for what the checks above do not expect: a key that is a
  // list or a map, a scalar where a map is read, ...
  try {
    return parse_document(YAML::Load(yaml), source);
  } catch (const YAML::Exception& e) {
    throw ParseError(source, (e.mark.is_null() ? "" : "line " + std::to_string(e.mark.line + 1) + ": ") + e.msg);
  }
}

LabelIndex::LabelIndex(const LabelMap& map) {
  for (const auto& kv : map.labels) {
    const std::int32_t label = kv.first;
    if (label < (1 << 20)) {
      if (static_cast<std::size_t>(label) >= dense_.size()) dense_.resize(label + 1, -1);
      dense_[label] = size_;
    } else {
      sparse_[label] = size_;
    }
    ++size_;
  }
}

LabelMap load_label_map(const std::string& path) { return parse_label_map(read_file(path), path); }

}  // namespace bodytwin::mri
