#include "calib/trc.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/text.hpp"

namespace bodytwin::calib {
namespace {

using textio::CellKind;
using textio::parse_cell;
using textio::split_cells;
using textio::split_lines;
using textio::to_utf8;
using textio::trim;

std::string base_name(const std::string& path) {
  const auto s = path.find_last_of("/\\");
  return s == std::string::npos ? path : path.substr(s + 1);
}

// Two markers of one name: every later step (joint centres, scaling) would
// silently use the first of them.
void refuse_duplicate_names(const std::vector<std::string>& names, const std::string& file) {
  std::map<std::string, std::size_t> marker_of;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (const auto [at, fresh] = marker_of.emplace(names[i], i); !fresh)
      throw ParseError(file + ": line 4", "markers " + std::to_string(at->second + 1) + " and " +
                                              std::to_string(i + 1) + " are both named '" + names[i] +
                                              "'; rename one of them");
}

}  // namespace

Recording read_trc(const std::string& path) { return read_trc_text(read_file(path), path); }

Recording read_trc_text(std::string_view text, const std::string& name) {
  Recording rec;
  rec.source = name;
  rec.format = "trc";
  auto warn = [&](const std::string& w) { rec.warnings.push_back(name + ": " + w); };
  const auto lines = split_lines(text);
  if (lines.empty() || trim(lines[0]).rfind("PathFileType", 0) != 0)
    throw ParseError(name + ": line 1", "does not start with 'PathFileType'; not a TRC file");
  if (lines.size() < 5)
    throw ParseError(name,
                     "has " + std::to_string(lines.size()) + " lines, fewer than the 5 header lines of a TRC file");

  // Lines 2-3: header keys and values, kept as parameters of group TRC.
  const char sep = lines[1].find('\t') != std::string_view::npos ? '\t' : ' ';
  const auto keys = split_cells(lines[1], sep);
  const auto values = split_cells(lines[2], sep);
  std::map<std::string, std::string> header;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const std::string k = to_utf8(trim(keys[i]));
    if (k.empty()) continue;
    const std::string v = i < values.size() ? to_utf8(trim(values[i])) : "";
    header[k] = v;
    rec.parameters.set("TRC", Parameter::make_strings(k, {v}));
  }
  auto header_number = [&](const char* key, double fallback) {
    double v;
    auto it = header.find(key);
    return it != header.end() && parse_cell(it->second, v) == CellKind::Number && std::isfinite(v) ? v : fallback;
  };
  rec.point_rate = header_number("DataRate", header_number("CameraRate", 0));
  if (!(rec.point_rate > 0)) {
    warn("DataRate is missing or not positive; using the Time column to define the rate");
    rec.point_rate = 0;
  }
  rec.source_units = header.count("Units") ? header["Units"] : "";
  double unit = unit_to_metres(rec.source_units);
  if (unit == 0) {
    warn("Units is '" + rec.source_units + "' (mm, cm or m expected); assuming mm");
    rec.source_units = "mm";
    unit = 1e-3;
  }

  // Line 4: names in order (OpenSim files sometimes shift them by one column).
  std::vector<std::string> names;
  const auto name_cells = split_cells(lines[3], '\t');
  for (std::size_t i = 2; i < name_cells.size(); ++i)
    if (!trim(name_cells[i]).empty()) names.push_back(to_utf8(trim(name_cells[i])));
  const double declared_markers = header_number("NumMarkers", -1);

