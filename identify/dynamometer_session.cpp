#include "identify/dynamometer_session.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "calib/filter.hpp"
#include "calib/recording.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "identify/csv_table.hpp"

namespace bodytwin::identify {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  return dot == std::string::npos ? "" : detail::lower_case(path.substr(dot + 1));
}

/// Factor to rad (angle), rad/s (velocity) or N·m (torque); 0 if unknown.
double unit_factor(const std::string& kind, std::string unit) {
  unit = detail::lower_case(unit);
  unit.erase(std::remove(unit.begin(), unit.end(), ' '), unit.end());
  if (kind == "angle") {
    // The readers give units as UTF-8, reading single-byte text as Latin-1: a
    // C3D's Latin-1 degree sign (c3d.org sample 35) arrives as "°", the code
    // page 437 one (byte 0xF8) as "ø". The raw bytes "\xB0" and "\xF8" are
    // what a channel unit given in a Latin-1 terminal holds.
    if (unit == "deg" || unit == "degree" || unit == "degrees" || unit == "°" || unit == "ø" || unit == "\xB0" ||
        unit == "\xF8")
      return kPi / 180.0;
    if (unit == "rad" || unit == "radian" || unit == "radians") return 1.0;
  } else if (kind == "velocity") {
    if (unit == "deg/s" || unit == "°/s") return kPi / 180.0;
    if (unit == "rad/s") return 1.0;
  } else {
    if (unit == "nm" || unit == "n.m" || unit == "n·m" || unit == "n*m") return 1.0;
    if (unit == "nmm" || unit == "n.mm" || unit == "n·mm") return 1e-3;
    if (unit == "knm") return 1e3;
  }
  return 0.0;
}

double checked_factor(const std::string& path, const std::string& channel, const std::string& kind,
                      const std::string& unit) {
  const double f = unit_factor(kind, unit);
  if (f == 0.0) {
    const char* valid = kind == "angle" ? "deg or rad" : kind == "velocity" ? "deg/s or rad/s" : "Nm, Nmm or kNm";
    throw InputError(path + ": channel '" + channel + "': unknown " + kind + " unit '" + unit + "'; give the " + kind +
                     " unit explicitly (" + valid + ")");
  }
  return f;
}

struct RawChannels {
  double rate = 0;
  Eigen::VectorXd angle, torque, velocity;
  std::string angle_unit, torque_unit, velocity_unit;  // as stated by the file ("" = not stated)
};

RawChannels read_c3d_channels(const std::string& path, const DynamometerChannels& ch) {
  const calib::Recording rec = calib::read_recording(path);
  auto list = [&] {
    std::string names;
    for (const auto& a : rec.analogs) names += (names.empty() ? "" : ", ") + a.label;
    return names.empty() ? std::string("none") : names;
  };
  auto get = [&](const std::string& label, const char* option, Eigen::VectorXd& out, std::string& unit) {
    const int i = rec.find_analog(label);
    if (i < 0)
      throw InputError(path + ": no analog channel '" + label + "' (channels: " + list() + "); choose one with " +
                       option);
    out = rec.analogs[i].values.cast<double>();
    unit = rec.analogs[i].unit;
  };
  RawChannels raw;
  raw.rate = rec.analog_rate;
  get(ch.angle, "--angle-channel", raw.angle, raw.angle_unit);
  get(ch.torque, "--torque-channel", raw.torque, raw.torque_unit);
  if (!ch.velocity.empty()) get(ch.velocity, "--velocity-channel", raw.velocity, raw.velocity_unit);
  return raw;
}

