#include "calib/filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "calib/detail/spline.hpp"
#include "calib/gaps.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::calib {
namespace {

/// One second-order section, direct form II transposed: y = b0 x + z1, ...
struct Biquad {
  double b0, b1, b2, a1, a2;
};

/// Digital Butterworth low-pass of order n as biquads (a first-order section, b2 = a2 = 0, when n is odd),
/// from the analog prototype poles by the bilinear transform with pre-warping.
std::vector<Biquad> design(int n, double cutoff_hz, double rate_hz) {
  const double w = std::tan(M_PI * cutoff_hz / rate_hz);  // pre-warped analog cut-off (fs/2 normalised)
  std::vector<Biquad> s;
  for (int k = 0; k < n / 2; ++k) {
    // Conjugate pole pair of the prototype: s^2 + c w s + w^2, c = 2 sin((2k + 1) pi / 2n).
    const double c = 2.0 * std::sin(M_PI * (2.0 * k + 1.0) / (2.0 * n));
    const double w2 = w * w, d = 1.0 + c * w + w2;
    s.push_back({w2 / d, 2 * w2 / d, w2 / d, 2 * (w2 - 1) / d, (1 - c * w + w2) / d});
  }
  if (n % 2) {
    const double d = 1.0 + w;
    s.push_back({w / d, w / d, 0.0, (w - 1) / d, 0.0});
  }
  return s;
}

void run(const std::vector<Biquad>& sections, std::vector<double>& x) {
  for (const Biquad& q : sections) {
    // Steady state for a constant input x[0] (DC gain 1): no start-up transient.
    const double x0 = x.front();
    double z2 = (q.b2 - q.a2) * x0, z1 = (q.b1 - q.a1) * x0 + z2;
    for (double& v : x) {
      const double in = v, y = q.b0 * in + z1;
      z1 = q.b1 * in - q.a1 * y + z2;
      z2 = q.b2 * in - q.a2 * y;
      v = y;
    }
  }
}

/// Maximal runs of visible frames of `m` (the complement of its gaps).
std::vector<Gap> visible_runs(const Marker& m) {
  std::vector<Gap> runs;
  Eigen::Index start = 0;
  for (const Gap& g : find_gaps(m)) {
    if (g.first > start) runs.push_back({start, g.first - start});
    start = g.first + g.length;
  }
  if (start < m.position.cols()) runs.push_back({start, m.position.cols() - start});
  return runs;
}

}  // namespace

std::string ButterworthOptions::validate(double rate_hz) const {
  if (order < 2 || order > 16 || order % 2) return "order must be even, 2..16 (got " + std::to_string(order) + ")";
  if (!(cutoff_hz > 0) || !(cutoff_hz < 0.5 * rate_hz))
    return "cut-off must be > 0 and below half the sampling rate (" + format_number(0.5 * rate_hz) + " Hz)";
  // The per-pass corrected cut-off must also stay below Nyquist.
  const double corrected = cutoff_hz / std::pow(std::sqrt(2.0) - 1.0, 1.0 / order);
  if (!(corrected < 0.5 * rate_hz))
    return "cut-off " + format_number(cutoff_hz) + " Hz is too close to half the sampling rate for a zero-lag filter";
  return "";
}

