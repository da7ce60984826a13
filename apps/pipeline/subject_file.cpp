#include "apps/pipeline/subject_file.hpp"

#include <cmath>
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

namespace {

double positive(const SubjectFile& s, const std::string& key, double lo, double hi, const char* unit) {
  const YAML::Node n = s.node(key);
  if (!n.IsDefined()) throw ParseError(s.path, key + ": missing (give it in " + unit + ")");
  const std::string where = s.path + ": " + key + " (line " + std::to_string(n.Mark().line + 1) + ")";
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": '" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "' is not a number");
  }
  if (!std::isfinite(v) || v < lo || v > hi)
    throw InputError(where + ": " + std::to_string(v) + " is outside " + std::to_string(lo) + " .. " +
                     std::to_string(hi) + " " + unit);
  return v;
}

}  // namespace

SubjectFile load_subject_file(const std::string& path) {
  SubjectFile s;
  s.path = path;
  s.dir = fs::path(path).parent_path().string();
  if (s.dir.empty()) s.dir = ".";
  const std::string text = read_file(path);
  try {
    s.root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ParseError(path + " (line " + std::to_string(e.mark.line + 1) + ")", "not valid YAML: " + e.msg);
  }
  if (!s.root.IsMap()) throw ParseError(path, "expected a YAML mapping with id, mass_kg, stature_m, sex");
  const YAML::Node id = s.node("id");
  if (!id.IsDefined() || !id.IsScalar() || id.Scalar().empty())
    throw ParseError(path, "id: missing (a short name for the subject, used for output folders)");
  s.id = id.Scalar();
  s.mass_kg = positive(s, "mass_kg", 5, 400, "kg");
  s.stature_m = positive(s, "stature_m", 0.4, 2.8, "m");
  const YAML::Node sex = s.node("sex");
  if (!sex.IsDefined() || !sex.IsScalar()) throw ParseError(path, "sex: missing (male or female)");
  try {
    s.sex = parse_sex(sex.Scalar());
  } catch (const Error& e) {
    throw ParseError(path + ": sex (line " + std::to_string(sex.Mark().line + 1) + ")", e.what());
  }
  return s;
}

}  // namespace bodytwin::pipeline