  // Data rows: every non-blank line after line 5.
  std::vector<std::string_view> rows;
  std::size_t max_values = 0;
  for (std::size_t i = 5; i < lines.size(); ++i) {
    if (trim(lines[i]).empty()) continue;
    rows.push_back(lines[i]);
  }
  const char dsep = !rows.empty() && rows[0].find('\t') == std::string_view::npos ? ' ' : '\t';
  std::vector<std::vector<std::string_view>> cells(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    cells[r] = split_cells(rows[r], dsep);
    std::size_t n = cells[r].size();
    while (n > 2 && trim(cells[r][n - 1]).empty()) --n;
    // A row that lost or gained one cell would read every later marker shifted by a coordinate.
    if (n > 2 && (n - 2) % 3 != 0)
      throw ParseError(name + ": data row " + std::to_string(r + 1) + " (line " + std::to_string(r + 7) + ")",
                       "has " + std::to_string(n - 2) +
                           " values after Frame# and Time, not 3 per marker: a column is "
                           "missing or extra (line 4 names " +
                           std::to_string(names.size()) + " markers)");
    cells[r].resize(n);
    max_values = std::max(max_values, n > 2 ? n - 2 : 0);
  }
  const std::size_t data_markers = (max_values + 2) / 3;
  if (declared_markers >= 0 && static_cast<double>(names.size()) != declared_markers)
    warn("NumMarkers is " + format_number(declared_markers) + " but line 4 names " + std::to_string(names.size()) +
         " markers; using the names");
  if (data_markers > names.size()) {
    warn("rows hold values for " + std::to_string(data_markers) + " markers but only " + std::to_string(names.size()) +
         " are named; the others are kept as Unnamed<k>");
    for (std::size_t k = names.size(); k < data_markers; ++k) names.push_back("Unnamed" + std::to_string(k + 1));
  }
  refuse_duplicate_names(names, name);
  const double declared_frames = header_number("NumFrames", -1);
  if (declared_frames >= 0 && static_cast<double>(rows.size()) != declared_frames)
    warn("NumFrames is " + format_number(declared_frames) + " but the file has " + std::to_string(rows.size()) +
         " data rows; reading the rows");

  // Bound the allocation by the text: a few bytes per stored value at least.
  const double nvalues = 3.0 * static_cast<double>(names.size()) * static_cast<double>(rows.size());
  if (nvalues * 8 > 64.0 * static_cast<double>(text.size()) + 16e6)
    throw ParseError(name, std::to_string(names.size()) + " markers x " + std::to_string(rows.size()) +
                               " rows is far more than the file's " + std::to_string(text.size()) +
                               " bytes can hold; the header is damaged");
  const auto nframes = static_cast<Eigen::Index>(rows.size());
  rec.allocate_markers(names, nframes, false);
  double frame0 = 1;
  if (!rows.empty() && parse_cell(cells[0][0], frame0) == CellKind::Number && std::isfinite(frame0) &&
      std::abs(frame0) < 1e12)
    rec.first_frame = static_cast<long>(frame0);
  bool time_ok = true;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto& c = cells[r];
    double t;
    if (c.size() < 2 || parse_cell(c[1], t) != CellKind::Number || !std::isfinite(t)) {
      time_ok = false;
      t = std::numeric_limits<double>::quiet_NaN();
    }
    rec.time[static_cast<Eigen::Index>(r)] = t;
    for (std::size_t j = 2; j < c.size(); ++j) {
      double v;
      const CellKind kind = parse_cell(c[j], v);
      if (kind == CellKind::Invalid)
        throw ParseError(name + ": data row " + std::to_string(r + 1) + " (line " + std::to_string(r + 7) +
                             "), column " + std::to_string(j + 1),
                         "'" + std::string(trim(c[j]).substr(0, 40)) + "' is not a number");
      if (!textio::plausible_coordinate(v * unit))
        throw ParseError(name + ": data row " + std::to_string(r + 1) + " (line " + std::to_string(r + 7) +
                             "), column " + std::to_string(j + 1),
                         "'" + std::string(trim(c[j]).substr(0, 40)) +
                             "' is not a lab coordinate; leave the cell blank or NaN for a missing sample");
      const std::size_t m = (j - 2) / 3, axis = (j - 2) % 3;
      rec.markers[m].position(static_cast<Eigen::Index>(axis), static_cast<Eigen::Index>(r)) =
          static_cast<float>(v * unit);
    }
  }
  // A marker is missing when any coordinate is: keep the three consistent.
  for (auto& mk : rec.markers)
    for (Eigen::Index f = 0; f < nframes; ++f)
      if (mk.position.col(f).hasNaN()) mk.position.col(f).setConstant(std::numeric_limits<float>::quiet_NaN());

  if (!time_ok) {
    if (rec.point_rate <= 0) throw ParseError(name, "neither DataRate nor the Time column gives the sampling times");
    warn("the Time column is blank or not numeric in some rows; times computed from DataRate");
    for (Eigen::Index f = 0; f < nframes; ++f)
      rec.time[f] = static_cast<double>(rec.first_frame - 1 + f) / rec.point_rate;
  } else if (nframes >= 2) {
    const double dt = (rec.time[nframes - 1] - rec.time[0]) / static_cast<double>(nframes - 1);
    if (rec.point_rate <= 0 && dt > 0)
      rec.point_rate = 1.0 / dt;
    else if (rec.point_rate > 0 && std::abs(dt * rec.point_rate - 1.0) > 1e-3)
      warn("the Time column advances " + format_number(dt) + " s per row but DataRate is " +
           format_number(rec.point_rate) + " Hz; keeping the Time column (frames are not uniformly at DataRate)");
  }
  if (rec.point_rate <= 0) rec.point_rate = 1.0;
  return rec;
}

