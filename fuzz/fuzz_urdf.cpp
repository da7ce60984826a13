// libFuzzer: URDF text (model/urdf.hpp) either imports or throws bodytwin::Error (loops, two-parent links,
// non-finite or negative masses and nesting beyond the limit among the refusals); what imports has finite
// inertias, writes back and re-imports with the same DoFs and markers.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "model/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    std::vector<std::string> warnings;
    const Model m = parse_urdf(std::string(reinterpret_cast<const char*>(data), size), "fuzz.urdf", {}, &warnings);
    for (const auto& I : m.I)
      if (!std::isfinite(I.m) || !(I.m >= 0)) __builtin_trap();
    const Model again = parse_urdf(to_urdf(m), "rewritten.urdf");
    if (again.nv() != m.nv() || again.dof_name != m.dof_name || again.markers.size() != m.markers.size())
      __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
