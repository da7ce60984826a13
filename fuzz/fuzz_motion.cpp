// libFuzzer: motion CSV text either parses or throws bodytwin::Error, as both readers take it: the SI motion
// table of `bodytwin ik` / `id` (calib/motion_table.hpp; what parses writes back and re-reads to the same
// table) and the inverse-dynamics CSV of `identify-muscles --inverse-dynamics` (identify/inverse_dynamics_fit.hpp;
// what parses is finite with increasing time).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "calib/motion_table.hpp"
#include "core/error.hpp"
#include "identify/inverse_dynamics_fit.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const calib::OpenSimTable t = calib::parse_motion_csv(text, "fuzz.csv");
    if (t.values.rows() != static_cast<Eigen::Index>(t.time.size()) ||
        t.values.cols() != static_cast<Eigen::Index>(t.labels.size()))
      __builtin_trap();
    for (double x : t.time)
      if (!std::isfinite(x)) __builtin_trap();
    const calib::OpenSimTable again = calib::parse_motion_csv(calib::motion_csv_text(t), "rewritten.csv");
    if (again.labels != t.labels || again.time != t.time || again.values.rows() != t.values.rows()) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  try {
    identify::MotionColumns mc;
    mc.min_samples = 3;
    const identify::MotionTrial m = identify::parse_inverse_dynamics_csv(text, "fuzz.csv", "knee", mc);
    const auto n = m.time.size();
    if (n < 3 || m.q.rows() != n || m.qdot.rows() != n || m.tau.rows() != n || !m.time.allFinite() ||
        !m.q.allFinite() || !m.qdot.allFinite() || !m.tau.allFinite())
      __builtin_trap();
    for (Eigen::Index r = 1; r < n; ++r)
      if (!(m.time[r] > m.time[r - 1])) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
