// The documented inverse-dynamics CSV (identify/inverse_dynamics_fit.hpp):
// named columns per DoF, SI units, checked so the fit never sees NaN, a
// constant angle or a handful of samples.
#include <algorithm>
#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "identify/csv_table.hpp"
#include "identify/inverse_dynamics_fit.hpp"

namespace bodytwin::identify {

MotionTrial read_inverse_dynamics_csv(const std::string& path, const std::string& dof, const MotionColumns& mc) {
  return parse_inverse_dynamics_csv(read_file(path), path, dof, mc);
}

MotionTrial parse_inverse_dynamics_csv(std::string_view text, const std::string& path, const std::string& dof,
                                       const MotionColumns& mc) {
  if (std::abs(mc.angle_sign) != 1 || std::abs(mc.torque_sign) != 1)
    throw InputError(path + ": angle and torque signs must be +1 or -1");
  if (!std::isfinite(mc.angle_offset)) throw InputError(path + ": the angle offset must be a finite number [rad]");
  const detail::CsvTable table = detail::parse_csv_table(text, path);
  const std::string hint = "expected time [s], q_" + dof + " [rad], qdot_" + dof + " [rad/s] and tau_" + dof +
                           " [N*m] for DoF '" + dof + "'";
  const std::array<std::string, 4> names = {"time", "q_" + dof, "qdot_" + dof, "tau_" + dof};
  std::array<int, 4> col{};
  for (int i = 0; i < 4; ++i) col[i] = table.column(names[i], hint.c_str());
  const auto n = static_cast<Eigen::Index>(table.rows.size());
  if (n < mc.min_samples)
    throw InputError(path + ": " + std::to_string(n) + " samples; the fit needs at least " +
                     std::to_string(mc.min_samples) + " rows");
  MotionTrial t;
  t.source = path + " (" + dof + ")";
  t.time.resize(n);
  t.q.resize(n, 1);
  t.qdot.resize(n, 1);
  t.tau.resize(n, 1);
  for (Eigen::Index r = 0; r < n; ++r) {
    const auto row = static_cast<std::size_t>(r);
    t.time[r] = table.number(row, col[0], names[0], true);
    t.q(r, 0) = mc.angle_sign * table.number(row, col[1], names[1], true) - mc.angle_offset;
    t.qdot(r, 0) = mc.angle_sign * table.number(row, col[2], names[2], true);
    t.tau(r, 0) = mc.torque_sign * table.number(row, col[3], names[3], true);
    if (r > 0 && !(t.time[r] > t.time[r - 1]))
      throw InputError(path + ": line " + std::to_string(table.line_numbers[row]) +
                       ": column 'time' does not increase; sort the rows by time");
  }
  const double range = t.q.maxCoeff() - t.q.minCoeff();
  if (!(range >= mc.min_range_rad))
    throw InputError(path + ": column '" + names[1] + "' is constant (range " + std::to_string(range) +
                     " rad); the fit needs a motion over at least " + std::to_string(mc.min_range_rad) + " rad");
  return t;
}

}  // namespace bodytwin::identify
