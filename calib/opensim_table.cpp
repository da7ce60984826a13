#include "calib/opensim_table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/text.hpp"

namespace bodytwin::calib {

namespace {

std::string at_line(const std::string& where, size_t line) { return where + ":" + std::to_string(line + 1); }

/// Parses a non-negative whole count from a header value; -1 if it is not one.
long header_count(const std::string& value) {
  double v = NAN;
  if (textio::parse_cell(textio::trim(value), v) != textio::CellKind::Number) return -1;
  return v >= 0 && v == std::floor(v) && v < 1e9 ? static_cast<long>(v) : -1;
}

/// Reads the header (lines before `endheader`) into `t`; returns the index
/// of the line after `endheader`.
size_t parse_header(const std::vector<std::string_view>& lines, const std::string& where, OpenSimTable& t) {
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string line(textio::trim(lines[i]));
    if (line == "endheader") return i + 1;
    if (line.empty() || line[0] == '#') continue;
    const size_t eq = line.find('=');
    if (eq != std::string::npos) {
      t.header[std::string(textio::trim(line.substr(0, eq)))] = std::string(textio::trim(line.substr(eq + 1)));
      continue;
    }
    // SIMM's "key value" lines ("datarows 73", "name first trial"); any other
    // line is the table's name (the first) or its description.
    const size_t blank = line.find_first_of(" \t");
    const std::string key = line.substr(0, blank);
    static const std::set<std::string> kSimmKeys = {"name", "datacolumns", "datarows", "otherdata", "range"};
    if (blank != std::string::npos && kSimmKeys.count(key)) {
      const std::string value(textio::trim(line.substr(blank)));
      if (key == "name" && t.name.empty()) t.name = value;
      if (key != "name") t.header[key] = value;
    } else if (t.name.empty()) {
      t.name = line;
    } else {
      std::string& d = t.header["description"];
      d += (d.empty() ? "" : " ") + line;
    }
  }
  throw ParseError(where, "no 'endheader' line; this is not an OpenSim .mot/.sto file (or it is truncated)");
}

void read_degrees(const std::string& where, OpenSimTable& t) {
  const auto it = t.header.find("inDegrees");
  if (it == t.header.end()) return;
  if (it->second == "yes")
    t.in_degrees = true;
  else if (it->second == "no")
    t.in_degrees = false;
  else
    throw ParseError(where, "inDegrees=" + it->second + ": give yes or no");
}

void read_labels(const std::vector<std::string_view>& lines, size_t& i, const std::string& where, OpenSimTable& t) {
  while (i < lines.size() && textio::trim(lines[i]).empty()) ++i;
  if (i == lines.size()) throw ParseError(where, "no label row after 'endheader'; the file is truncated");
  const auto cells = textio::split_cells(textio::trim(lines[i]), ' ');
  if (cells.empty() || cells[0] != "time")
    throw ParseError(at_line(where, i), "the label row must start with 'time', got '" + std::string(cells[0]) + "'");
  // Old OpenSim files repeat the ground-reaction labels, one set per foot
  // (newer ones prefix the second set "1_"): kept, with a warning.
  std::set<std::string> seen;
  std::string repeated;
  for (size_t c = 1; c < cells.size(); ++c) {
    const std::string label(cells[c]);
    if (!seen.insert(label).second) repeated += (repeated.empty() ? "" : ", ") + label;
    t.labels.push_back(label);
  }
  if (!repeated.empty())
    t.warnings.push_back(at_line(where, i) + ": columns appear twice (" + repeated +
                         "); a column is found by its first label, the repeats by their index");
  ++i;
}

/// The data rows from line i on: one time and labels.size() values each.
void read_rows(const std::vector<std::string_view>& lines, size_t i, const std::string& where, OpenSimTable& t) {
  const size_t width = t.labels.size() + 1;
  std::vector<double> cells;
  for (; i < lines.size(); ++i) {
    const std::string_view line = textio::trim(lines[i]);
    if (line.empty()) continue;
    const auto parts = textio::split_cells(line, ' ');
    if (parts.size() != width)
      throw ParseError(at_line(where, i), "row has " + std::to_string(parts.size()) + " values for " +
                                              std::to_string(width) + " columns (time and " +
                                              std::to_string(t.labels.size()) + " labels); the file is damaged");
    for (size_t c = 0; c < width; ++c) {
      double v = NAN;
      if (textio::parse_cell(parts[c], v) != textio::CellKind::Number || std::isinf(v) || (c == 0 && std::isnan(v)))
        throw ParseError(at_line(where, i), "column '" + (c == 0 ? std::string("time") : t.labels[c - 1]) + "': '" +
                                                std::string(parts[c]) + "' is not a number");
      cells.push_back(v);
    }
    if (!t.time.empty() && !(cells[cells.size() - width] > t.time.back()))
      throw ParseError(at_line(where, i), "time " + format_significant(cells[cells.size() - width], 10) +
                                              " s does not increase; give the rows in time order, once each");
    t.time.push_back(cells[cells.size() - width]);
  }
  t.values.resize(static_cast<Eigen::Index>(t.time.size()), static_cast<Eigen::Index>(t.labels.size()));
  for (size_t r = 0; r < t.time.size(); ++r)
    for (size_t c = 0; c < t.labels.size(); ++c)
      t.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = cells[r * width + c + 1];
}

/// The header's declared row and column counts against what was read.
void check_counts(const std::string& where, OpenSimTable& t) {
  for (const char* key : {"nRows", "datarows"}) {
    const auto it = t.header.find(key);
    if (it == t.header.end()) continue;
    const long n = header_count(it->second);
    if (n < 0) throw ParseError(where, std::string(key) + "=" + it->second + " is not a row count");
    if (n != static_cast<long>(t.time.size()))
      throw ParseError(where, std::string(key) + " declares " + std::to_string(n) + " rows, the file has " +
                                  std::to_string(t.time.size()) + "; the file is truncated or damaged");
  }
  for (const char* key : {"nColumns", "datacolumns"}) {
    const auto it = t.header.find(key);
    if (it == t.header.end()) continue;
    if (header_count(it->second) != static_cast<long>(t.labels.size() + 1))
      t.warnings.push_back(where + ": " + key + "=" + it->second + " but the label row has " +
                           std::to_string(t.labels.size() + 1) + " columns; the labels are used");
  }
}

}  // namespace

