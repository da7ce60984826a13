#include "calib/motion_table.hpp"

#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/text.hpp"

namespace bodytwin::calib {

OpenSimTable parse_motion_csv(std::string_view text, const std::string& path) {
  const auto lines = textio::split_lines(text);
  if (lines.empty()) throw ParseError(path, "empty; give the ik.csv that bodytwin ik writes");
  const auto head = textio::split_cells(lines[0], ',');
  if (head.empty() || textio::trim(head[0]) != "time")
    throw ParseError(path + ":1", "the first column must be 'time' (s), then one column per DoF (rad, m)");
  OpenSimTable t;
  t.in_degrees = false;
  for (size_t c = 1; c < head.size(); ++c) t.labels.emplace_back(textio::trim(head[c]));
  std::vector<double> cells;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (textio::trim(lines[i]).empty()) continue;
    const auto row = textio::split_cells(lines[i], ',');
    const std::string where = path + ":" + std::to_string(i + 1);
    if (row.size() != head.size())
      throw ParseError(where, "row has " + std::to_string(row.size()) + " cells for " + std::to_string(head.size()) +
                                  " columns; the file is damaged");
    for (size_t c = 0; c < row.size(); ++c) {
      double v = NAN;
      if (textio::parse_cell(row[c], v) != textio::CellKind::Number || std::isinf(v) || (c == 0 && std::isnan(v)))
        throw ParseError(where, "'" + std::string(textio::trim(row[c])) + "' is not a number");
      cells.push_back(v);
    }
    t.time.push_back(cells[cells.size() - head.size()]);
  }
  const size_t w = head.size();
  t.values.resize(static_cast<Eigen::Index>(t.time.size()), static_cast<Eigen::Index>(t.labels.size()));
  for (size_t r = 0; r < t.time.size(); ++r)
    for (size_t c = 0; c < t.labels.size(); ++c)
      t.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = cells[r * w + c + 1];
  return t;
}

OpenSimTable read_motion_table(const std::string& path) {
  return is_opensim_table_path(path) ? read_opensim_table(path) : parse_motion_csv(read_file(path), path);
}

std::string motion_csv_text(const OpenSimTable& t) {
  std::string out = "time";
  for (const auto& l : t.labels) out += "," + l;
  out += "\n";
  for (size_t r = 0; r < t.time.size(); ++r) {
    out += format_number(t.time[r]);
    for (Eigen::Index c = 0; c < t.values.cols(); ++c)
      out += "," + format_number(t.values(static_cast<Eigen::Index>(r), c));
    out += "\n";
  }
  return out;
}

void to_radians(OpenSimTable& t, const Model& m) {
  if (!t.in_degrees.value_or(false)) return;
  for (size_t c = 0; c < t.labels.size(); ++c)
    if (const int j = m.dof_index(t.labels[c]); j >= 0 && m.joint_type[j] == JointType::Revolute)
      t.values.col(static_cast<Eigen::Index>(c)) *= M_PI / 180.0;
  t.in_degrees = false;
}

}  // namespace bodytwin::calib
