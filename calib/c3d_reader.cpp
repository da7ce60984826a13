// Reading C3D files: header -> parameter section -> interpretation of the
// POINT, ANALOG, TRIAL and EVENT groups -> streamed decode of the data section.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "calib/c3d.hpp"
#include "calib/detail/byte_source.hpp"
#include "calib/detail/c3d_codec.hpp"
#include "calib/force_plate.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/text.hpp"

namespace bodytwin::calib {
namespace {

using detail::ByteSource;
using detail::load_f32;
using detail::load_i16;
using detail::load_u16;
using detail::Processor;
using detail::to_float;

constexpr std::size_t kBlock = 512;
constexpr std::size_t kChunkBytes = 256u << 10;  // decode buffer: stays in L2 while each marker's frames are decoded

struct Layout {
  std::size_t points = 0, channels = 0, samples_per_frame = 0;
  bool is_float = false, analog_unsigned = false;
  double scale = 0, unit = 1e-3;
  std::uint64_t data_offset = 0, frame_bytes = 0;
  Eigen::Index frames = 0;
};

/// Asks for transparent huge pages on a large, not yet touched output array: on
/// virtual machines first-touch page faults dominate reading a big file
/// (measured 2x faster for 400 MB here). Only a hint; failure is harmless.
void advise_huge_pages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = 2u << 20;
  if (bytes < kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data, (void)bytes;
#endif
}

double first_number(const ParameterSet& ps, const char* g, const char* n, double fallback) {
  const Parameter* p = ps.find(g, n);
  return p && !p->numbers.empty() ? p->numbers[0] : fallback;
}

/// C3D stores counts in signed 16-bit words; counts above 32767 wrap negative.
double as_unsigned16(double v) { return v < 0 && v >= -32768 ? v + 65536 : v; }

/// A count parameter (USED and the like) as a number in [0, 65535], or `fallback`
/// when the parameter is missing, not finite or out of range (never an unchecked cast).
std::size_t count_of(const ParameterSet& ps, const char* g, const char* n, std::size_t fallback) {
  const Parameter* p = ps.find(g, n);
  if (!p || p->numbers.empty()) return fallback;
  const double v = as_unsigned16(p->numbers[0]);
  return v >= 0 && v <= 65535 ? static_cast<std::size_t>(v) : fallback;
}

/// Strings of GROUP:NAME, GROUP:NAME2, GROUP:NAME3, ... (C3D extends label lists past 255 that way),
/// as UTF-8 (the file's are 8-bit).
std::vector<std::string> string_list(const ParameterSet& ps, const std::string& g, const std::string& n) {
  std::vector<std::string> out;
  for (int k = 1; k < 1000; ++k) {
    const Parameter* p = ps.find(g, k == 1 ? n : n + std::to_string(k));
    if (!p) break;
    for (auto& s : p->strings()) out.push_back(textio::to_utf8(s));
  }
  return out;
}

/// 32-bit frame number from a TRIAL:ACTUAL_*_FIELD pair of 16-bit words (low word first).
long field_value(const Parameter* p) {
  if (!p || p->numbers.size() < 2) return -1;
  const double lo = as_unsigned16(p->numbers[0]), hi = as_unsigned16(p->numbers[1]);
  if (!(lo >= 0 && lo <= 65535 && hi >= 0 && hi <= 65535)) return -1;
  return static_cast<long>(lo) + 65536L * static_cast<long>(hi);
}

void read_events(Recording& rec, const unsigned char* h, Processor proc) {
  const ParameterSet& ps = rec.parameters;
  const Parameter* times = ps.find("EVENT", "TIMES");
  const std::size_t used = count_of(ps, "EVENT", "USED", 0);
  if (times && used > 0) {
    const auto labels = string_list(ps, "EVENT", "LABELS");
    const auto contexts = string_list(ps, "EVENT", "CONTEXTS");
    const auto descriptions = string_list(ps, "EVENT", "DESCRIPTIONS");
    const auto subjects = string_list(ps, "EVENT", "SUBJECTS");
    const std::size_t n = std::min(used, times->numbers.size() / 2);
    if (n < used)
      rec.warnings.push_back(rec.source + ": EVENT:USED is " + std::to_string(used) + " but EVENT:TIMES holds " +
                             std::to_string(n) + " events; reading " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) {
      Event e;
      e.time = 60.0 * times->numbers[2 * i] + times->numbers[2 * i + 1];  // (minutes, seconds)
      if (i < labels.size()) e.label = labels[i];
      if (i < contexts.size()) e.context = contexts[i];
      if (i < descriptions.size()) e.description = descriptions[i];
      if (i < subjects.size()) e.subject = subjects[i];
      rec.events.push_back(e);
    }
    return;
  }
  // Header events (words 150..234): older files keep up to 18 labelled times only there.
  const std::size_t count = std::min<std::size_t>(load_u16(h + 300, proc), 18);
  for (std::size_t i = 0; i < count; ++i) {
    Event e;
    e.time = load_f32(h + 304 + 4 * i, proc);
    std::string label(reinterpret_cast<const char*>(h + 396 + 4 * i), 4);
    while (!label.empty() && (label.back() == ' ' || label.back() == '\0')) label.pop_back();
    e.label = textio::to_utf8(label);
    if (std::isfinite(e.time)) rec.events.push_back(e);
  }
}

// Decodes frames [f0, f0 + n) from `buf`. Loops run marker by marker (then
// channel by channel) so that the outputs are written sequentially: a
// frame-by-frame loop would touch 3 x points separate pages per frame.
template <Processor P, bool Float, bool Unsigned>
void decode_frames(const unsigned char* buf, Eigen::Index f0, Eigen::Index n, const Layout& L,
                   const std::vector<float*>& pos, const std::vector<float*>& res,
                   const std::vector<std::uint8_t*>& cam, const std::vector<float*>& analog,
                   const std::vector<double>& offset, const std::vector<double>& scale) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double k = Float ? L.unit : L.scale * L.unit;  // file value -> metres
  const double kres = std::abs(L.scale) * L.unit;
  constexpr std::size_t esize = Float ? 4 : 2;
  const std::size_t stride = L.frame_bytes;
  for (std::size_t m = 0; m < L.points; ++m) {
    const unsigned char* q = buf + m * 4 * esize;
    float* p = pos[m] + 3 * f0;
    float* r = res[m] + f0;
    std::uint8_t* c = cam[m] + f0;
    for (Eigen::Index i = 0; i < n; ++i, q += stride, p += 3) {
      double x, y, z;
      int word;
      bool valid;
      if constexpr (Float) {
        x = load_f32(q, P), y = load_f32(q + 4, P), z = load_f32(q + 8, P);
        const float w = load_f32(q + 12, P);
        valid = w >= 0.0f;  // false for NaN too
        word = valid && w < 32768.0f ? static_cast<int>(w) : 0;
      } else {
        x = load_i16(q, P), y = load_i16(q + 2, P), z = load_i16(q + 4, P);
        word = load_i16(q + 6, P);
        valid = word >= 0;
      }
      if (valid) {
        // to_float: an integer file's POINT:SCALE may be absurd; saturate instead of overflowing.
        p[0] = to_float(x * k), p[1] = to_float(y * k), p[2] = to_float(z * k);
        r[i] = to_float((word & 0xFF) * kres);
        c[i] = static_cast<std::uint8_t>((word >> 8) & 0x7F);
      } else {
        p[0] = p[1] = p[2] = nan;
        r[i] = nan;
        c[i] = 0;
      }
    }
  }
  const std::size_t spf = L.samples_per_frame;
  for (std::size_t ch = 0; ch < L.channels; ++ch) {
    float* out = analog[ch] + static_cast<std::size_t>(f0) * spf;
    const double off = offset[ch], sc = scale[ch];
    for (Eigen::Index i = 0; i < n; ++i) {
      const unsigned char* q = buf + static_cast<std::size_t>(i) * stride + (4 * L.points + ch) * esize;
      for (std::size_t s = 0; s < spf; ++s, q += L.channels * esize) {
        double raw;
        if constexpr (Float)
          raw = load_f32(q, P);
        else if constexpr (Unsigned)
          raw = load_u16(q, P);
        else
          raw = load_i16(q, P);
        *out++ = to_float((raw - off) * sc);
      }
    }
  }
}

template <Processor P>
auto pick_decoder(bool is_float, bool is_unsigned) {
  if (is_float) return &decode_frames<P, true, false>;
  return is_unsigned ? &decode_frames<P, false, true> : &decode_frames<P, false, false>;
}

// What the reader knows of one file while it reads it.
struct Reading {
  ByteSource& src;
  const std::string& where;
  Recording& rec;
  std::uint64_t fsize = 0;
  unsigned char h[kBlock] = {};  // the header block
  Processor proc = Processor::Intel;
  std::size_t data_block = 0;  // header word 9: first block of the data section (1-based)
  bool header_only = false;    // the parameter section has no groups: the header alone describes the data

