// The lifting task's options (predict/lifting.hpp): one check for the library,
// `bodytwin optimize-exo` and the pipeline's exoskeleton step, each naming the
// option as its user typed it.
#include <cmath>

#include "core/format.hpp"
#include "predict/intervals.hpp"
#include "predict/lifting.hpp"

namespace bodytwin::predict {

namespace {

std::string number(double v) { return format_significant(v, 6); }

const char* const kIntervalsHint = "give 3 whole numbers from 1 to 1000 (bend, pause, lift), e.g. 15,12,15";

}  // namespace

std::string LiftingOptions::validate(const std::map<std::string, std::string>& names) const {
  auto name = [&](const std::string& field) {
    const auto it = names.find(field);
    return it == names.end() ? field : it->second;
  };
  // 100 kg: beyond what a person lifts (NIOSH's recommended limit is 23 kg); a typo, not a study.
  if (!(box_mass >= 0 && box_mass <= 100))
    return name("box_mass") + ": " + number(box_mass) + " kg is outside [0, 100]; give the box's mass in kg";
  if (!(box_size > 0 && box_size < 2))
    return name("box_size") + ": " + number(box_size) + " m is outside (0, 2); give the box's edge in m";
  for (int k = 0; k < 3; ++k) {
    if (intervals[k] < 1 || intervals[k] > kMaxStageIntervals)
      return name("intervals") + ": " + std::to_string(intervals[k]) + " is out of range; " + kIntervalsHint;
    if (!(durations[k] > 0 && std::isfinite(durations[k])))
      return name("durations") + ": " + number(durations[k]) + " s; give 3 stage durations > 0 s";
  }
  return "";
}

std::string lifting_intervals(const std::vector<double>& counts, std::array<int, 3>& intervals) {
  if (counts.size() != 3) return "got " + std::to_string(counts.size()) + " numbers; " + kIntervalsHint;
  for (size_t k = 0; k < 3; ++k) {
    const double c = counts[k];
    if (!std::isfinite(c)) return "entry " + std::to_string(k + 1) + " is not a number; " + kIntervalsHint;
    if (!is_interval_count(c)) return "entry " + std::to_string(k + 1) + " is " + number(c) + "; " + kIntervalsHint;
  }
  for (int k = 0; k < 3; ++k) intervals[k] = static_cast<int>(counts[k]);
  return "";
}

}  // namespace bodytwin::predict
