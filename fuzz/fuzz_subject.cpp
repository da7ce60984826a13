// libFuzzer: subject-file YAML (calib/subject.hpp) either parses or throws bodytwin::Error; what parses has the
// mass, stature and frame ranges the parser promises, and every trial names a file. Relative paths resolve
// against data/sample_subject, so a marker set given by path reads the shipped one.
#include <cstddef>
#include <cstdint>
#include <string>

#include "calib/subject.hpp"
#include "core/error.hpp"

namespace {
bool valid(const bodytwin::calib::FrameRange& r) { return r.first >= 0 && (r.last == -1 || r.last >= r.first); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    const calib::SubjectDescription s =
        calib::parse_subject(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", FUZZ_SUBJECT_DIR);
    if (!(s.mass_kg >= 1 && s.mass_kg <= 500) || !(s.stature_m >= 0.3 && s.stature_m <= 2.8) || s.id.empty() ||
        s.static_trial.file.empty() || !valid(s.static_trial.frames))
      __builtin_trap();
    for (const auto& f : s.functional_trials)
      if (f.file.empty() || f.parent_markers.empty() || f.child_markers.empty() || !valid(f.frames)) __builtin_trap();
    const std::size_t files = 2 + s.functional_trials.size() + (s.mri ? 2 : 0) + s.dynamometer.size();
    if (s.input_files().size() != files) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