  void warn(const std::string& w) { rec.warnings.push_back(where + ": " + w); }
};

// The 512-byte header, checked to be a C3D header.
void read_header(Reading& r) {
  r.fsize = r.src.size();
  if (r.fsize < kBlock)
    throw ParseError(
        r.where, "file has " + std::to_string(r.fsize) + " bytes, less than the 512-byte C3D header; not a C3D file");
  r.src.read(0, kBlock, r.h);
  if (r.h[1] != 0x50)
    throw ParseError(r.where, "byte 1 of the header is " + std::to_string(r.h[1]) + ", not 80 (0x50); not a C3D file");
}

// The parameter section: follow the header pointer (byte 0); its byte 3 names the processor.
void read_parameter_section(Reading& r) {
  std::size_t pblock = r.h[0];
  if (pblock == 0 || (pblock - 1) * kBlock + kBlock > r.fsize) {
    if (r.fsize < 2 * kBlock)
      throw ParseError(r.where, "header byte 0 points the parameter section to block " + std::to_string(pblock) +
                                    ", outside the file");
    r.warn("header points the parameter section to block " + std::to_string(pblock) +
           ", outside the file; trying block 2");
    pblock = 2;
  }
  const std::uint64_t poffset = (pblock - 1) * kBlock;
  unsigned char ph[4];
  r.src.read(poffset, 4, ph);
  if (ph[3] >= 84 && ph[3] <= 86)
    r.proc = static_cast<Processor>(ph[3]);
  else
    r.warn("unknown processor type " + std::to_string(ph[3]) + " at byte " + std::to_string(poffset + 3) +
           " (84 Intel, 85 DEC, 86 MIPS expected); assuming Intel");
  r.rec.c3d.processor = r.proc;

  r.data_block = load_u16(r.h + 16, r.proc);
  std::uint64_t pend = r.data_block > pblock ? (r.data_block - 1) * kBlock : r.fsize;
  pend = std::min<std::uint64_t>({pend, r.fsize, poffset + 255 * kBlock * 16});
  std::vector<unsigned char> pbuf(pend - poffset);
  r.src.read(poffset, pbuf.size(), pbuf.data());
  r.rec.parameters = detail::parse_parameters(pbuf.data(), pbuf.size(), r.proc, poffset, r.where, r.rec.warnings);
  if (!r.rec.parameters.groups.empty()) return;
  // Some writers (c3d.org sample 20, PhaseSpace) leave the parameter section
  // without groups. The header's words 2-12 still describe the point and
  // analog data completely; read from those unless they describe nothing.
  const std::size_t points = load_u16(r.h + 2, r.proc), analog = load_u16(r.h + 4, r.proc);
  const long first = load_u16(r.h + 6, r.proc), last = load_u16(r.h + 8, r.proc);
  if ((points == 0 && analog == 0) || last < first || r.data_block == 0)
    throw ParseError(r.where + ": byte " + std::to_string(poffset),
                     "no parameter groups could be read, and the header declares no data (" + std::to_string(points) +
                         " points, " + std::to_string(analog) + " analog values per frame, frames " +
                         std::to_string(first) + ".." + std::to_string(last) + ", data block " +
                         std::to_string(r.data_block) + ")");
  r.header_only = true;
  r.warn("the parameter section (byte " + std::to_string(poffset) +
         ") has no groups; the data are read from the header alone: markers are unnamed (M001, M002, ...), " +
         (analog > 0 ? "analog channels unnamed (A001, ...) in raw counts, " : "") +
         "lengths assumed in mm (the C3D default without POINT:UNITS)");
}

// Points: count, storage (float or scaled integers), length unit and rate.
void point_layout(Reading& r, Layout& L) {
  Recording& rec = r.rec;
  const ParameterSet& ps = rec.parameters;
  const double header_points = load_u16(r.h + 2, r.proc);
  L.points = count_of(ps, "POINT", "USED", static_cast<std::size_t>(header_points));
  if (L.points != header_points)
    r.warn("POINT:USED (" + std::to_string(L.points) + ") differs from the header's point count (" +
           std::to_string(static_cast<long>(header_points)) + "); using POINT:USED");
  const double header_scale = load_f32(r.h + 12, r.proc);
  const double scale = first_number(ps, "POINT", "SCALE", header_scale);
  L.is_float = scale < 0 || (scale == 0 && header_scale < 0);
  L.scale = std::isfinite(scale) ? std::abs(scale) : 0.0;
  if (!L.is_float && L.scale == 0 && L.points > 0)
    r.warn("POINT:SCALE is 0 for integer data; all coordinates read as 0");
  rec.c3d.is_float = L.is_float;
  rec.c3d.point_scale = L.scale;

  const Parameter* units = ps.find("POINT", "UNITS");
  rec.source_units = units && !units->strings().empty() ? textio::to_utf8(units->strings()[0]) : "";
  L.unit = unit_to_metres(rec.source_units);
  if (L.unit == 0) {
    if (!r.header_only)  // else said by the header-only warning
      r.warn("POINT:UNITS is " + (units ? "'" + rec.source_units + "'" : std::string("missing")) +
             "; assuming mm (the C3D default)");
    rec.source_units = "mm";
    L.unit = 1e-3;
  }

  const double header_rate = load_f32(r.h + 20, r.proc);
  rec.point_rate = first_number(ps, "POINT", "RATE", header_rate);
  if (!(rec.point_rate > 0) || !std::isfinite(rec.point_rate)) {
    r.warn("the point rate is " + std::to_string(rec.point_rate) + " Hz; times are given as frame numbers (rate 1 Hz)");
    rec.point_rate = 1.0;
  }
}

// Analog: ANALOG:USED channels, each sampled (ANALOG:RATE / POINT:RATE) times per frame.
void analog_layout(Reading& r, Layout& L) {
  Recording& rec = r.rec;
  const ParameterSet& ps = rec.parameters;
  const std::size_t header_analog = load_u16(r.h + 4, r.proc);
  std::size_t header_spf = load_u16(r.h + 18, r.proc);
  L.channels = count_of(ps, "ANALOG", "USED", 0);
  if (!ps.find("ANALOG", "USED") && header_spf > 0) L.channels = header_analog / header_spf;
  if (L.channels > 0 && header_spf == 0) header_spf = header_analog / L.channels;
  L.samples_per_frame = L.channels > 0 ? header_spf : 0;
  if (L.channels > 0 && L.samples_per_frame * L.channels != header_analog)
    r.warn("header says " + std::to_string(header_analog) + " analog values per frame but ANALOG:USED x samples is " +
           std::to_string(L.samples_per_frame * L.channels) + "; using the latter");
  const double analog_rate_param = first_number(ps, "ANALOG", "RATE", 0);
  rec.analog_rate = rec.point_rate * static_cast<double>(L.samples_per_frame);
  if (L.channels > 0 && analog_rate_param > 0 && std::abs(analog_rate_param - rec.analog_rate) > 1e-3 * rec.analog_rate)
    r.warn("ANALOG:RATE (" + std::to_string(analog_rate_param) + " Hz) is not samples per frame x POINT:RATE (" +
           format_number(rec.analog_rate) + " Hz); using the latter, which the data layout implies");
  const Parameter* fmt = ps.find("ANALOG", "FORMAT");
  L.analog_unsigned = fmt && !fmt->strings().empty() && fmt->strings()[0].rfind("UNSIGNED", 0) == 0;
}

// Frames: TRIAL fields (32-bit) > POINT:LONG_FRAMES / POINT:FRAMES > header words 4-5,
// bounded by what the data section holds.
void frame_range(Reading& r, Layout& L) {
  Recording& rec = r.rec;
  const ParameterSet& ps = rec.parameters;
  const long hfirst = load_u16(r.h + 6, r.proc), hlast = load_u16(r.h + 8, r.proc);
  long first = hfirst, last = hlast;
  const long tstart = field_value(ps.find("TRIAL", "ACTUAL_START_FIELD"));
  const long tend = field_value(ps.find("TRIAL", "ACTUAL_END_FIELD"));
  double declared = hlast >= hfirst ? static_cast<double>(hlast - hfirst + 1) : 0.0;
  if (tstart > 0 && tend >= tstart) {
    first = tstart;
    last = tend;
    declared = static_cast<double>(last - first + 1);
  } else if (const Parameter* lf = ps.find("POINT", "LONG_FRAMES"); lf && !lf->numbers.empty() && lf->numbers[0] > 0) {
    declared = lf->numbers[0];
  } else if (const Parameter* pf = ps.find("POINT", "FRAMES"); pf && !pf->numbers.empty()) {
    const double v = pf->type == Parameter::Type::Int16 ? as_unsigned16(pf->numbers[0]) : pf->numbers[0];
    if (v != declared && !(hlast == 65535 && v > declared))
      r.warn("POINT:FRAMES (" + std::to_string(v) + ") differs from the header's frame range " +
             std::to_string(hfirst) + ".." + std::to_string(hlast) + "; using POINT:FRAMES");
    declared = v;
  }
  rec.first_frame = first;
  if (!(declared >= 0) || !std::isfinite(declared)) declared = 0;

  if (r.data_block == 0) throw ParseError(r.where + ": byte 16", "the header's data-section pointer is 0");
  L.data_offset = (r.data_block - 1) * static_cast<std::uint64_t>(kBlock);
  const std::size_t esize = L.is_float ? 4 : 2;
  L.frame_bytes = (4 * L.points + L.samples_per_frame * L.channels) * esize;
  const std::uint64_t available =
      L.frame_bytes == 0 || L.data_offset >= r.fsize ? 0 : (r.fsize - L.data_offset) / L.frame_bytes;
  if (L.frame_bytes == 0) {
    if (declared > 0)
      r.warn("the file declares " + std::to_string(declared) +
             " frames but no points or analog channels; reading 0 frames");
    declared = 0;
  } else if (declared > 0 && available == 0) {
    throw ParseError(r.where + ": byte 16", "the parameters declare " +
                                                std::to_string(static_cast<std::uint64_t>(std::min(declared, 1e18))) +
                                                " frames but the data section (block " + std::to_string(r.data_block) +
                                                ") holds none: the file is truncated or its data pointer is wrong");
  } else if (declared > static_cast<double>(available)) {
    r.warn("the parameters declare " + std::to_string(static_cast<std::uint64_t>(std::min(declared, 1e18))) +
           " frames but the file holds " + std::to_string(available) + " after the data start (block " +
           std::to_string(r.data_block) + "); the file is truncated, reading " + std::to_string(available));
    declared = static_cast<double>(available);
  }
  L.frames = static_cast<Eigen::Index>(declared);
}

/// `name`, or `name`_2, _3, ... if that is taken; the result is marked taken.
std::string unique_name(const std::string& name, std::set<std::string>& taken) {
  std::string unique = name;
  for (int k = 2; taken.count(unique); ++k) unique = name + "_" + std::to_string(k);
  taken.insert(unique);
  return unique;
}

/// `prefix`001, `prefix`002, ... (`count` names, at least three digits each).
std::vector<std::string> numbered_names(const std::string& prefix, std::size_t count) {
  std::vector<std::string> names(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::string n = std::to_string(i + 1);
    names[i] = prefix + std::string(n.size() < 3 ? 3 - n.size() : 0, '0') + n;
  }
  return names;
}

/// "a, b, c" of the first 10 of `names`, then "...".
std::string first_names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 10; ++i) s += (i ? ", " : "") + names[i];
  return names.size() > 10 ? s + ", ..." : s;
}

