#include "calib/recording.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include "calib/c3d.hpp"
#include "calib/csv_markers.hpp"
#include "calib/trc.hpp"
#include "core/error.hpp"

namespace bodytwin::calib {
namespace {

bool iequal(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::toupper(static_cast<unsigned char>(x)) == std::toupper(static_cast<unsigned char>(y));
         });
}

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

std::size_t Parameter::count() const {
  std::size_t n = 1;
  for (int d : dims) n *= static_cast<std::size_t>(std::max(d, 0));
  return n;
}

std::vector<std::string> Parameter::strings() const {
  std::vector<std::string> out;
  if (type != Type::Char) return out;
  const std::size_t len = dims.empty() ? chars.size() : static_cast<std::size_t>(std::max(dims[0], 0));
  if (len == 0) return out;
  for (std::size_t at = 0; at + len <= chars.size(); at += len) {
    std::string s = chars.substr(at, len);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    out.push_back(s);
    if (dims.size() <= 1) break;
  }
  return out;
}

double Parameter::number(std::size_t i, double fallback) const { return i < numbers.size() ? numbers[i] : fallback; }

Parameter Parameter::make_numbers(const std::string& name, Type type, const std::vector<double>& values,
                                  std::vector<int> dims) {
  Parameter p;
  p.name = name;
  p.type = type;
  p.numbers = values;
  p.dims = dims.empty() && values.size() != 1 ? std::vector<int>{static_cast<int>(values.size())} : std::move(dims);
  return p;
}

Parameter Parameter::make_strings(const std::string& name, const std::vector<std::string>& values) {
  Parameter p;
  p.name = name;
  p.type = Type::Char;
  std::size_t len = 0;
  for (const auto& v : values) len = std::max(len, v.size());
  p.dims = {static_cast<int>(len), static_cast<int>(values.size())};
  for (const auto& v : values) p.chars += v + std::string(len - v.size(), ' ');
  return p;
}

const Parameter* ParameterGroup::find(const std::string& n) const {
  for (const auto& p : parameters)
    if (iequal(p.name, n)) return &p;
  return nullptr;
}

const ParameterGroup* ParameterSet::group(const std::string& n) const {
  for (const auto& g : groups)
    if (iequal(g.name, n)) return &g;
  return nullptr;
}

const Parameter* ParameterSet::find(const std::string& g, const std::string& n) const {
  const ParameterGroup* grp = group(g);
  return grp ? grp->find(n) : nullptr;
}

void ParameterSet::set(const std::string& g, const Parameter& p) {
  ParameterGroup* grp = nullptr;
  for (auto& x : groups)
    if (iequal(x.name, g)) grp = &x;
  if (!grp) {
    int id = 0;
    for (const auto& x : groups) id = std::max(id, x.id);
    groups.push_back(ParameterGroup{g, "", id + 1, false, {}});
    grp = &groups.back();
  }
  for (auto& q : grp->parameters)
    if (iequal(q.name, p.name)) {
      q = p;
      return;
    }
  grp->parameters.push_back(p);
}

void ParameterSet::erase(const std::string& g, const std::string& n) {
  for (auto& x : groups)
    if (iequal(x.name, g))
      x.parameters.erase(std::remove_if(x.parameters.begin(), x.parameters.end(),
                                        [&](const Parameter& p) { return iequal(p.name, n); }),
                         x.parameters.end());
}

int Recording::find_marker(const std::string& name) const {
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == name) return static_cast<int>(i);
  return -1;
}

const Marker& Recording::marker(const std::string& name) const {
  const int i = find_marker(name);
  if (i < 0)
    throw InputError((source.empty() ? std::string("recording") : source) + ": no marker named '" + name +
                     "'; run 'bodytwin inspect' to list the markers");
  return markers[static_cast<std::size_t>(i)];
}

int Recording::find_analog(const std::string& label) const {
  for (std::size_t i = 0; i < analogs.size(); ++i)
    if (analogs[i].label == label) return static_cast<int>(i);
  return -1;
}

Eigen::Index Recording::missing_samples() const {
  Eigen::Index n = 0;
  for (const auto& m : markers)
    for (Eigen::Index f = 0; f < m.position.cols(); ++f) n += m.visible(f) ? 0 : 1;
  return n;
}

void Recording::allocate_markers(const std::vector<std::string>& names, Eigen::Index n, bool with_residuals,
                                 bool fill_nan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  markers.assign(names.size(), Marker{});
  for (std::size_t i = 0; i < names.size(); ++i) {
    markers[i].name = names[i];
    markers[i].position.resize(3, n);
    if (with_residuals) markers[i].residual.resize(n);
    if (fill_nan) {
      markers[i].position.setConstant(nan);
      markers[i].residual.setConstant(nan);
    }
  }
  time.resize(n);
  const double t0 = point_rate > 0 ? static_cast<double>(first_frame - 1) / point_rate : 0.0;
  for (Eigen::Index f = 0; f < n; ++f) time[f] = point_rate > 0 ? t0 + static_cast<double>(f) / point_rate : 0.0;
}

double unit_to_metres(const std::string& unit) {
  std::string u;
  for (char c : unit)
    if (!std::isspace(static_cast<unsigned char>(c)))
      u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (u == "mm") return 1e-3;
  if (u == "cm") return 1e-2;
  if (u == "dm") return 1e-1;
  if (u == "m") return 1.0;
  return 0.0;
}

Recording read_recording(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == "c3d") return read_c3d(path);
  if (ext == "trc") return read_trc(path);
  if (ext == "csv") return read_marker_csv(path);
  throw InputError(path + ": unknown recording format '." + ext + "'; use a .c3d, .trc or .csv file");
}

void write_recording(const Recording& rec, const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == "c3d") return write_c3d(rec, path);
  if (ext == "trc") return write_trc(rec, path);
  if (ext == "csv") return write_marker_csv(rec, path);
  throw InputError(path + ": unknown recording format '." + ext + "'; write a .c3d, .trc or .csv file");
}

}  // namespace bodytwin::calib
