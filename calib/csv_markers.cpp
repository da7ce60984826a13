#include "calib/csv_markers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/text.hpp"

namespace bodytwin::calib {
namespace {

using textio::CellKind;
using textio::parse_cell;
using textio::to_utf8;
using textio::trim;

/// Value of `key=` in a comment line (as UTF-8), or "".
std::string comment_value(std::string_view line, const std::string& key) {
  const auto at = line.find(key + "=");
  if (at == std::string_view::npos) return "";
  auto rest = line.substr(at + key.size() + 1);
  const auto end = rest.find_first_of(" \t,");
  return to_utf8(rest.substr(0, end));
}

}  // namespace

Recording read_marker_csv(const std::string& path) { return read_marker_csv_text(read_file(path), path); }

Recording read_marker_csv_text(std::string_view text, const std::string& name) {
  Recording rec;
  rec.source = name;
  rec.format = "csv";
  rec.source_units = "m";
  const auto lines = textio::split_lines(text);
  std::size_t li = 0;
  double rate = 0, first = std::numeric_limits<double>::quiet_NaN();
  for (; li < lines.size() && (trim(lines[li]).empty() || trim(lines[li]).front() == '#'); ++li) {
    const auto l = lines[li];
    if (const auto u = comment_value(l, "units"); !u.empty()) rec.source_units = u;
    if (const auto r = comment_value(l, "rate_hz");
        !r.empty() && (parse_cell(r, rate) != CellKind::Number || !(rate > 0) || !std::isfinite(rate)))
      throw ParseError(
          name + ": line " + std::to_string(li + 1),
          "rate_hz=" + std::string(r.substr(0, 40)) +
              " is not a positive number of Hz; correct it, or remove it to take the rate from the time column");
    if (const auto f = comment_value(l, "first_frame"); !f.empty()) parse_cell(f, first);
  }
  const double unit = unit_to_metres(rec.source_units);
  if (unit == 0) throw ParseError(name, "units=" + rec.source_units + " is not m, cm or mm");
  if (li >= lines.size()) throw ParseError(name, "has no header row (frame,time,<marker>_x,...)");
  const auto head = textio::split_cells(lines[li], ',');
  const std::size_t header_line = li + 1;
  if (head.size() < 2 || trim(head[0]) != "frame" || trim(head[1]) != "time" || (head.size() - 2) % 3 != 0)
    throw ParseError(name + ": line " + std::to_string(header_line),
                     "header must be frame,time followed by <marker>_x,<marker>_y,<marker>_z columns");
  std::vector<std::string> names;
  for (std::size_t j = 2; j < head.size(); j += 3) {
    const std::string x = to_utf8(trim(head[j])), y = to_utf8(trim(head[j + 1])), z = to_utf8(trim(head[j + 2]));
    const std::string base = x.size() > 2 ? x.substr(0, x.size() - 2) : "";
    if (base.empty() || x != base + "_x" || y != base + "_y" || z != base + "_z")
      throw ParseError(name + ": line " + std::to_string(header_line) + ", column " + std::to_string(j + 1),
                       "expected <marker>_x,<marker>_y,<marker>_z, got " + x + "," + y + "," + z);
    if (std::find(names.begin(), names.end(), base) != names.end())
      throw ParseError(name + ": line " + std::to_string(header_line) + ", column " + std::to_string(j + 1),
                       "marker '" + base + "' appears twice; rename one of them");
    names.push_back(base);
  }
  std::vector<std::string_view> rows;
  for (++li; li < lines.size(); ++li)
    if (!trim(lines[li]).empty() && trim(lines[li]).front() != '#') rows.push_back(lines[li]);
  rec.point_rate = rate > 0 ? rate : 1.0;
  rec.allocate_markers(names, static_cast<Eigen::Index>(rows.size()), false);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto cells = textio::split_cells(rows[r], ',');
    const std::string where = name + ": data row " + std::to_string(r + 1);
    if (cells.size() != head.size())
      throw ParseError(where,
                       "has " + std::to_string(cells.size()) + " cells, the header " + std::to_string(head.size()));
    double frame, t;
    if (parse_cell(cells[0], frame) != CellKind::Number || parse_cell(cells[1], t) != CellKind::Number ||
        !std::isfinite(t) || !std::isfinite(frame))
      throw ParseError(where, "frame and time must be numbers");
    if (r == 0 && std::isnan(first) && std::abs(frame) < 1e12) first = frame;
    rec.time[static_cast<Eigen::Index>(r)] = t;
    for (std::size_t j = 2; j < cells.size(); ++j) {
      double v;
      if (parse_cell(cells[j], v) == CellKind::Invalid)
        throw ParseError(where + ", column " + std::to_string(j + 1),
                         "'" + std::string(trim(cells[j]).substr(0, 40)) + "' is not a number");
      if (!textio::plausible_coordinate(v * unit))
        throw ParseError(where + ", column " + std::to_string(j + 1),
                         "'" + std::string(trim(cells[j]).substr(0, 40)) +
                             "' is not a lab coordinate; leave the cell blank or NaN for a missing sample");
      rec.markers[(j - 2) / 3].position(static_cast<Eigen::Index>((j - 2) % 3), static_cast<Eigen::Index>(r)) =
          static_cast<float>(v * unit);
    }
  }
  for (auto& mk : rec.markers)
    for (Eigen::Index f = 0; f < mk.position.cols(); ++f)
      if (mk.position.col(f).hasNaN()) mk.position.col(f).setConstant(std::numeric_limits<float>::quiet_NaN());
  if (std::isfinite(first) && std::abs(first) < 1e12) rec.first_frame = static_cast<long>(first);
  const Eigen::Index n = rec.frames();
  if (rate <= 0 && n >= 2 && rec.time[n - 1] > rec.time[0])
    rec.point_rate = static_cast<double>(n - 1) / (rec.time[n - 1] - rec.time[0]);
  else if (rate <= 0)
    rec.warnings.push_back(name + ": no rate_hz comment and fewer than two increasing times; rate set to 1 Hz");
  return rec;
}

std::string marker_csv_text(const Recording& rec) {
  std::string out = "# bodytwin markers: units=m rate_hz=" + format_number(rec.point_rate) +
                    " first_frame=" + std::to_string(rec.first_frame) + "\nframe,time";
  for (const auto& m : rec.markers) out += "," + m.name + "_x," + m.name + "_y," + m.name + "_z";
  out += "\n";
  for (Eigen::Index f = 0; f < rec.frames(); ++f) {
    out += std::to_string(rec.first_frame + f) + "," + format_number(rec.time[f]);
    for (const auto& m : rec.markers)
      for (int a = 0; a < 3; ++a) {
        out += ',';
        if (!std::isnan(m.position(a, f))) out += textio::format_sample(m.position(a, f), 1.0);
      }
    out += "\n";
  }
  return out;
}

void write_marker_csv(const Recording& rec, const std::string& path) {
  for (const auto& m : rec.markers)
    if (m.name.find(',') != std::string::npos)
      throw InputError(path + ": marker name '" + m.name + "' contains a comma, which the CSV layout cannot hold");
  write_file_atomic(path, marker_csv_text(rec), {rec.source});
}

}  // namespace bodytwin::calib
