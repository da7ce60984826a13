#pragma once
/// \file
/// Internal: checks of a loaded YAML document that yaml-cpp does not make.

#include <yaml-cpp/yaml.h>

#include <string>

namespace bodytwin::calib::detail {

/// Throws InputError "<where>: <path>: given twice (lines a and b); keep one of them"
/// for the first key that appears twice in one mapping anywhere in `node`
/// (`path`: the node's dotted field path, "" for the document). yaml-cpp
/// keeps both entries and `node[key]` returns the first, so the value the
/// user edited last would be silently ignored.
void refuse_duplicate_keys(const YAML::Node& node, const std::string& where, const std::string& path = "");

}  // namespace bodytwin::calib::detail