// The name of every point: its POINT:LABELS entry, or POINT<n> (n = its
// number from 1) for a point whose label is missing or blank, since a blank
// name could not be written to TRC or CSV, nor read back from them. A label
// that an earlier point already has gets a suffix (RKNE_2), as BTK's Gait.c3d
// needs: its points 23 to 30 repeat six labels of points 12 to 20 (RKNE at 12
// and 23). Each point gets a name no other has, so a lookup by name never
// picks one of two silently, and the warning says which point was renamed.
std::vector<std::string> point_names(Reading& r, std::size_t points) {
  if (r.header_only) return numbered_names("M", points);
  auto labels = string_list(r.rec.parameters, "POINT", "LABELS");
  if (labels.size() < points && points > 0)
    r.warn("POINT:LABELS names " + std::to_string(labels.size()) + " of " + std::to_string(points) +
           " points; the others are called POINT<n>");
  const std::size_t labelled = std::min(labels.size(), points);
  labels.resize(points);
  std::set<std::string> taken;  // labels first, so that no renamed point takes a later point's label
  for (const auto& l : labels)
    if (!textio::trim(l).empty()) taken.insert(l);
  std::set<std::string> seen;
  std::vector<std::string> blank, renamed;  // for the warnings
  for (std::size_t i = 0; i < points; ++i) {
    std::string& l = labels[i];
    if (textio::trim(l).empty()) {
      l = unique_name("POINT" + std::to_string(i + 1), taken);
      if (i < labelled) blank.push_back(l);
    } else if (!seen.insert(l).second) {
      const std::string again = unique_name(l, taken);
      renamed.push_back("point " + std::to_string(i + 1) + " '" + l + "' is called " + again);
      l = again;
    }
  }
  if (!blank.empty())
    r.warn("POINT:LABELS has " + std::to_string(blank.size()) +
           " blank label(s); those points are called POINT<n> by their number (" + first_names(blank) + ")");
  if (!renamed.empty())
    r.warn("POINT:LABELS has " + std::to_string(renamed.size()) +
           " label(s) of an earlier point; each is renamed with a suffix (" + first_names(renamed) + ")");
  return labels;
}

