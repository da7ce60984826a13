#include "apps/pipeline/subject_file.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::pipeline {
namespace fs = std::filesystem;

YAML::Node SubjectFile::node(const std::string& dotted_key) const {
  YAML::Node cur;
  cur.reset(root);
  std::stringstream ss(dotted_key);
  for (std::string part; std::getline(ss, part, '.');) {
    const YAML::Node& c = cur;  // const access never inserts the key
    const bool index = cur.IsSequence() && !part.empty() && part.size() < 10 &&
                       part.find_first_not_of("0123456789") == std::string::npos;
    if (!index && !cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    if (index && std::stoul(part) >= cur.size()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next = index ? c[std::stoul(part)] : c[part];
    if (!next.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    cur.reset(next);
  }
  return cur;
}

std::string SubjectFile::input_path(const std::string& key) const {
  const YAML::Node n = node(key);
  if (!n.IsDefined() || !n.IsScalar())
    throw InputError(path + ": " + key + ": missing (give the file name, relative to the subject file)");
  const std::string rel = n.as<std::string>();
  const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(dir) / rel;
  if (!fs::is_regular_file(p))
    throw InputError(path + ": " + key + " (line " + std::to_string(n.Mark().line + 1) + "): file '" + p.string() +
                     "' does not exist");
  return p.lexically_normal().string();
}

std::string SubjectFile::canonical(const std::string& key) const {
  const YAML::Node n = node(key);
  if (!n.IsDefined()) return "~";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string SubjectFile::existing_input(const std::string& resolved, const std::string& key) const {
  if (!fs::is_regular_file(resolved)) throw InputError(path + ": " + key + ": file '" + resolved + "' does not exist");
  return resolved;
}

namespace {

// (resolved, as written) for every path of the description, longest first.
std::vector<std::pair<std::string, std::string>> written_paths(const SubjectFile& s) {
  std::vector<std::pair<std::string, std::string>> out;
  auto add = [&](const std::string& resolved, const YAML::Node& n) {
    if (n.IsDefined() && n.IsScalar() && !resolved.empty()) out.emplace_back(resolved, n.as<std::string>());
  };
  const calib::SubjectDescription& d = s.description;
  add(d.static_trial.file, s.node("static_trial.file"));
  const YAML::Node ft = s.node("functional_trials");
  for (std::size_t i = 0; i < d.functional_trials.size() && ft.IsSequence() && i < ft.size(); ++i)
    add(d.functional_trials[i].file, ft[i]["file"]);
  if (d.mri) {
    add(d.mri->labels, s.node("mri.labels"));
    add(d.mri->label_map, s.node("mri.label_map"));
  }
  const YAML::Node dyn = s.node("dynamometer");
  for (std::size_t i = 0; i < d.dynamometer.size() && dyn.IsSequence() && i < dyn.size(); ++i)
    add(d.dynamometer[i].file, dyn[i]["file"]);
  out.emplace_back(s.path, fs::path(s.path).filename().string());
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  return out;
}

}  // namespace

std::string SubjectFile::as_written(std::string text) const {
  for (const auto& [resolved, written] : written_paths(*this)) {
    if (resolved == written) continue;
    for (auto at = text.find(resolved); at != std::string::npos; at = text.find(resolved, at + written.size()))
      text.replace(at, resolved.size(), written);
  }
  return text;
}

calib::SubjectDescription SubjectFile::as_written_description() const {
  calib::SubjectDescription d = description;
  d.source = as_written(d.source);
  d.static_trial.file = as_written(d.static_trial.file);
  for (auto& t : d.functional_trials) t.file = as_written(t.file), t.field = as_written(t.field);
  if (d.mri) d.mri->labels = as_written(d.mri->labels), d.mri->label_map = as_written(d.mri->label_map);
  for (auto& t : d.dynamometer) t.file = as_written(t.file);
  return d;
}

SubjectFile load_subject_file(const std::string& path) {
  SubjectFile s;
  s.description = calib::load_subject(path);
  s.path = path;
  s.dir = fs::path(path).parent_path().string();
  if (s.dir.empty()) s.dir = ".";
  try {
    s.root = YAML::Load(read_file(path));
  } catch (const YAML::Exception& e) {
    throw ParseError(path + " (line " + std::to_string(e.mark.line + 1) + ")", "not valid YAML: " + e.msg);
  }
  s.id = s.description.id;
  s.mass_kg = s.description.mass_kg;
  s.stature_m = s.description.stature_m;
  s.sex = s.description.sex;
  return s;
}

}  // namespace bodytwin::pipeline
