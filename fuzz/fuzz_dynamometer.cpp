// libFuzzer: dynamometer CSV text (identify/dynamometer_session.hpp) either reads or throws bodytwin::Error;
// what reads is a finite, uniformly sampled session that the repetition finder takes or refuses with an Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.hpp"
#include "identify/dynamometer_session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    identify::DynamometerChannels ch;
    ch.resample_hz = 0;  // every sample, so the sizes below are those of the file
    const identify::DynamometerSession s =
        identify::parse_dynamometer_csv(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv", ch, 8);
    const auto n = s.q.size();
    if (n < 8 || s.time.size() != n || s.qdot.size() != n || s.tau.size() != n || !(s.rate_hz > 0) ||
        !s.q.allFinite() || !s.tau.allFinite() || !s.qdot.allFinite())
      __builtin_trap();
    for (const auto& r : identify::segment_repetitions(s))
      if (r.begin < 0 || r.end > n || r.begin >= r.end) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