// Markers and analog channels sized to the frames (bounded by the file:
// frames * frame_bytes <= file size), with their names, units and scales;
// `offset` and `factor` receive each channel's raw-count conversion.
void allocate_outputs(Reading& r, const Layout& L, std::vector<double>& offset, std::vector<double>& factor) {
  Recording& rec = r.rec;
  const ParameterSet& ps = rec.parameters;
  const auto descriptions = string_list(ps, "POINT", "DESCRIPTIONS");
  rec.allocate_markers(point_names(r, L.points), L.frames, true, false);  // decode writes every value
  for (std::size_t i = 0; i < L.points && i < descriptions.size(); ++i) rec.markers[i].description = descriptions[i];

  auto alabels = string_list(ps, "ANALOG", "LABELS");
  const auto adesc = string_list(ps, "ANALOG", "DESCRIPTIONS");
  const auto aunits = string_list(ps, "ANALOG", "UNITS");
  const Parameter* ascale = ps.find("ANALOG", "SCALE");
  const Parameter* aoffset = ps.find("ANALOG", "OFFSET");
  const double gen_scale = first_number(ps, "ANALOG", "GEN_SCALE", 1.0);
  if (r.header_only) alabels = numbered_names("A", L.channels);
  if (L.channels > 0 && !r.header_only &&
      (!ascale || ascale->numbers.size() < L.channels || !aoffset || aoffset->numbers.size() < L.channels))
    r.warn("ANALOG:SCALE or ANALOG:OFFSET has fewer than " + std::to_string(L.channels) +
           " values; missing scales are 1 and missing offsets 0");
  offset.assign(L.channels, 0.0);
  factor.assign(L.channels, 1.0);
  rec.analogs.resize(L.channels);
  const Eigen::Index nsamples = L.frames * static_cast<Eigen::Index>(L.samples_per_frame);
  for (std::size_t c = 0; c < L.channels; ++c) {
    AnalogChannel& a = rec.analogs[c];
    a.label = c < alabels.size() ? alabels[c] : "ANALOG" + std::to_string(c + 1);
    if (c < adesc.size()) a.description = adesc[c];
    if (c < aunits.size()) a.unit = aunits[c];
    a.offset = aoffset ? aoffset->number(c, 0.0) : 0.0;
    if (L.analog_unsigned) a.offset = as_unsigned16(a.offset);
    if (!std::isfinite(a.offset)) a.offset = 0.0;
    a.scale = (ascale ? ascale->number(c, 1.0) : 1.0) * gen_scale;
    offset[c] = a.offset;
    factor[c] = a.scale;
    a.values.resize(nsamples);
    advise_huge_pages(a.values.data(), static_cast<std::size_t>(nsamples) * sizeof(float));
  }
}

