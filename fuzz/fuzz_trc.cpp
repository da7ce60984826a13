// libFuzzer: TRC text either parses or throws bodytwin::Error; what parses writes back and re-reads.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "calib/trc.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    const calib::Recording r =
        calib::read_trc_text(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.trc");
    const calib::Recording again = calib::read_trc_text(calib::trc_text(r, "fuzz.trc"), "rewritten.trc");
    if (again.markers.size() != r.markers.size() || again.frames() != r.frames()) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
