#include "core/text.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "core/format.hpp"

namespace bodytwin::textio {

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' || text[i] == '\r') {
      lines.push_back(text.substr(start, i - start));
      if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      start = i + 1;
    }
  }
  if (start < text.size()) lines.push_back(text.substr(start));
  return lines;
}

std::vector<std::string_view> split_cells(std::string_view line, char sep) {
  std::vector<std::string_view> cells;
  if (sep == ' ') {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i >= line.size()) break;
      const std::size_t s = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
      cells.push_back(line.substr(s, i - s));
    }
    return cells;
  }
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == sep) {
      cells.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  }
  return cells;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

CellKind parse_cell(std::string_view cell, double& value) {
  cell = trim(cell);
  value = std::numeric_limits<double>::quiet_NaN();
  if (cell.empty()) return CellKind::Blank;
  if (cell.front() == '+') cell.remove_prefix(1);
  const char* end = cell.data() + cell.size();
  const auto r = std::from_chars(cell.data(), end, value);
  if (r.ec == std::errc::result_out_of_range) {
    value = std::numeric_limits<double>::quiet_NaN();
    return CellKind::Invalid;
  }
  if (r.ec != std::errc() || r.ptr != end) {
    value = std::numeric_limits<double>::quiet_NaN();
    return CellKind::Invalid;
  }
  if (std::isnan(value)) value = std::numeric_limits<double>::quiet_NaN();  // drop the sign of -nan
  return CellKind::Number;
}

std::string format_sample(float value, double metres_per_unit) {
  const double in_unit = static_cast<double>(value) / metres_per_unit;
  if (!std::isfinite(in_unit) || std::abs(in_unit) > std::numeric_limits<float>::max()) return format_number(in_unit);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(in_unit));
  double back = 0;
  std::from_chars(buf, r.ptr, back);
  if (static_cast<float>(back * metres_per_unit) == value) return std::string(buf, r.ptr);
  return format_number(in_unit);
}

}  // namespace bodytwin::textio
