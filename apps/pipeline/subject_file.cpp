#include "apps/pipeline/subject_file.hpp"

#include <filesystem>
#include <sstream>

#include "model/atomic_file.hpp"
#include "model/error.hpp"

namespace bodytwin::pipeline {
namespace fs = std::filesystem;

YAML::Node SubjectFile::node(const std::string& dotted_key) const {
  YAML::Node cur;
  cur.reset(root);
  std::stringstream ss(dotted_key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (!cur.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& c = cur;  // const access never inserts the key
    YAML::Node next = c[part];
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
