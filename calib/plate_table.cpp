#include "calib/plate_table.hpp"

#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace bodytwin::calib {

NumberTable parse_number_table(std::string_view text, const std::string& name) {
  NumberTable t;
  t.source = name;
  const auto lines = textio::split_lines(text);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = textio::trim(lines[i]);
    if (line.empty() || line.front() == '#') continue;
    const std::string where = name + ":" + std::to_string(i + 1);
    const auto cells = textio::split_cells(line, ',');
    std::vector<double> row;
    for (const auto& c : cells) {
      double v = NAN;
      if (textio::parse_cell(c, v) != textio::CellKind::Number)
        throw ParseError(where, "'" + std::string(textio::trim(c)) + "' is not a number (the table has no header)");
      row.push_back(v);
    }
    if (!t.rows.empty() && row.size() != t.rows.front().size())
      throw ParseError(where, "row has " + std::to_string(row.size()) + " cells, the first row " +
                                  std::to_string(t.rows.front().size()) + "; the file is damaged");
    t.rows.push_back(std::move(row));
  }
  return t;
}

Recording parse_plate_table(std::string_view text, const std::string& name, double cop_threshold) {
  const NumberTable t = parse_number_table(text, name);
  if (t.rows.size() < 2) throw ParseError(name, "fewer than 2 rows; give time, then Fx Fy Fz COPx COPy COPz per plate");
  const size_t width = t.rows.front().size();
  if (width < 7 || (width - 1) % 6 != 0)
    throw ParseError(name, std::to_string(width) +
                               " columns; give time [s], then Fx Fy Fz [N] and COPx COPy COPz [m] per plate (1 + 6 k)");
  const Eigen::Index n = static_cast<Eigen::Index>(t.rows.size());
  Recording rec;
  rec.source = name;
  rec.format = "csv";
  rec.time.resize(n);
  const int plates = static_cast<int>((width - 1) / 6);
  for (int p = 0; p < plates; ++p) {
    ForcePlate fp;
    fp.normal = Eigen::Vector3d::UnitZ();  // the table's lab frame is z up
    fp.force.resize(3, n);
    fp.cop.resize(3, n);
    fp.moment = Eigen::Matrix3Xd::Zero(3, n);
    rec.force_plates.push_back(fp);
  }
  for (Eigen::Index r = 0; r < n; ++r) {
    const std::vector<double>& row = t.rows[static_cast<size_t>(r)];
    for (double v : row)
      if (!std::isfinite(v)) throw ParseError(name + ": row " + std::to_string(r + 1), "a value is not finite");
    rec.time[r] = row[0];
    for (int p = 0; p < plates; ++p) {
      ForcePlate& fp = rec.force_plates[static_cast<size_t>(p)];
      for (int a = 0; a < 3; ++a) {
        fp.force(a, r) = row[1 + 6 * p + a];
        fp.cop(a, r) = row[4 + 6 * p + a];
      }
      if (!(fp.normal_force(r) > cop_threshold)) fp.cop.col(r).setConstant(NAN);
    }
  }
  const double h = (rec.time[n - 1] - rec.time[0]) / static_cast<double>(n - 1);
  for (Eigen::Index r = 1; r < n; ++r)
    if (!(h > 0) || !(std::abs(rec.time[r] - rec.time[r - 1] - h) <= 1e-6 * h + 1e-9))
      throw ParseError(name + ": row " + std::to_string(r + 1),
                       "time is not increasing uniformly (resample the plates to a constant rate)");
  rec.point_rate = rec.analog_rate = 1 / h;
  return rec;
}

Recording read_plate_table(const std::string& path, double cop_threshold) {
  return parse_plate_table(read_file(path), path, cop_threshold);
}

}  // namespace bodytwin::calib
