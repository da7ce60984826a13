#include "predict/intervals.hpp"
#include "predict/walking.hpp"

namespace bodytwin::predict {

std::string walking_intervals(const std::vector<double>& counts, std::array<int, 2>& intervals) {
  if (counts.size() != 2 || !is_interval_count(counts[0]) || !is_interval_count(counts[1]))
    return "walking needs 2 whole numbers from 1 to 1000 (single, double support)";
  for (int k = 0; k < 2; ++k) intervals[k] = static_cast<int>(counts[k]);
  return "";
}

}  // namespace bodytwin::predict
