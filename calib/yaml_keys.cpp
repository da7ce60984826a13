#include <map>

#include "calib/detail/yaml_keys.hpp"
#include "core/error.hpp"

namespace bodytwin::calib::detail {
namespace {

/// Deepest nesting walked. A subject file nests 4 levels; an alias that
/// contains itself would otherwise be walked until the stack runs out.
constexpr int kMaxDepth = 64;

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

void check(const YAML::Node& node, const std::string& where, const std::string& path, int depth) {
  if (depth > kMaxDepth)
    throw InputError(where + ": " + path + ": nested more than " + std::to_string(kMaxDepth) +
                     " levels deep (an alias that contains itself?); flatten it");
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check(node[i], where, path + "[" + std::to_string(i) + "]", depth + 1);
  } else if (node.IsMap()) {
    std::map<std::string, int> line_of;  // key -> 1-based line of its first appearance
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) continue;  // a complex key has no field path to name
      const std::string key = kv.first.Scalar();
      const int line = kv.first.Mark().line + 1;
      if (const auto [at, fresh] = line_of.emplace(key, line); !fresh)
        throw InputError(where + ": " + join(path, key) + ": given twice " +
                         (at->second == line
                              ? "on line " + std::to_string(line)
                              : "(lines " + std::to_string(at->second) + " and " + std::to_string(line) + ")") +
                         "; keep one of them");
      check(kv.second, where, join(path, key), depth + 1);
    }
  }
}

}  // namespace

void refuse_duplicate_keys(const YAML::Node& node, const std::string& where, const std::string& path) {
  check(node, where, path, 0);
}

}  // namespace bodytwin::calib::detail
