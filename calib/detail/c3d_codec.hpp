#pragma once
/// \file
/// Internal to the C3D reader and writer (not a public API): processor-specific
/// number encodings and the parameter-section codec.
///
/// Encodings (C3D User Guide, "Processor types"): Intel = little-endian
/// integers and IEEE-754 floats; MIPS/SGI = big-endian integers and IEEE
/// floats; DEC = little-endian integers and VAX F_floating floats, whose
/// 16-bit halves are swapped relative to IEEE and whose value for the same
/// bits is a quarter of the IEEE value (exponent bias 128 with a 0.1f
/// mantissa instead of 127 with 1.f).

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "calib/recording.hpp"

namespace bodytwin::calib::detail {

using Processor = C3DStorage::Processor;

inline std::int16_t load_i16(const unsigned char* p, Processor proc) {
  const unsigned v = proc == Processor::Mips ? (unsigned(p[0]) << 8) | p[1] : (unsigned(p[1]) << 8) | p[0];
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(v));
}

inline std::uint16_t load_u16(const unsigned char* p, Processor proc) {
  return static_cast<std::uint16_t>(load_i16(p, proc));
}

inline float load_f32(const unsigned char* p, Processor proc) {
  std::uint32_t bits;
  if (proc == Processor::Intel) {
    bits = std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
  } else if (proc == Processor::Mips) {
    bits = std::uint32_t(p[3]) | std::uint32_t(p[2]) << 8 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[0]) << 24;
  } else {
    // VAX F_floating: bytes (b1 b0 b3 b2) hold sign|exponent|fraction in IEEE bit order.
    bits = std::uint32_t(p[2]) | std::uint32_t(p[3]) << 8 | std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 24;
    const std::uint32_t exponent = (bits >> 23) & 0xFFu;
    if (exponent == 0) return 0.0f;  // VAX: zero (or a reserved operand); never a denormal
    if (exponent > 2) {
      // A quarter of the IEEE value of the same bits: the exponent field less 2
      // (exact, and the whole cost of a DEC file's decode).
      bits -= 2u << 23;
    } else {
      // 1.f x 2^-128 or 2^-127: an IEEE denormal.
      const double mantissa = 1.0 + static_cast<double>(bits & 0x7FFFFFu) / 8388608.0;
      const double v = std::ldexp(mantissa, static_cast<int>(exponent) - 129);
      return static_cast<float>((bits >> 31) ? -v : v);
    }
  }
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

inline void store_i16(unsigned char* p, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  p[0] = static_cast<unsigned char>(u & 0xFF);
  p[1] = static_cast<unsigned char>(u >> 8);
}

/// `v` as a float, saturated to +-FLT_MAX (a plain cast of a larger double is undefined).
inline float to_float(double v) {
  constexpr double kMax = 3.4028234663852886e38;
  return static_cast<float>(v > kMax ? kMax : v < -kMax ? -kMax : v);
}

inline void store_f32(unsigned char* p, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, 4);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>((bits >> (8 * i)) & 0xFF);
}

/// Parses a parameter section image (starting at its 4-byte header) into
/// groups. Damage after the first entries (offsets pointing outside the
/// section, truncated data) ends the parse with a warning naming the byte
/// offset (`base` = file offset of `data`); nothing is ever read out of bounds.
ParameterSet parse_parameters(const unsigned char* data, std::size_t size, Processor proc, std::size_t base,
                              const std::string& where, std::vector<std::string>& warnings);

/// Encodes `params` as an Intel parameter section (header included), padded to
/// whole 512-byte blocks. Throws InputError if a name or value does not fit C3D limits.
std::string encode_parameters(const ParameterSet& params);

}  // namespace bodytwin::calib::detail