RawChannels read_csv_channels(const detail::CsvTable& table, const DynamometerChannels& ch) {
  const std::string& path = table.path;
  const int ia = table.column(ch.angle, "choose one with --angle-channel");
  const int it = table.column(ch.torque, "choose one with --torque-channel");
  const int iv = ch.velocity.empty() ? -1 : table.column(ch.velocity, "choose one with --velocity-channel");
  const int itime = ch.rate_hz > 0 ? -1 : table.column(ch.time, "choose one with --time-column (or give --rate)");
  std::vector<double> a, t, v, time;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    a.push_back(table.number(r, ia, ch.angle, false));
    t.push_back(table.number(r, it, ch.torque, false));
    if (iv >= 0) v.push_back(table.number(r, iv, ch.velocity, false));
    if (itime >= 0) time.push_back(table.number(r, itime, ch.time, false));
  }
  RawChannels raw;
  raw.angle = Eigen::Map<Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
  raw.torque = Eigen::Map<Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
  if (iv >= 0) raw.velocity = Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  if (ch.rate_hz > 0) {
    raw.rate = ch.rate_hz;
  } else if (time.size() >= 2) {
    const double dt = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
    if (!(dt > 0) || !std::isfinite(dt))  // a constant column passes the spacing check with dt = 0
      throw InputError(path + ": column '" + ch.time + "' does not increase (from " + std::to_string(time.front()) +
                       " to " + std::to_string(time.back()) +
                       " s); give the sampling rate instead (--rate, or rate_hz in the subject file)");
    for (std::size_t i = 1; i < time.size(); ++i)
      if (!(std::abs(time[i] - time[i - 1] - dt) <= 0.01 * dt))
        throw InputError(path + ": column '" + ch.time + "' line " + std::to_string(table.line_numbers[i]) +
                         ": samples are not uniformly spaced; resample the file or give --rate");
    raw.rate = 1.0 / dt;
  }
  return raw;
}

/// Isometric holds in the still run [i, j): each contraction (|τ − τ_rest| above
/// half of hold_min_torque) whose peak exceeds hold_min_torque contributes its
/// plateau. τ_rest = median torque over the run's first 0.2 s.
void add_holds(const DynamometerSession& s, const SegmentOptions& o, Eigen::Index i, Eigen::Index j,
               std::vector<Repetition>& reps) {
  if (static_cast<double>(j - i) / s.rate_hz < o.hold_min_duration) return;
  const Eigen::Index n_rest = std::min<Eigen::Index>(j - i, std::max<Eigen::Index>(1, std::lround(0.2 * s.rate_hz)));
  std::vector<double> head(s.tau.data() + i, s.tau.data() + i + n_rest);
  std::nth_element(head.begin(), head.begin() + head.size() / 2, head.end());
  const double rest = head[head.size() / 2];
  auto dev = [&](Eigen::Index k) { return std::abs(s.tau[k] - rest); };
  Eigen::Index k = i;
  while (k < j) {
    if (dev(k) <= 0.5 * o.hold_min_torque) {
      ++k;
      continue;
    }
    Eigen::Index e = k;
    double peak = 0;
    const bool positive = s.tau[k] > rest;
    while (e < j && dev(e) > 0.5 * o.hold_min_torque && (s.tau[e] > rest) == positive) peak = std::max(peak, dev(e++));
    if (peak >= o.hold_min_torque) {
      Eigen::Index b = k;
      while (b < e && dev(b) < o.plateau_fraction * peak) ++b;
      Eigen::Index f = e;
      while (f > b && dev(f - 1) < o.plateau_fraction * peak) --f;
      if (f > b && static_cast<double>(f - b) / s.rate_hz >= o.min_duration) {
        Repetition r;
        r.begin = b;
        r.end = f;
        r.q_min = s.q.segment(b, f - b).minCoeff();
        r.q_max = s.q.segment(b, f - b).maxCoeff();
        reps.push_back(r);
      }
    }
    k = e;
  }
}

/// The session of channels as a file stores them: units, signs and offset applied.
DynamometerSession session_of(const std::string& path, const RawChannels& raw, const DynamometerChannels& ch,
                              int min_samples) {
  const std::string au = !ch.angle_unit.empty() ? ch.angle_unit : !raw.angle_unit.empty() ? raw.angle_unit : "deg";
  const std::string tu = !ch.torque_unit.empty() ? ch.torque_unit : !raw.torque_unit.empty() ? raw.torque_unit : "Nm";
  Eigen::VectorXd q = raw.angle * (ch.angle_sign * checked_factor(path, ch.angle, "angle", au));
  q.array() -= ch.angle_offset;
  Eigen::VectorXd tau = raw.torque * (ch.torque_sign * checked_factor(path, ch.torque, "torque", tu));
  Eigen::VectorXd qdot;
  if (raw.velocity.size()) {
    const std::string vu = !ch.velocity_unit.empty()    ? ch.velocity_unit
                           : !raw.velocity_unit.empty() ? raw.velocity_unit
                                                        : "deg/s";
    qdot = raw.velocity * (ch.angle_sign * checked_factor(path, ch.velocity, "velocity", vu));
  }
  return make_dynamometer_session(path, raw.rate, std::move(q), std::move(tau), ch, min_samples, std::move(qdot));
}

}  // namespace

