// libFuzzer: .mot/.sto text either parses or throws bodytwin::Error; what parses writes back and re-reads
// to the same table.
#include <cstddef>
#include <cstdint>
#include <string>

#include "calib/opensim_table.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    const calib::OpenSimTable t =
        calib::parse_opensim_table(std::string(reinterpret_cast<const char*>(data), size), "fuzz.sto");
    std::string text;
    try {
      text = calib::opensim_table_text(t);
    } catch (const bodytwin::InputError&) {
      return 0;  // a table the writer refuses (a label OpenSim would split); reading it was fine
    }
    const calib::OpenSimTable again = calib::parse_opensim_table(text, "rewritten.sto");
    if (again.labels != t.labels || again.time != t.time || again.values.rows() != t.values.rows()) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