// The data section, streamed in chunks that stay in cache.
void decode_data(Reading& r, const Layout& L, const std::vector<double>& offset, const std::vector<double>& factor) {
  Recording& rec = r.rec;
  const Processor proc = r.proc;
  std::vector<float*> pos, res, analog;
  std::vector<std::uint8_t*> cam;
  for (auto& m : rec.markers) {
    advise_huge_pages(m.position.data(), static_cast<std::size_t>(m.position.size()) * sizeof(float));
    advise_huge_pages(m.residual.data(), static_cast<std::size_t>(m.residual.size()) * sizeof(float));
    m.cameras.resize(static_cast<std::size_t>(L.frames));
    pos.push_back(m.position.data());
    res.push_back(m.residual.data());
    cam.push_back(m.cameras.data());
  }
  for (auto& a : rec.analogs) analog.push_back(a.values.data());

  auto decode = proc == Processor::Intel ? pick_decoder<Processor::Intel>(L.is_float, L.analog_unsigned)
                : proc == Processor::Dec ? pick_decoder<Processor::Dec>(L.is_float, L.analog_unsigned)
                                         : pick_decoder<Processor::Mips>(L.is_float, L.analog_unsigned);
  const Eigen::Index chunk =
      std::max<Eigen::Index>(1, static_cast<Eigen::Index>(kChunkBytes / std::max<std::uint64_t>(L.frame_bytes, 1)));
  std::vector<unsigned char> buf(L.frames > 0 ? static_cast<std::size_t>(std::min(chunk, L.frames) * L.frame_bytes)
                                              : 0);
  for (Eigen::Index f0 = 0; f0 < L.frames; f0 += chunk) {
    const Eigen::Index n = std::min(chunk, L.frames - f0);
    r.src.read(L.data_offset + static_cast<std::uint64_t>(f0) * L.frame_bytes,
               static_cast<std::size_t>(n * L.frame_bytes), buf.data());
    decode(buf.data(), f0, n, L, pos, res, cam, analog, offset, factor);
  }
}