int OpenSimTable::column(const std::string& label) const {
  const auto it = std::find(labels.begin(), labels.end(), label);
  return it == labels.end() ? -1 : static_cast<int>(it - labels.begin());
}

OpenSimTable parse_opensim_table(const std::string& text, const std::string& where) {
  const std::vector<std::string_view> lines = textio::split_lines(text);
  OpenSimTable t;
  size_t i = parse_header(lines, where, t);
  read_degrees(where, t);
  read_labels(lines, i, where, t);
  read_rows(lines, i, where, t);
  check_counts(where, t);
  if (t.time.empty()) throw ParseError(where, "no data rows after the labels; the file is truncated");
  return t;
}

OpenSimTable read_opensim_table(const std::string& path) { return parse_opensim_table(read_file(path), path); }

std::string opensim_table_text(const OpenSimTable& t) {
  if (t.values.rows() != static_cast<Eigen::Index>(t.time.size()) ||
      t.values.cols() != static_cast<Eigen::Index>(t.labels.size()))
    throw InputError("OpenSim table '" + t.name + "': " + std::to_string(t.values.rows()) + "x" +
                     std::to_string(t.values.cols()) + " values for " + std::to_string(t.time.size()) + " times and " +
                     std::to_string(t.labels.size()) + " labels");
  for (const auto& l : t.labels)
    if (l.empty() || l.find_first_of(" \t\r\n") != std::string::npos)
      throw InputError("OpenSim table '" + t.name + "': label '" + l +
                       "' is empty or has blanks; OpenSim splits on them");
  std::string out = (t.name.empty() ? "bodytwin" : t.name) + "\nversion=1\nnRows=" + std::to_string(t.time.size()) +
                    "\nnColumns=" + std::to_string(t.labels.size() + 1) + "\n";
  if (t.in_degrees) out += std::string("inDegrees=") + (*t.in_degrees ? "yes" : "no") + "\n";
  for (const auto& [key, value] : t.header)
    if (key != "version" && key != "nRows" && key != "nColumns" && key != "inDegrees" && key != "datarows" &&
        key != "datacolumns")
      out += key + "=" + value + "\n";
  out += "endheader\ntime";
  for (const auto& l : t.labels) out += "\t" + l;
  out += "\n";
  for (size_t r = 0; r < t.time.size(); ++r) {
    out += format_number(t.time[r]);
    for (Eigen::Index c = 0; c < t.values.cols(); ++c)
      out += "\t" + format_number(t.values(static_cast<Eigen::Index>(r), c));
    out += "\n";
  }
  return out;
}

bool is_opensim_table_path(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".mot" || ext == ".sto";
}

void write_opensim_table(const OpenSimTable& table, const std::string& path) {
  write_file_atomic(path, opensim_table_text(table));
}

}  // namespace bodytwin::calib