void butterworth_zero_lag(Eigen::Ref<Eigen::VectorXd> x, double rate_hz, const ButterworthOptions& o) {
  if (const std::string m = o.validate(rate_hz); !m.empty()) throw InputError("Butterworth filter: " + m);
  const Eigen::Index n = x.size();
  if (n < 2) return;
  const int pass_order = o.order / 2;
  const double corrected = o.cutoff_hz / std::pow(std::sqrt(2.0) - 1.0, 1.0 / o.order);
  const auto sections = design(pass_order, corrected, rate_hz);
  // Odd reflection about each end, three cut-off periods long (bounded by the run), so the
  // start-up transient has died out before the data begins.
  const Eigen::Index pad = std::min<Eigen::Index>(
      n - 1, std::max<Eigen::Index>(3 * (o.order + 1), static_cast<Eigen::Index>(3 * rate_hz / o.cutoff_hz)));
  std::vector<double> y(static_cast<std::size_t>(n + 2 * pad));
  for (Eigen::Index i = 0; i < pad; ++i) {
    y[static_cast<std::size_t>(i)] = 2 * x[0] - x[pad - i];
    y[static_cast<std::size_t>(n + pad + i)] = 2 * x[n - 1] - x[n - 2 - i];
  }
  for (Eigen::Index i = 0; i < n; ++i) y[static_cast<std::size_t>(pad + i)] = x[i];
  run(sections, y);
  std::reverse(y.begin(), y.end());
  run(sections, y);
  std::reverse(y.begin(), y.end());
  for (Eigen::Index i = 0; i < n; ++i) x[i] = y[static_cast<std::size_t>(pad + i)];
}

void filter_recording(Recording& rec, const ButterworthOptions& o) {
  if (const std::string m = o.validate(rec.point_rate); !m.empty()) throw InputError("--filter: " + m);
  for (auto& m : rec.markers) {
    for (const Gap& run_frames : visible_runs(m)) {
      if (run_frames.length < 3) continue;
      for (int a = 0; a < 3; ++a) {
        Eigen::VectorXd v = m.position.row(a).segment(run_frames.first, run_frames.length).transpose().cast<double>();
        butterworth_zero_lag(v, rec.point_rate, o);
        m.position.row(a).segment(run_frames.first, run_frames.length) = v.transpose().cast<float>();
      }
    }
  }
  if (o.analogs && rec.analog_rate > 0) {
    if (const std::string m = o.validate(rec.analog_rate); !m.empty()) throw InputError("--filter (analog): " + m);
    for (auto& a : rec.analogs)
      if (a.values.size() >= 3 && a.values.allFinite()) {
        Eigen::VectorXd v = a.values.cast<double>();
        butterworth_zero_lag(v, rec.analog_rate, o);
        a.values = v.cast<float>();
      }
  }
}

namespace {

/// Bytes one frame of `rec` takes once resampled: time, marker positions,
/// residuals and camera masks, analog samples (float) and plate outputs (9
/// doubles per analog sample), plus the double copy of one channel that
/// linear interpolation builds.
double bytes_per_resampled_frame(const Recording& rec, Eigen::Index analog_per_frame) {
  double bytes = sizeof(double);
  for (const Marker& mk : rec.markers)
    bytes += 3 * sizeof(float) + (mk.residual.size() ? sizeof(float) : 0) + (mk.cameras.empty() ? 0 : 1);
  const double samples = static_cast<double>(analog_per_frame);
  bytes += samples * (static_cast<double>(rec.analogs.size()) * sizeof(float) + sizeof(double));
  bytes += samples * static_cast<double>(rec.force_plates.size()) * 9 * sizeof(double);
  return bytes;
}

/// Refuses a rate whose resampled recording would not fit in memory: the
/// frame count grows with the rate, and an unbounded one (--resample 1e7 on
/// a minute-long trial) would exhaust the machine rather than fail.
void check_resampled_size(const Recording& rec, double rate_hz, double frames, Eigen::Index analog_per_frame) {
  const double per_frame = bytes_per_resampled_frame(rec, analog_per_frame);
  if (frames * per_frame <= kMaxResampledBytes) return;
  const double duration = rec.frames() > 1 ? rec.time[rec.frames() - 1] - rec.time[0] : 0.0;
  const double max_rate = duration > 0 ? (kMaxResampledBytes / per_frame - 1) / duration : 0.0;
  throw InputError("--resample " + format_significant(rate_hz, 6) + " Hz: the " + format_significant(duration, 4) +
                   " s recording would have " + format_significant(frames, 15) + " frames of " +
                   std::to_string(rec.markers.size()) + " markers and " + std::to_string(rec.analogs.size()) +
                   " analog channels, about " + format_significant(frames * per_frame / 1e9, 3) + " GB (the limit is " +
                   format_significant(kMaxResampledBytes / 1e9, 3) + " GB); choose a rate of at most " +
                   format_significant(std::max(max_rate, 0.0), 3) + " Hz");
}

}  // namespace