Recording read_source(ByteSource& src, const std::string& where, const C3DReadOptions& options) {
  if (const std::string msg = options.validate(); !msg.empty()) throw InputError("C3D read options: " + msg);
  Recording rec;
  rec.source = where;
  rec.format = "c3d";
  Reading r{src, where, rec};
  read_header(r);
  read_parameter_section(r);
  Layout L;
  point_layout(r, L);
  analog_layout(r, L);
  frame_range(r, L);
  std::vector<double> offset, factor;
  allocate_outputs(r, L, offset, factor);
  decode_data(r, L, offset, factor);
  read_events(rec, r.h, r.proc);
  compute_force_plates(rec, options.plates, L.unit);
  return rec;
}

}  // namespace

std::string ForcePlateOptions::validate() const {
  if (!(cop_threshold >= 0) || !std::isfinite(cop_threshold)) return "cop_threshold must be a finite force >= 0 N";
  return "";
}

std::string C3DReadOptions::validate() const { return plates.validate(); }

Recording read_c3d(const std::string& path, const C3DReadOptions& options) {
  detail::FileSource src(path);
  return read_source(src, path, options);
}

Recording read_c3d_memory(const void* data, std::size_t size, const std::string& name, const C3DReadOptions& options) {
  detail::MemorySource src(data, size);
  return read_source(src, name, options);
}

}  // namespace bodytwin::calib
