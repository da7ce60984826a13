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

namespace {

/// Length of the well-formed UTF-8 sequence at text[i] (RFC 3629: no overlong
/// forms, no surrogates, nothing above U+10FFFF), or 0 if there is none.
std::size_t utf8_sequence(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  if (b < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (b >= 0xC2 && b <= 0xDF) {
    n = 2;
  } else if (b >= 0xE0 && b <= 0xEF) {
    n = 3;
    if (b == 0xE0) lo = 0xA0;
    if (b == 0xED) hi = 0x9F;
  } else if (b >= 0xF0 && b <= 0xF4) {
    n = 4;
    if (b == 0xF0) lo = 0x90;
    if (b == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > text.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  return n;
}

bool is_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_sequence(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

}  // namespace

std::string to_utf8(std::string_view text) {
  if (is_utf8(text)) return std::string(text);
  std::string out;
  out.reserve(text.size() * 2);
  for (const char ch : text) {
    const auto b = static_cast<unsigned char>(ch);
    if (b < 0x80) {
      out += ch;
    } else {
      out += static_cast<char>(0xC0 | (b >> 6));
      out += static_cast<char>(0x80 | (b & 0x3F));
    }
  }
  return out;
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
