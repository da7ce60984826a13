// libFuzzer: plate-table text (calib/plate_table.hpp) either parses or throws bodytwin::Error; what parses
// has finite times, one plate per six columns, and a centre of pressure only where the plate is loaded.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "calib/plate_table.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    const calib::Recording r =
        calib::parse_plate_table(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    if (r.force_plates.empty() || !r.time.allFinite() || !(r.analog_rate > 0)) __builtin_trap();
    for (const auto& fp : r.force_plates)
      for (Eigen::Index s = 0; s < fp.force.cols(); ++s)
        if (!std::isnan(fp.cop(0, s)) && !(fp.force(2, s) > 10.0)) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
