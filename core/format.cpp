#include "core/format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace bodytwin {

std::string format_number(double v) {
  if (std::isnan(v)) return "NaN";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string format_significant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string format_fixed(double v, int decimals) {
  char buf[352];  // %.2f of DBL_MAX has 309 digits before the point
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string frame_text(long index) {
  return "frame " + std::to_string(index) + " (0-based; " + std::to_string(index + 1) + " in Nexus)";
}

}  // namespace bodytwin
