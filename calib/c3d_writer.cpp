// Writing C3D (Intel processor): the parameters the data layout depends on are
// regenerated from the Recording, every other group is written back as read.
// Round trip: read -> write -> read gives identical positions, residuals,
// analog values, events and plates, because each value is re-encoded with
// the scale it was decoded with (see the read formulas in c3d_reader.cpp).
#include <algorithm>
#include <cmath>

#include "calib/c3d.hpp"
#include "calib/detail/c3d_codec.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::calib {
namespace {

using detail::store_f32;
using detail::store_i16;
using detail::to_float;
using T = Parameter::Type;

constexpr std::size_t kBlock = 512;

/// GROUP:NAME, NAME2, NAME3, ... of at most 255 strings each (C3D dimension limit).
void put_strings(ParameterSet& ps, const std::string& g, const std::string& n, const std::vector<std::string>& values) {
  for (int k = 2; k < 1000; ++k) ps.erase(g, n + std::to_string(k));
  std::size_t len = 1;
  for (const auto& v : values) len = std::max(len, v.size());
  if (len > 255) throw InputError("C3D output: " + g + ":" + n + " has a string longer than 255 characters");
  for (std::size_t at = 0, k = 1; at < values.size() || k == 1; at += 255, ++k) {
    std::vector<std::string> part(values.begin() + static_cast<long>(std::min(at, values.size())),
                                  values.begin() + static_cast<long>(std::min(at + 255, values.size())));
    Parameter p = Parameter::make_strings(k == 1 ? n : n + std::to_string(k), part);
    p.dims[0] = static_cast<int>(len);
    p.chars.clear();
    for (const auto& v : part) p.chars += v + std::string(len - v.size(), ' ');
    if (const Parameter* old = ps.find(g, p.name)) p.description = old->description;
    ps.set(g, p);
    if (at + 255 >= values.size()) break;
  }
}

void put_numbers(ParameterSet& ps, const std::string& g, const std::string& n, T type, const std::vector<double>& v,
                 std::vector<int> dims = {}) {
  Parameter p = Parameter::make_numbers(n, type, v, std::move(dims));
  if (const Parameter* old = ps.find(g, n)) p.description = old->description;
  ps.set(g, p);
}

/// A 16-bit count as C3D stores it (values above 32767 wrap to negative words).
double word(std::size_t v) { return static_cast<double>(static_cast<std::int16_t>(static_cast<std::uint16_t>(v))); }

}  // namespace

std::string C3DWriteOptions::validate() const {
  if (!(point_scale >= 0) || !std::isfinite(point_scale)) return "point_scale must be >= 0 (0 = automatic)";
  return "";
}

