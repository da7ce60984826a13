// libFuzzer: label-map YAML (calib/mri/label_map.hpp) either parses or throws bodytwin::Error; what parses
// maps only positive labels to known tissues with physical densities, and has unit cut normals and finite
// landmarks.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "calib/mri/label_map.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    const mri::LabelMap m = mri::parse_label_map(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    if (m.labels.empty()) __builtin_trap();
    for (const auto& [label, entry] : m.labels)
      if (label <= 0 || entry.segment.empty() || !(m.density(entry.tissue) > 0)) __builtin_trap();
    for (const auto& [tissue, rho] : m.densities)
      if (!(rho > 0 && rho < 25000)) __builtin_trap();
    for (const auto& c : m.cuts)
      if (!c.point.allFinite() || !(std::abs(c.normal.norm() - 1) < 1e-9)) __builtin_trap();
    for (const auto& [segment, list] : m.landmarks)
      for (const auto& l : list)
        if (!l.scanner.allFinite() || !l.model.allFinite() || (!l.has_model_point && l.marker.empty()))
          __builtin_trap();
    if (mri::LabelIndex(m).size() != static_cast<int>(m.labels.size())) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