Recording resample(const Recording& rec, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw InputError("resample: the new rate must be a positive number of Hz");
  const Eigen::Index n = rec.frames();
  const double t0 = n > 0 ? rec.time[0] : 0.0, t1 = n > 0 ? rec.time[n - 1] : 0.0;
  const double frames = n > 0 ? std::max(0.0, std::floor((t1 - t0) * rate_hz + 1e-9) + 1) : 0.0;
  const Eigen::Index spf = n > 0 ? rec.analog_samples() / n : 0;
  check_resampled_size(rec, rate_hz, frames, spf);
  Recording out = rec;
  const auto m = static_cast<Eigen::Index>(frames);
  out.point_rate = rate_hz;
  out.first_frame = static_cast<long>(std::lround(t0 * rate_hz)) + 1;
  out.time.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) out.time[i] = t0 + static_cast<double>(i) / rate_hz;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t k = 0; k < rec.markers.size(); ++k) {
    const Marker& src = rec.markers[k];
    Marker& dst = out.markers[k];
    dst.position.setConstant(3, m, nan);
    dst.residual = src.residual.size() ? Eigen::VectorXf::Constant(m, nan) : Eigen::VectorXf();
    dst.cameras.assign(src.cameras.empty() ? 0 : static_cast<std::size_t>(m), 0);
    for (const Gap& r : visible_runs(src)) {
      std::vector<double> t(static_cast<std::size_t>(r.length));
      for (Eigen::Index i = 0; i < r.length; ++i) t[static_cast<std::size_t>(i)] = rec.time[r.first + i];
      for (int a = 0; a < 3; ++a) {
        std::vector<double> y(t.size());
        for (Eigen::Index i = 0; i < r.length; ++i) y[static_cast<std::size_t>(i)] = src.position(a, r.first + i);
        const detail::NaturalSpline sp(t, y);
        const auto i0 = std::max<Eigen::Index>(0, static_cast<Eigen::Index>(std::floor((t.front() - t0) * rate_hz)));
        for (Eigen::Index i = i0; i < m; ++i) {
          const double ti = out.time[i];
          if (ti > t.back() + 1e-9) break;
          if (ti < t.front() - 1e-9) continue;
          dst.position(a, i) = static_cast<float>(sp(ti));
          if (dst.residual.size()) dst.residual[i] = 0.0;
        }
      }
    }
  }
  // Analog and plates: linear interpolation, keeping samples per frame.
  out.analog_rate = rate_hz * static_cast<double>(spf);
  const Eigen::Index ms = m * spf;
  auto lin = [&](const auto& v) {
    Eigen::VectorXd r(ms);
    for (Eigen::Index i = 0; i < ms; ++i) {
      const double u = (static_cast<double>(i) / out.analog_rate) * rec.analog_rate;
      const auto i0 = std::min<Eigen::Index>(static_cast<Eigen::Index>(std::floor(u)), v.size() - 1);
      const Eigen::Index i1 = std::min<Eigen::Index>(i0 + 1, v.size() - 1);
      const double w = u - static_cast<double>(i0);
      r[i] = (1 - w) * v[i0] + w * v[i1];
    }
    return r;
  };
  for (auto& a : out.analogs) a.values = spf > 0 ? lin(a.values).cast<float>() : Eigen::VectorXf();
  for (auto& p : out.force_plates)
    for (Eigen::Matrix3Xd* mat : {&p.force, &p.moment, &p.cop}) {
      Eigen::Matrix3Xd r(3, ms);
      for (int a = 0; a < 3; ++a)
        r.row(a) = spf > 0 ? lin(Eigen::VectorXd(mat->row(a).transpose())).transpose() : Eigen::RowVectorXd();
      *mat = r;
    }
  return out;
}

}  // namespace bodytwin::calib
