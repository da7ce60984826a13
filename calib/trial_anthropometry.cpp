#include "calib/trial_anthropometry.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"

namespace bodytwin::calib {

namespace {

/// The template's mean height of `names` above its soles, as a fraction of its stature.
double template_head_fraction(const std::vector<std::string>& names) {
  const FullBodyDimensions dims = generic_dimensions();
  const Model m = build_fullbody_model(dims);
  Data d(m);
  forward_kinematics(m, d, Eigen::VectorXd::Zero(m.nv()));
  const auto height = [&](const std::string& name) {
    const int i = m.marker_index(name);
    return i < 0 ? NAN : point_position(d, m.markers[i].body, m.markers[i].position).z();
  };
  const double sole = std::min(height("LHEEL_CONTACT"), height("RHEEL_CONTACT"));
  double sum = 0;
  int n = 0;
  for (const auto& name : names)
    if (const double z = height(name); std::isfinite(z)) sum += z, ++n;
  if (n == 0) throw InputError("stature: the template has none of the head markers given");
  return (sum / n - sole) / dims.stature;
}

}  // namespace

double stature_from_head_markers(const Recording& trial, Eigen::Index frame, double floor_z,
                                 const std::vector<std::string>& names) {
  if (frame < 0 || frame >= trial.frames())
    throw InputError(trial.source + ": " + frame_text(frame) + " is outside the trial (" +
                     std::to_string(trial.frames()) + " frames)");
  double sum = 0;
  int n = 0;
  for (const auto& name : names)
    if (const int i = trial.find_marker(name); i >= 0 && trial.markers[i].visible(frame))
      sum += trial.markers[i].at(frame).z(), ++n;
  if (n == 0)
    throw InputError(trial.source + ": no head marker visible in " + frame_text(frame) + "; give the stature instead");
  return (sum / n - floor_z) / template_head_fraction(names);
}

double mass_from_plates(const Recording& plates, double from, double to, double g) {
  const double t0 = plates.time.size() > 0 ? plates.time[0] : 0.0;
  double sum = 0;
  long n = 0;
  const Eigen::Index samples = plates.force_plates.empty() ? 0 : plates.force_plates.front().force.cols();
  for (Eigen::Index s = 0; s < samples; ++s) {
    const double t = t0 + static_cast<double>(s) / plates.analog_rate;
    if (t < from - 1e-9 || t > to + 1e-9) continue;
    for (const auto& fp : plates.force_plates) sum += fp.normal_force(s);
    ++n;
  }
  if (n == 0)
    throw InputError(plates.source + ": no plate sample between " + format_significant(from, 4) + " and " +
                     format_significant(to, 4) + " s; give the quiet-standing span on the plates' clock");
  const double mass = sum / static_cast<double>(n) / g;
  if (!(mass >= 1 && mass <= 500))
    throw InputError(plates.source + ": the plates carry " + format_significant(sum / n, 4) +
                     " N while standing, not a body weight; check the span and the plates' signs");
  return mass;
}

}  // namespace bodytwin::calib
