#include "calib/opensim_loads.hpp"

#include <cmath>

#include "core/error.hpp"

namespace bodytwin::calib {

OpenSimTable ground_reaction_table(const Recording& rec, int every) {
  if (rec.force_plates.empty())
    throw InputError(rec.source + ": no force plates; ground reactions need a C3D with a FORCE_PLATFORM group");
  if (every < 1) throw InputError("ground reactions: take every 1st sample or more, got " + std::to_string(every));
  OpenSimTable t;
  t.name = "ground reactions of " + rec.source;
  t.in_degrees = true;  // OpenSim's external-loads files say so; no column here is an angle
  const size_t plates = rec.force_plates.size();
  auto prefix = [](size_t k) { return k == 0 ? std::string() : std::to_string(k) + "_"; };
  for (size_t k = 0; k < plates; ++k) {
    for (const char* a : {"vx", "vy", "vz"}) t.labels.push_back(prefix(k) + "ground_force_" + a);
    for (const char* a : {"px", "py", "pz"}) t.labels.push_back(prefix(k) + "ground_force_" + a);
  }
  for (size_t k = 0; k < plates; ++k)
    for (const char* a : {"x", "y", "z"}) t.labels.push_back(prefix(k) + "ground_torque_" + a);
  const Eigen::Index n = rec.analog_samples();
  const Eigen::Index rows = n == 0 ? 0 : (n - 1) / every + 1;
  t.values = Eigen::MatrixXd::Zero(rows, static_cast<Eigen::Index>(t.labels.size()));
  const double t0 = rec.time.size() > 0 ? rec.time[0] : 0.0;
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Eigen::Index s = r * every;
    t.time.push_back(t0 + static_cast<double>(s) / rec.analog_rate);
    for (size_t k = 0; k < plates; ++k) {
      const ForcePlate& fp = rec.force_plates[k];
      if (std::isnan(fp.cop(0, s))) continue;  // unloaded: zeros
      const Eigen::Index c = static_cast<Eigen::Index>(6 * k), m = static_cast<Eigen::Index>(6 * plates + 3 * k);
      for (int a = 0; a < 3; ++a) {
        t.values(r, c + a) = fp.force(a, s);
        t.values(r, c + 3 + a) = fp.cop(a, s);
        t.values(r, m + a) = fp.moment(a, s);
      }
    }
  }
  return t;
}

}  // namespace bodytwin::calib
