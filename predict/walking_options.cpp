#include <cmath>

#include "predict/walking.hpp"

namespace bodytwin::predict {

std::string walking_intervals(const std::vector<double>& counts, std::array<int, 2>& intervals) {
  // At most 1000 per support phase, as per lifting phase
  // (lifting_options.cpp): the count sizes every array of the transcription,
  // and an NLP beyond it is one no one waits for (a typo such as 1e12 would
  // otherwise allocate it).
  const auto whole = [](double n) { return n >= 1 && n <= 1000 && n == std::floor(n); };
  if (counts.size() != 2 || !whole(counts[0]) || !whole(counts[1]))
    return "walking needs 2 whole numbers from 1 to 1000 (single, double support)";
  for (int k = 0; k < 2; ++k) intervals[k] = static_cast<int>(counts[k]);
  return "";
}

}  // namespace bodytwin::predict
