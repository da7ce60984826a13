// libFuzzer: any byte string given to the C3D reader either reads (possibly
// with warnings) or throws bodytwin::Error; never crashes, never allocates
// beyond the limit scripts/fuzz sets. What reads must also write and re-read.
#include <cstddef>
#include <cstdint>

#include "calib/c3d.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    const calib::Recording r = calib::read_c3d_memory(data, size, "fuzz.c3d");
    const std::string bytes = calib::c3d_bytes(r);
    const calib::Recording again = calib::read_c3d_memory(bytes.data(), bytes.size(), "rewritten.c3d");
    if (again.markers.size() != r.markers.size() || again.frames() != r.frames()) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