std::string TrcWriteOptions::validate() const {
  if (!units.empty() && units != "mm" && units != "m") return "units must be \"mm\" or \"m\" (got \"" + units + "\")";
  return "";
}

std::string trc_text(const Recording& rec, const std::string& file_name, const TrcWriteOptions& options) {
  if (const std::string m = options.validate(); !m.empty()) throw InputError("TRC output: " + m);
  std::string units = options.units;
  if (units.empty()) units = rec.source_units == "m" ? "m" : "mm";
  const double metres_per_unit = unit_to_metres(units);
  const char* eol = options.crlf ? "\r\n" : "\n";
  const auto fmt = [](double v) { return format_number(v); };
  const Eigen::Index n = rec.frames();
  const std::string nf = std::to_string(n), nm = std::to_string(rec.markers.size());
  std::string out;
  out.reserve(static_cast<std::size_t>(n) * (rec.markers.size() * 30 + 20) + 4096);
  out += "PathFileType\t4\t(X/Y/Z)\t" + file_name + eol;
  out += std::string(
             "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames") +
         eol;
  out += fmt(rec.point_rate) + "\t" + fmt(rec.point_rate) + "\t" + nf + "\t" + nm + "\t" + units + "\t" +
         fmt(rec.point_rate) + "\t" + std::to_string(rec.first_frame) + "\t" + nf + eol;
  out += "Frame#\tTime";
  for (const auto& m : rec.markers) out += "\t" + m.name + "\t\t";
  out += eol;
  out += "\t";
  for (std::size_t i = 1; i <= rec.markers.size(); ++i) {
    const std::string s = std::to_string(i);
    out += "\tX" + s + "\tY" + s + "\tZ" + s;
  }
  out += eol;
  out += eol;
  for (Eigen::Index f = 0; f < n; ++f) {
    out += std::to_string(rec.first_frame + f);
    out += '\t';
    out += fmt(rec.time[f]);
    for (const auto& m : rec.markers) {
      for (int a = 0; a < 3; ++a) {
        out += '\t';
        const float v = m.position(a, f);
        out += std::isnan(v) ? options.missing : textio::format_sample(v, metres_per_unit);
      }
    }
    out += eol;
  }
  return out;
}

void write_trc(const Recording& rec, const std::string& path, const TrcWriteOptions& options) {
  write_file_atomic(path, trc_text(rec, base_name(path), options), {rec.source});
}

}  // namespace bodytwin::calib