std::string DynamometerChannels::validate() const {
  if (angle.empty() || torque.empty()) return "the angle and torque channel names must not be empty";
  if (angle_sign != 1 && angle_sign != -1) return "angle sign must be +1 or -1";
  if (torque_sign != 1 && torque_sign != -1) return "torque sign must be +1 or -1";
  if (!(rate_hz >= 0)) return "rate must be positive (Hz) or 0 to use the time column";
  if (!(filter_hz >= 0) || !(resample_hz >= 0)) return "filter and resample frequencies must be >= 0 Hz";
  for (const auto& [kind, unit] :
       {std::pair<std::string, std::string>{"angle", angle_unit}, {"velocity", velocity_unit}, {"torque", torque_unit}})
    if (!unit.empty() && unit_factor(kind, unit) == 0.0) return "unknown " + kind + " unit '" + unit + "'";
  return "";
}

DynamometerSession make_dynamometer_session(const std::string& source, double rate_hz, Eigen::VectorXd q,
                                            Eigen::VectorXd tau, const DynamometerChannels& ch, int min_samples,
                                            Eigen::VectorXd qdot) {
  if (const std::string m = ch.validate(); !m.empty()) throw InputError(source + ": " + m);
  const Eigen::Index n = q.size();
  if (n < min_samples || n < 8)
    throw InputError(source + ": only " + std::to_string(n) + " samples of '" + ch.angle + "'; need at least " +
                     std::to_string(std::max(min_samples, 8)) + " for a fit");
  if (!(rate_hz > 0)) throw InputError(source + ": sample rate unknown; give --rate [Hz]");
  if (tau.size() != n || (qdot.size() != 0 && qdot.size() != n))
    throw InputError(source + ": channels '" + ch.angle + "' and '" + ch.torque + "' have different lengths");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(q[i]) || !std::isfinite(tau[i]) || (qdot.size() && !std::isfinite(qdot[i])))
      throw InputError(source + ": sample " + std::to_string(i) + " of '" + ch.angle + "'/'" + ch.torque +
                       "' is not finite; fill or cut the gap first");
  const double range = q.maxCoeff() - q.minCoeff();
  if (!(range > 1e-3))
    throw InputError(source + ": channel '" + ch.angle + "' is constant (range " + std::to_string(range) +
                     " rad): not a moving dynamometer session; check the channel name");

  DynamometerSession s;
  s.source = source;
  if (ch.filter_hz > 0) {
    calib::ButterworthOptions f;
    f.cutoff_hz = std::min(ch.filter_hz, 0.45 * rate_hz);
    if (f.cutoff_hz < ch.filter_hz)
      s.warnings.push_back("filter cut-off lowered to " + std::to_string(f.cutoff_hz) + " Hz (sample rate " +
                           std::to_string(rate_hz) + " Hz)");
    s.filter_hz = f.cutoff_hz;
    calib::butterworth_zero_lag(q, rate_hz, f);
    calib::butterworth_zero_lag(tau, rate_hz, f);
    if (qdot.size()) calib::butterworth_zero_lag(qdot, rate_hz, f);
  }
  if (qdot.size() == 0) {  // central differences (one-sided at the ends)
    qdot.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index a = std::max<Eigen::Index>(i - 1, 0), b = std::min<Eigen::Index>(i + 1, n - 1);
      qdot[i] = (q[b] - q[a]) * rate_hz / static_cast<double>(b - a);
    }
  }
  const Eigen::Index step = ch.resample_hz > 0 ? std::max<Eigen::Index>(1, std::lround(rate_hz / ch.resample_hz)) : 1;
  const Eigen::Index m = (n + step - 1) / step;
  s.rate_hz = rate_hz / static_cast<double>(step);
  s.time.resize(m);
  s.q.resize(m);
  s.qdot.resize(m);
  s.tau.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    s.time[i] = static_cast<double>(i * step) / rate_hz;
    s.q[i] = q[i * step];
    s.qdot[i] = qdot[i * step];
    s.tau[i] = tau[i * step];
  }
  return s;
}

