#include "calib/carried_load.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "calib/detail/yaml_keys.hpp"
#include "calib/filter.hpp"
#include "calib/plate_table.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::calib {

namespace {

const char* const kKeys = "name, mass_kg, trajectory, columns, bodies, lift_height_m, carried_s, time_offset_s";

double number(const YAML::Node& n, const std::string& field, const std::string& what) {
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(field + ": give " + what);
  }
}

std::vector<std::string> strings(const YAML::Node& n, const std::string& field) {
  if (!n.IsSequence() || n.size() == 0) throw InputError(field + ": give a list of names, e.g. [hand_l, hand_r]");
  std::vector<std::string> out;
  for (const auto& v : n) out.push_back(v.as<std::string>());
  return out;
}

/// The trajectory's rows as time and positions, by the named columns.
void read_trajectory(CarriedLoad& load, const std::string& path, const std::vector<std::string>& columns,
                     const std::string& field) {
  const auto at = [&](const std::string& c) {
    const auto it = std::find(columns.begin(), columns.end(), c);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  };
  const int ct = at("time"), cx = at("x"), cy = at("y"), cz = at("z");
  if (ct < 0 || cx < 0 || cz < 0) throw InputError(field + ".columns: name the time, x and z columns");
  const NumberTable t = parse_number_table(read_file(path), path);
  if (t.rows.size() < 5) throw ParseError(path, "fewer than 5 rows; give the object's trajectory");
  if (t.rows.front().size() != columns.size())
    throw ParseError(path, std::to_string(t.rows.front().size()) + " columns, but " + field + ".columns names " +
                               std::to_string(columns.size()));
  const Eigen::Index n = static_cast<Eigen::Index>(t.rows.size());
  load.time.resize(n);
  load.position = Eigen::Matrix3Xd::Zero(3, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const auto& row = t.rows[static_cast<size_t>(r)];
    load.time[r] = row[static_cast<size_t>(ct)];
    load.position(0, r) = row[static_cast<size_t>(cx)];
    if (cy >= 0) load.position(1, r) = row[static_cast<size_t>(cy)];
    load.position(2, r) = row[static_cast<size_t>(cz)];
    if (!load.position.col(r).allFinite() || !std::isfinite(load.time[r]))
      throw ParseError(path + ": row " + std::to_string(r + 1), "the time or a coordinate is not a number");
  }
  const double h = (load.time[n - 1] - load.time[0]) / static_cast<double>(n - 1);
  for (Eigen::Index r = 1; r < n; ++r)
    if (!(h > 0) || !(std::abs(load.time[r] - load.time[r - 1] - h) <= 1e-6 * h + 1e-9))
      throw ParseError(path + ": row " + std::to_string(r + 1), "time is not increasing uniformly (resample it)");
}

CarriedLoad parse_load(const YAML::Node& n, const std::string& field, const std::filesystem::path& base) {
  if (!n.IsMap()) throw InputError(field + ": give a map with " + std::string(kKeys));
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (std::string(", ").append(kKeys).append(",").find(", " + k + ",") == std::string::npos)
      throw InputError(field + "." + k + ": unknown key (use " + kKeys + ")");
  }
  CarriedLoad load;
  load.source = field;
  load.name = n["name"] ? n["name"].as<std::string>() : "load";
  if (!n["mass_kg"]) throw InputError(field + ".mass_kg: missing; give the object's mass in kg");
  load.mass = number(n["mass_kg"], field + ".mass_kg", "the object's mass in kg");
  if (!(load.mass > 0 && load.mass < 1000))
    throw InputError(field + ".mass_kg: not a physical mass (give kg, between 0 and 1000)");
  if (n["bodies"]) load.bodies = strings(n["bodies"], field + ".bodies");
  if (n["lift_height_m"]) load.lift_height = number(n["lift_height_m"], field + ".lift_height_m", "metres >= 0");
  if (!(load.lift_height >= 0)) throw InputError(field + ".lift_height_m: give metres >= 0");
  if (n["carried_s"]) {
    const YAML::Node c = n["carried_s"];
    if (!c.IsSequence() || c.size() != 2) throw InputError(field + ".carried_s: give [FROM, TO] in seconds");
    load.carried = {{number(c[0], field + ".carried_s", "[FROM, TO] in seconds"),
                     number(c[1], field + ".carried_s", "[FROM, TO] in seconds")}};
    if (!((*load.carried)[1] > (*load.carried)[0])) throw InputError(field + ".carried_s: give FROM < TO");
  }
  if (!n["trajectory"]) throw InputError(field + ".trajectory: missing; give the object's trajectory CSV");
  const std::vector<std::string> columns =
      n["columns"] ? strings(n["columns"], field + ".columns") : std::vector<std::string>{"time", "x", "z", "angle"};
  std::filesystem::path file = n["trajectory"].as<std::string>();
  if (file.is_relative()) file = base / file;
  read_trajectory(load, file.string(), columns, field);
  if (n["time_offset_s"])
    load.time.array() +=
        number(n["time_offset_s"], field + ".time_offset_s", "seconds added to the trajectory's times");
  return load;
}

