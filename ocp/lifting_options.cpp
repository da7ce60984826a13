// The lifting task's options (ocp/lifting.hpp): one check for the library,
// `bodytwin optimize-exo` and the pipeline's exoskeleton step, each naming the
// option as its user typed it.
#include <cmath>
#include <cstdio>
#include <tuple>

#include "ocp/lifting.hpp"

namespace bodytwin::ocp {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Interval counts beyond this make an NLP no one waits for (the study's grid is 15/12/15).
constexpr int kMaxIntervals = 1000;
const char* const kIntervalsHint = "give 3 whole numbers from 1 to 1000 (bend, pause, lift), e.g. 15,12,15";

}  // namespace

const char* to_string(Attachment a) { return a == Attachment::Rigid ? "rigid" : "compliant"; }

bool parse_attachment(const std::string& name, Attachment& out) {
  for (Attachment a : {Attachment::Rigid, Attachment::Compliant})
    if (name == to_string(a)) {
      out = a;
      return true;
    }
  return false;
}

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
    if (intervals[k] < 1 || intervals[k] > kMaxIntervals)
      return name("intervals") + ": " + std::to_string(intervals[k]) + " is out of range; " + kIntervalsHint;
    if (!(durations[k] > 0 && std::isfinite(durations[k])))
      return name("durations") + ": " + number(durations[k]) + " s; give 3 stage durations > 0 s";
  }
  if (!exo) return "";
  if (!(exo_mass >= 0 && std::isfinite(exo_mass)))
    return name("exo_mass") + ": " + number(exo_mass) + " kg; give the device frame's mass, >= 0 kg";
  for (const auto& [field, v] : {std::pair<const char*, const DesignValue*>{"stiffness", &stiffness},
                                 std::pair<const char*, const DesignValue*>{"rest_angle", &rest_angle}})
    if (v->optimise && !(v->lower <= v->value && v->value <= v->upper))
      return name(field) + ": the guess " + number(v->value) + " is outside the bounds [" + number(v->lower) + ", " +
             number(v->upper) + "]; give lower <= guess <= upper";
  if (!((stiffness.optimise ? stiffness.lower : stiffness.value) >= 0))
    return name("stiffness") + ": the spring stiffness must be >= 0 N·m/rad (its lower bound too, if optimised)";
  if (attachment == Attachment::Rigid) return "";
  if (!(exo_mass > 0)) return name("exo_mass") + ": a compliant attachment needs a device frame with mass > 0 kg";
  // Upper limits: far stiffer than any strap (a typo, not a study); beyond them the attachment is rigid.
  for (const auto& [field, value, hi, unit] :
       {std::tuple<const char*, double, double, const char*>{"cuff_stiffness", cuff_stiffness, 1e6, "N/m"},
        std::tuple<const char*, double, double, const char*>{"cuff_rotational_stiffness", cuff_rotational_stiffness,
                                                             1e5, "N·m/rad"}})
    if (!(value > 0 && value <= hi))
      return name(field) + ": " + number(value) + " " + unit + " is outside (0, " + number(hi) +
             "]; give the strap's stiffness (> 0) in " + unit;
  return "";
}

std::string lifting_intervals(const std::vector<double>& counts, std::array<int, 3>& intervals) {
  if (counts.size() != 3) return "got " + std::to_string(counts.size()) + " numbers; " + kIntervalsHint;
  for (size_t k = 0; k < 3; ++k) {
    const double c = counts[k];
    if (!std::isfinite(c)) return "entry " + std::to_string(k + 1) + " is not a number; " + kIntervalsHint;
    if (!(c >= 1 && c <= kMaxIntervals) || c != std::floor(c))
      return "entry " + std::to_string(k + 1) + " is " + number(c) + "; " + kIntervalsHint;
  }
  for (int k = 0; k < 3; ++k) intervals[k] = static_cast<int>(counts[k]);
  return "";
}

}  // namespace bodytwin::ocp