DynamometerSession read_dynamometer_session(const std::string& path, const DynamometerChannels& ch, int min_samples) {
  if (const std::string m = ch.validate(); !m.empty()) throw InputError(path + ": " + m);
  const std::string ext = extension(path);
  RawChannels raw;
  if (ext == "c3d") {
    raw = read_c3d_channels(path, ch);
  } else if (ext == "csv" || ext == "txt" || ext == "tsv") {
    raw = read_csv_channels(detail::read_csv_table(path), ch);
  } else {
    throw InputError(path + ": unknown dynamometer file type '." + ext + "'; expected .c3d or .csv");
  }
  return session_of(path, raw, ch, min_samples);
}

DynamometerSession parse_dynamometer_csv(std::string_view text, const std::string& source,
                                         const DynamometerChannels& ch, int min_samples) {
  if (const std::string m = ch.validate(); !m.empty()) throw InputError(source + ": " + m);
  return session_of(source, read_csv_channels(detail::parse_csv_table(text, source), ch), ch, min_samples);
}

std::string SegmentOptions::validate() const {
  if (!(min_speed > 0)) return "minimum speed must be > 0 rad/s";
  if (!(plateau_fraction > 0 && plateau_fraction < 1)) return "plateau fraction must lie in (0, 1)";
  if (!(min_range >= 0) || !(min_duration >= 0) || !(hold_min_duration >= 0) || !(hold_min_torque > 0))
    return "minimum range, durations and hold torque must be >= 0";
  return "";
}

std::vector<Repetition> segment_repetitions(const DynamometerSession& s, const SegmentOptions& o) {
  if (const std::string m = o.validate(); !m.empty()) throw InputError(s.source + ": segmentation: " + m);
  std::vector<Repetition> reps;
  const Eigen::Index n = s.q.size();
  Eigen::Index i = 0;
  while (i < n) {
    const int dir = s.qdot[i] > o.min_speed ? 1 : s.qdot[i] < -o.min_speed ? -1 : 0;
    Eigen::Index j = i;
    if (dir == 0) {
      while (j < n && std::abs(s.qdot[j]) <= o.min_speed) ++j;
      add_holds(s, o, i, j, reps);
      i = j;
      continue;
    }
    while (j < n && dir * s.qdot[j] > o.min_speed) ++j;
    // Movement run [i, j): the plateau is where the speed is near the run's median.
    std::vector<double> speeds;
    for (Eigen::Index k = i; k < j; ++k) speeds.push_back(std::abs(s.qdot[k]));
    std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
    const double median = speeds[speeds.size() / 2];
    Eigen::Index b = i, e = j;
    while (b < e && std::abs(s.qdot[b]) < o.plateau_fraction * median) ++b;
    while (e > b && std::abs(s.qdot[e - 1]) < o.plateau_fraction * median) --e;
    if (e > b) {
      Repetition r;
      r.begin = b;
      r.end = e;
      r.direction = dir;
      r.speed = median;
      r.q_min = s.q.segment(b, e - b).minCoeff();
      r.q_max = s.q.segment(b, e - b).maxCoeff();
      const double duration = static_cast<double>(e - b) / s.rate_hz;
      if (r.q_max - r.q_min >= o.min_range && duration >= o.min_duration) reps.push_back(r);
    }
    i = j;
  }
  if (reps.empty())
    throw InputError(s.source + ": no repetition or isometric hold found (speed above " + std::to_string(o.min_speed) +
                     " rad/s over at least " + std::to_string(o.min_range) +
                     " rad); check the angle channel and its unit");
  return reps;
}

}  // namespace bodytwin::identify
