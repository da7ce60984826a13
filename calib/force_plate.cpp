#include "calib/force_plate.hpp"

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <limits>

namespace bodytwin::calib {
namespace {

std::string squeeze_lower(const std::string& s) {
  std::string u;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c))) u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return u;
}

double force_unit_to_newtons(const std::string& unit) {
  const std::string u = squeeze_lower(unit);
  if (u == "n") return 1.0;
  if (u == "kn") return 1e3;
  return 0.0;
}

/// An integer-valued parameter entry, or `fallback` if it is not a finite value in [-1e6, 1e6].
int as_int(double v, int fallback) { return std::isfinite(v) && std::abs(v) <= 1e6 ? static_cast<int>(v) : fallback; }

}  // namespace

double moment_unit_to_newton_metres(const std::string& unit) {
  const std::string u = squeeze_lower(unit);
  if (u == "nmm") return 1e-3;
  if (u == "nm") return 1.0;
  if (u == "ncm") return 1e-2;
  if (u == "knm") return 1e3;
  return 0.0;
}

void compute_force_plates(Recording& rec, const ForcePlateOptions& options, double length_unit) {
  const ParameterSet& ps = rec.parameters;
  const Parameter* used_p = ps.find("FORCE_PLATFORM", "USED");
  if (!used_p || used_p->numbers.empty() || used_p->numbers[0] <= 0) return;
  const auto used = static_cast<std::size_t>(as_int(std::min(used_p->numbers[0], 64.0), 0));
  const Parameter* type_p = ps.find("FORCE_PLATFORM", "TYPE");
  const Parameter* corners_p = ps.find("FORCE_PLATFORM", "CORNERS");
  const Parameter* origin_p = ps.find("FORCE_PLATFORM", "ORIGIN");
  const Parameter* channel_p = ps.find("FORCE_PLATFORM", "CHANNEL");
  const Parameter* cal_p = ps.find("FORCE_PLATFORM", "CAL_MATRIX");
  auto warn = [&](std::size_t i, const std::string& w) {
    rec.warnings.push_back(rec.source + ": force plate " + std::to_string(i + 1) + ": " + w + "; plate skipped");
  };
  if (!type_p || !corners_p || !origin_p || !channel_p) {
    rec.warnings.push_back(rec.source + ": FORCE_PLATFORM lacks TYPE, CORNERS, ORIGIN or CHANNEL; no plates computed");
    return;
  }
  const std::size_t rows = channel_p->dims.empty() ? 1 : static_cast<std::size_t>(channel_p->dims[0]);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index n = rec.analog_samples();

  for (std::size_t i = 0; i < used && i < 64; ++i) {
    ForcePlate fp;
    fp.type = as_int(type_p->number(i, 0), 0);
    const std::size_t nch = fp.type == 3 ? 8 : 6;
    if (fp.type < 1 || fp.type > 4) {
      warn(i, "type " + std::to_string(fp.type) + " is not 1-4");
      continue;
    }
    if (rows < nch || channel_p->numbers.size() < (i + 1) * rows) {
      warn(i, "FORCE_PLATFORM:CHANNEL has no " + std::to_string(nch) + " channels for it");
      continue;
    }
    bool ok = true;
    for (std::size_t k = 0; k < nch; ++k) {
      const int c = as_int(channel_p->numbers[i * rows + k], 0) - 1;  // 1-based in the file
      if (c < 0 || c >= static_cast<int>(rec.analogs.size())) ok = false;
      fp.channels.push_back(c);
    }
    if (!ok) {
      warn(i, "FORCE_PLATFORM:CHANNEL names an analog channel outside 1.." + std::to_string(rec.analogs.size()));
      continue;
    }
    if (corners_p->numbers.size() < 12 * (i + 1) || origin_p->numbers.size() < 3 * (i + 1)) {
      warn(i, "FORCE_PLATFORM:CORNERS or ORIGIN is too short");
      continue;
    }
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) fp.corners(r, c) = corners_p->numbers[12 * i + 3 * c + r] * length_unit;
    for (int r = 0; r < 3; ++r) fp.origin[r] = origin_p->numbers[3 * i + r] * length_unit;
    if (fp.origin.z() > 0) {
      // Vicon writes ORIGIN.z > 0 (c3d.org sample02 readme): by the C3D definition that puts the
      // transducer above the surface, which no plate has. Use the physical (negative) sign.
      rec.warnings.push_back(rec.source + ": force plate " + std::to_string(i + 1) + ": FORCE_PLATFORM:ORIGIN z is " +
                             std::to_string(fp.origin.z() / length_unit) +
                             " (> 0, the Vicon convention); using its negative, transducer below the surface");
      fp.origin.z() = -fp.origin.z();
    }
    if (fp.type == 4) {
      if (!cal_p || cal_p->numbers.size() < 36 * (i + 1)) {
        warn(i, "type 4 needs FORCE_PLATFORM:CAL_MATRIX (6 x 6 per plate)");
        continue;
      }
      fp.cal_matrix = Eigen::Map<const Eigen::Matrix<double, 6, 6>>(cal_p->numbers.data() + 36 * i);
    }

    // Plate axes in the lab from the corners.
    const Eigen::Matrix<double, 3, 4>& c = fp.corners;
    Eigen::Vector3d ex = (c.col(0) + c.col(3)) - (c.col(1) + c.col(2));
    Eigen::Vector3d ey = (c.col(0) + c.col(1)) - (c.col(2) + c.col(3));
    if (ex.norm() <= 0 || ey.norm() <= 0 || ex.cross(ey).norm() <= 1e-9 * ex.norm() * ey.norm()) {
      warn(i, "FORCE_PLATFORM:CORNERS are degenerate (all corners on a line)");
      continue;
    }
    ex.normalize();
    const Eigen::Vector3d ez = ex.cross(ey).normalized();
    ey = ez.cross(ex);
    Eigen::Matrix3d R;
    R << ex, ey, ez;
    const Eigen::Vector3d centre = c.rowwise().mean();
    // Type 3: ORIGIN.x/y are the sensor offsets a, b, not a shift of the transducer origin.
    const Eigen::Vector3d shift = fp.type == 3 ? Eigen::Vector3d(0, 0, fp.origin.z()) : fp.origin;
    const Eigen::Vector3d transducer = centre - R * shift;
    const double oz = fp.origin.z();

    // Unit factors of the channels (forces to N, moments to N·m, type-1 COP to m).
    auto unit_of = [&](std::size_t k) { return rec.analogs[static_cast<std::size_t>(fp.channels[k])].unit; };
    auto kforce = [&](std::size_t k) {
      const double f = force_unit_to_newtons(unit_of(k));
      return f > 0 ? f : 1.0;
    };
    auto kmoment = [&](std::size_t k) {
      const double f = moment_unit_to_newton_metres(unit_of(k));
      return f > 0 ? f : 1e-3;  // C3D moments are N·mm unless stated otherwise
    };
    auto klength = [&](std::size_t k) {
      const double f = unit_to_metres(unit_of(k));
      return f > 0 ? f : length_unit;
    };
    std::vector<double> k(nch, 1.0);
    if (fp.type == 1) k = {kforce(0), kforce(1), kforce(2), klength(3), klength(4), kmoment(5)};
    if (fp.type == 2) k = {kforce(0), kforce(1), kforce(2), kmoment(3), kmoment(4), kmoment(5)};
    if (fp.type == 3)
      for (std::size_t j = 0; j < 8; ++j) k[j] = kforce(j);
    auto ch = [&](std::size_t j, Eigen::Index s) {
      return rec.analogs[static_cast<std::size_t>(fp.channels[j])].values[s] * k[j];
    };

    fp.force.resize(3, n);
    fp.moment.resize(3, n);
    fp.cop.resize(3, n);
    for (Eigen::Index s = 0; s < n; ++s) {
      Eigen::Vector3d F, M;
      double px = 0, py = 0, tz = 0;
      bool direct_cop = false;
      if (fp.type == 1) {
        F << ch(0, s), ch(1, s), ch(2, s);
        px = ch(3, s), py = ch(4, s), tz = ch(5, s);
        direct_cop = true;
      } else if (fp.type == 2) {
        F << ch(0, s), ch(1, s), ch(2, s);
        M << ch(3, s), ch(4, s), ch(5, s);
      } else if (fp.type == 3) {
        const double a = fp.origin.x(), b = fp.origin.y();
        const double fx12 = ch(0, s), fx34 = ch(1, s), fy14 = ch(2, s), fy23 = ch(3, s);
        const double fz1 = ch(4, s), fz2 = ch(5, s), fz3 = ch(6, s), fz4 = ch(7, s);
        F << fx12 + fx34, fy14 + fy23, fz1 + fz2 + fz3 + fz4;
        M << b * (fz1 + fz2 - fz3 - fz4), a * (-fz1 + fz2 + fz3 - fz4), b * (fx34 - fx12) + a * (fy14 - fy23);
      } else {
        Eigen::Matrix<double, 6, 1> raw;
        for (std::size_t j = 0; j < 6; ++j) raw[static_cast<Eigen::Index>(j)] = rec.analogs[static_cast<std::size_t>(fp.channels[j])].values[s];
        const Eigen::Matrix<double, 6, 1> w = fp.cal_matrix * raw;
        F = w.head<3>();
        M = w.tail<3>() * kmoment(3);
      }
      fp.force.col(s) = R * F;
      if (std::abs(F.z()) < options.cop_threshold || !std::isfinite(F.z())) {
        fp.cop.col(s).setConstant(nan);
        fp.moment.col(s).setConstant(nan);
        continue;
      }
      if (!direct_cop) {
        px = (oz * F.x() - M.y()) / F.z();
        py = (oz * F.y() + M.x()) / F.z();
        tz = M.z() - px * F.y() + py * F.x();
      }
      fp.cop.col(s) = transducer + R * Eigen::Vector3d(px, py, oz);
      fp.moment.col(s) = R * Eigen::Vector3d(0, 0, tz);
    }
    rec.force_plates.push_back(std::move(fp));
  }
}

}  // namespace bodytwin::calib