namespace {

// How the file will store the recording: decided once, used by every part.
struct Plan {
  bool from_c3d = false, is_float = true, analog_unsigned = false;
  std::string units;   // POINT:UNITS
  double unit = 1e-3;  // metres per unit
  Eigen::Index frames = 0;
  std::size_t points = 0, channels = 0, spf = 0;  // spf: analog samples per frame
  double scale_f = 0.1;                           // |POINT:SCALE| as the file's float holds it
  long first = 1, last = 1;                       // frame numbers
};

// Checks what C3D can hold and chooses storage, unit and integer scale.
Plan plan_file(const Recording& rec, const C3DWriteOptions& options) {
  Plan p;
  p.from_c3d = rec.format == "c3d";
  p.is_float = options.storage == C3DWriteOptions::Storage::Float ||
               (options.storage == C3DWriteOptions::Storage::Source && (!p.from_c3d || rec.c3d.is_float));
  p.units = rec.source_units;
  p.unit = unit_to_metres(p.units);
  if (p.unit == 0) p.units = "mm", p.unit = 1e-3;
  p.frames = rec.frames();
  if (p.frames == 0) throw InputError("C3D output: the recording has no frames; a C3D file cannot hold an empty trial");
  p.points = rec.markers.size(), p.channels = rec.analogs.size();
  if (p.points > 65535) throw InputError("C3D output: more than 65535 markers");
  if (p.channels > 255) throw InputError("C3D output: more than 255 analog channels are not supported");
  for (const auto& m : rec.markers)
    if (m.position.cols() != p.frames)
      throw InputError("C3D output: marker " + m.name + " has a different frame count");
  const Eigen::Index spf = p.channels > 0 ? rec.analog_samples() / p.frames : 0;
  p.spf = static_cast<std::size_t>(spf);
  for (const auto& a : rec.analogs)
    if (a.values.size() != spf * p.frames)
      throw InputError("C3D output: analog channel " + a.label + " is not a whole number of samples per frame");
  if (!(rec.point_rate > 0)) throw InputError("C3D output: the point rate must be positive");

  // Integer scale: the source's, the option's, or the finest that fits the largest coordinate.
  double scale =
      options.point_scale > 0 ? options.point_scale : (p.from_c3d && !rec.c3d.is_float ? rec.c3d.point_scale : 0.0);
  if (scale <= 0) {
    double biggest = 0;
    for (const auto& m : rec.markers)
      for (Eigen::Index f = 0; f < p.frames; ++f)
        if (m.visible(f)) biggest = std::max(biggest, m.position.col(f).cwiseAbs().maxCoeff() / p.unit);
    scale = p.from_c3d && rec.c3d.point_scale > 0 ? rec.c3d.point_scale : 0.1;
    if (!p.is_float && biggest > 0) scale = static_cast<double>(to_float(biggest / 32000.0));
  }
  p.scale_f = to_float(scale);
  const Parameter* fmt = rec.parameters.find("ANALOG", "FORMAT");
  p.analog_unsigned = !p.is_float && fmt && !fmt->strings().empty() && fmt->strings()[0].rfind("UNSIGNED", 0) == 0;
  p.first = std::max<long>(rec.first_frame, 1);
  p.last = p.first + static_cast<long>(p.frames) - 1;
  return p;
}

void point_parameters(ParameterSet& ps, const Recording& rec, const Plan& p) {
  std::vector<std::string> labels, descriptions;
  for (const auto& m : rec.markers) labels.push_back(m.name), descriptions.push_back(m.description);
  put_numbers(ps, "POINT", "USED", T::Int16, {word(p.points)});
  put_numbers(ps, "POINT", "FRAMES", T::Int16,
              {word(static_cast<std::size_t>(std::min<Eigen::Index>(p.frames, 65535)))});
  ps.erase("POINT", "LONG_FRAMES");
  if (p.frames > 65535) put_numbers(ps, "POINT", "LONG_FRAMES", T::Float, {static_cast<double>(p.frames)});
  put_numbers(ps, "POINT", "SCALE", T::Float, {p.is_float ? -p.scale_f : p.scale_f});
  put_numbers(ps, "POINT", "RATE", T::Float, {rec.point_rate});
  put_numbers(ps, "POINT", "DATA_START", T::Int16, {0});
  put_strings(ps, "POINT", "UNITS", {p.units});
  put_strings(ps, "POINT", "LABELS", labels);
  put_strings(ps, "POINT", "DESCRIPTIONS", descriptions);
}

void analog_parameters(ParameterSet& ps, const Recording& rec, const Plan& p) {
  // Analog: keep SCALE x GEN_SCALE of the source when it reproduces each channel's factor.
  const Parameter* src_scale = rec.parameters.find("ANALOG", "SCALE");
  const double gen = p.from_c3d && rec.parameters.find("ANALOG", "GEN_SCALE")
                         ? rec.parameters.find("ANALOG", "GEN_SCALE")->number(0, 1)
                         : 1.0;
  std::vector<double> ascale(p.channels), aoffset(p.channels);
  std::vector<std::string> alabels, aunits, adesc;
  bool keep_gen = p.from_c3d && src_scale && src_scale->numbers.size() >= p.channels;
  for (std::size_t c = 0; c < p.channels && keep_gen; ++c)
    keep_gen = src_scale->numbers[c] * gen == rec.analogs[c].scale;
  for (std::size_t c = 0; c < p.channels; ++c) {
    const AnalogChannel& a = rec.analogs[c];
    ascale[c] = keep_gen ? src_scale->numbers[c] : a.scale;
    aoffset[c] = a.offset;
    alabels.push_back(a.label), aunits.push_back(a.unit), adesc.push_back(a.description);
  }
  put_numbers(ps, "ANALOG", "USED", T::Int16, {word(p.channels)});
  put_numbers(ps, "ANALOG", "RATE", T::Float, {rec.point_rate * static_cast<double>(p.spf)});
  put_numbers(ps, "ANALOG", "GEN_SCALE", T::Float, {keep_gen ? gen : 1.0});
  put_numbers(ps, "ANALOG", "SCALE", T::Float, ascale, {static_cast<int>(p.channels)});
  std::vector<double> off_words(p.channels);
  for (std::size_t c = 0; c < p.channels; ++c)
    off_words[c] = p.analog_unsigned && aoffset[c] >= 0 && aoffset[c] <= 65535
                       ? word(static_cast<std::size_t>(aoffset[c]))
                       : aoffset[c];
  put_numbers(ps, "ANALOG", "OFFSET", T::Int16, off_words, {static_cast<int>(p.channels)});
  put_strings(ps, "ANALOG", "LABELS", alabels);
  put_strings(ps, "ANALOG", "UNITS", aunits);
  put_strings(ps, "ANALOG", "DESCRIPTIONS", adesc);
}

void trial_and_event_parameters(ParameterSet& ps, const Recording& rec, const Plan& p) {
  // TRIAL fields carry 32-bit frame numbers (the header's 16-bit words cannot).
  auto field = [](long v) {
    return std::vector<double>{word(static_cast<std::size_t>(v & 0xFFFF)),
                               word(static_cast<std::size_t>((v >> 16) & 0xFFFF))};
  };
  put_numbers(ps, "TRIAL", "ACTUAL_START_FIELD", T::Int16, field(p.first), {2});
  put_numbers(ps, "TRIAL", "ACTUAL_END_FIELD", T::Int16, field(std::max(p.last, p.first)), {2});

  if (!rec.events.empty()) {
    std::vector<std::string> el, ec, ed, es;
    std::vector<double> times;
    for (const auto& e : rec.events) {
      el.push_back(e.label), ec.push_back(e.context), ed.push_back(e.description), es.push_back(e.subject);
      const double minutes = std::floor(e.time / 60.0);
      times.push_back(minutes);
      times.push_back(e.time - 60.0 * minutes);
    }
    if (rec.events.size() > 255) throw InputError("C3D output: more than 255 events");
    put_numbers(ps, "EVENT", "USED", T::Int16, {static_cast<double>(rec.events.size())});
    put_numbers(ps, "EVENT", "TIMES", T::Float, times, {2, static_cast<int>(rec.events.size())});
    put_strings(ps, "EVENT", "LABELS", el);
    put_strings(ps, "EVENT", "CONTEXTS", ec);
    put_strings(ps, "EVENT", "DESCRIPTIONS", ed);
    put_strings(ps, "EVENT", "SUBJECTS", es);
  }
}

// The header block: pointers, counts, frame range, rate and the first 18 events.
std::string header_block(const Recording& rec, const Plan& p, std::size_t data_block) {
  std::string out(kBlock, '\0');
  auto* h = reinterpret_cast<unsigned char*>(out.data());
  h[0] = 2;
  h[1] = 0x50;
  store_i16(h + 2, static_cast<std::int16_t>(p.points));
  store_i16(h + 4, static_cast<std::int16_t>(p.channels * p.spf));
  store_i16(h + 6, static_cast<std::int16_t>(std::min<long>(p.first, 65535)));
  store_i16(h + 8, static_cast<std::int16_t>(std::min<long>(p.last, 65535)));
  store_i16(h + 10, 10);
  store_f32(h + 12, to_float(p.is_float ? -p.scale_f : p.scale_f));
  store_i16(h + 16, static_cast<std::int16_t>(data_block));
  store_i16(h + 18, static_cast<std::int16_t>(p.spf));
  store_f32(h + 20, to_float(rec.point_rate));
  const std::size_t header_events = std::min<std::size_t>(rec.events.size(), 18);
  if (header_events > 0) {
    store_i16(h + 298, 12345);
    store_i16(h + 300, static_cast<std::int16_t>(header_events));
    for (std::size_t i = 0; i < header_events; ++i) {
      store_f32(h + 304 + 4 * i, to_float(rec.events[i].time));
      std::string l = rec.events[i].label.substr(0, 4);
      l.resize(4, ' ');
      std::copy(l.begin(), l.end(), h + 396 + 4 * i);
    }
  }
  return out;
}

// The data section appended to `out`: per frame, points (x, y, z, residual word) then analog samples.
void append_data(std::string& out, const Recording& rec, const Plan& p) {
  const std::size_t esize = p.is_float ? 4 : 2;
  const std::size_t frame_bytes = (4 * p.points + p.spf * p.channels) * esize;
  const std::size_t data_at = out.size();
  out.resize(data_at + frame_bytes * static_cast<std::size_t>(p.frames));
  const double kpos = p.is_float ? 1.0 / p.unit : 1.0 / (p.scale_f * p.unit);
  const double kres = 1.0 / (p.scale_f * p.unit);
  auto put = [&](unsigned char*& q, double v) {
    if (p.is_float) {
      store_f32(q, to_float(v));
    } else {
      const double r = std::round(v);
      if (!(r >= -32768 && r <= (p.analog_unsigned ? 65535 : 32767)))
        throw InputError("C3D output: value " + format_number(v) +
                         " does not fit 16-bit integer storage; write float storage or choose a larger scale");
      store_i16(q, static_cast<std::int16_t>(static_cast<long>(r) > 32767 ? static_cast<long>(r) - 65536
                                                                          : static_cast<long>(r)));
    }
    q += esize;
  };
  for (Eigen::Index f = 0; f < p.frames; ++f) {
    auto* q = reinterpret_cast<unsigned char*>(out.data()) + data_at + static_cast<std::size_t>(f) * frame_bytes;
    for (const auto& m : rec.markers) {
      if (!m.visible(f) || m.position.col(f).hasNaN()) {
        put(q, 0), put(q, 0), put(q, 0), put(q, -1);
        continue;
      }
      for (int a = 0; a < 3; ++a) put(q, m.position(a, f) * kpos);
      double res = m.residual.size() == p.frames && std::isfinite(m.residual[f]) ? m.residual[f] * kres : 0.0;
      if (!std::isfinite(res)) res = 0.0;
      const long byte = std::lround(std::clamp(res, 0.0, 255.0));  // NaN-free: res is finite here
      const long cams =
          m.cameras.size() == static_cast<std::size_t>(p.frames) ? (m.cameras[static_cast<std::size_t>(f)] & 0x7F) : 0;
      put(q, static_cast<double>((cams << 8) | byte));
    }
    for (std::size_t s = 0; s < p.spf; ++s) {
      const Eigen::Index j = f * static_cast<Eigen::Index>(p.spf) + static_cast<Eigen::Index>(s);
      for (std::size_t c = 0; c < p.channels; ++c) {
        const AnalogChannel& a = rec.analogs[c];
        put(q, a.scale != 0 ? a.values[j] / a.scale + a.offset : a.offset);
      }
    }
  }
}

}  // namespace

std::string c3d_bytes(const Recording& rec, const C3DWriteOptions& options) {
  if (const std::string m = options.validate(); !m.empty()) throw InputError("C3D output: " + m);
  const Plan p = plan_file(rec, options);
  ParameterSet ps;
  for (const auto& g : rec.parameters.groups)
    if (g.name != "TRC") ps.groups.push_back(g);
  point_parameters(ps, rec, p);
  analog_parameters(ps, rec, p);
  trial_and_event_parameters(ps, rec, p);
  // DATA_START depends on the size of the parameter section it is part of: encode twice.
  std::string params = detail::encode_parameters(ps);
  const std::size_t data_block = 2 + params.size() / kBlock;
  put_numbers(ps, "POINT", "DATA_START", T::Int16, {word(data_block)});
  params = detail::encode_parameters(ps);
  std::string out = header_block(rec, p, data_block) + params;
  append_data(out, rec, p);
  out.resize((out.size() + kBlock - 1) / kBlock * kBlock, '\0');
  return out;
}

void write_c3d(const Recording& rec, const std::string& path, const C3DWriteOptions& options) {
  write_file_atomic(path, c3d_bytes(rec, options), {rec.source});
}

}  // namespace bodytwin::calib