/// Second derivative by central differences (one-sided at the ends).
Eigen::Matrix3Xd acceleration(const Eigen::Matrix3Xd& p, double h) {
  const Eigen::Index n = p.cols();
  const auto diff = [&](const Eigen::Matrix3Xd& x) {
    Eigen::Matrix3Xd d(3, n);
    d.col(0) = (x.col(1) - x.col(0)) / h;
    d.col(n - 1) = (x.col(n - 1) - x.col(n - 2)) / h;
    for (Eigen::Index i = 1; i + 1 < n; ++i) d.col(i) = (x.col(i + 1) - x.col(i - 1)) / (2 * h);
    return d;
  };
  return diff(diff(p));
}

}  // namespace

std::vector<CarriedLoad> read_carried_loads(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ParseError(path, std::string("not valid YAML (") + e.what() + ")");
  }
  detail::refuse_duplicate_keys(root, path);
  if (!root.IsMap() || !root["carried_loads"] || !root["carried_loads"].IsSequence() || root.size() != 1)
    throw InputError(path + ": carried_loads: give a list of loads (the only key of the file), see bodytwin id --help");
  const std::filesystem::path base = std::filesystem::path(path).parent_path();
  std::vector<CarriedLoad> out;
  for (size_t i = 0; i < root["carried_loads"].size(); ++i)
    out.push_back(parse_load(root["carried_loads"][i], path + ": carried_loads." + std::to_string(i), base));
  return out;
}

LoadSamples sample_load(const CarriedLoad& load, const std::vector<double>& time, const Eigen::Vector3d& gravity,
                        double filter_hz, int filter_order) {
  const Eigen::Index n = load.time.size();
  const double h = (load.time[n - 1] - load.time[0]) / static_cast<double>(n - 1);
  Eigen::Matrix3Xd p = load.position;
  if (filter_hz > 0) {
    ButterworthOptions b;
    b.cutoff_hz = filter_hz;
    b.order = filter_order;
    for (int a = 0; a < 3; ++a) {
      Eigen::VectorXd row = p.row(a).transpose();
      butterworth_zero_lag(row, 1 / h, b);
      p.row(a) = row.transpose();
    }
  }
  const Eigen::Matrix3Xd acc = acceleration(p, h);
  const double rest = load.position(2, 0);
  LoadSamples s;
  s.force = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(time.size()));
  s.point = s.force;
  s.carried.assign(time.size(), false);
  for (size_t k = 0; k < time.size(); ++k) {
    const double u = (time[k] - load.time[0]) / h;
    if (!(u >= -1e-9 && u <= static_cast<double>(n - 1) + 1e-9)) continue;
    const Eigen::Index i = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(u)), n - 2);
    const double f = std::clamp(u - static_cast<double>(i), 0.0, 1.0);
    const Eigen::Vector3d raw = (1 - f) * load.position.col(i) + f * load.position.col(i + 1);
    const bool carried = load.carried ? (time[k] >= (*load.carried)[0] && time[k] <= (*load.carried)[1])
                                      : raw.z() > rest + load.lift_height;
    if (!carried) continue;
    const Eigen::Vector3d a = (1 - f) * acc.col(i) + f * acc.col(i + 1);
    s.force.col(static_cast<Eigen::Index>(k)) = load.mass * (gravity - a);
    s.point.col(static_cast<Eigen::Index>(k)) = (1 - f) * p.col(i) + f * p.col(i + 1);
    s.carried[k] = true;
  }
  return s;
}

}  // namespace bodytwin::calib
