#include "calib/force_plate.hpp"
#include "core/format.hpp"

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>

namespace bodytwin::calib {
namespace {

std::string squeeze_lower(const std::string& s) {
  std::string u;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c)))
      u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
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

namespace {

// The FORCE_PLATFORM parameters, looked up once.
struct PlateParameters {
  const Parameter* type = nullptr;
  const Parameter* corners = nullptr;
  const Parameter* origin = nullptr;
  const Parameter* channel = nullptr;
  const Parameter* cal = nullptr;
  std::size_t rows = 1;  // CHANNEL's first dimension: channels listed per plate
};

// Plate i's type, channels, corners, origin and calibration from the
// parameters; "" if usable, else why the plate is skipped.
std::string describe_plate(const PlateParameters& pp, std::size_t i, const Recording& rec, double length_unit,
                           ForcePlate& fp) {
  fp.type = as_int(pp.type->number(i, 0), 0);
  const std::size_t nch = fp.type == 3 ? 8 : 6;
  if (fp.type < 1 || fp.type > 4) return "type " + std::to_string(fp.type) + " is not 1-4";
  if (pp.rows < nch || pp.channel->numbers.size() < (i + 1) * pp.rows)
    return "FORCE_PLATFORM:CHANNEL has no " + std::to_string(nch) + " channels for it";
  for (std::size_t k = 0; k < nch; ++k) {
    const int c = as_int(pp.channel->numbers[i * pp.rows + k], 0) - 1;  // 1-based in the file
    if (c < 0 || c >= static_cast<int>(rec.analogs.size()))
      return "FORCE_PLATFORM:CHANNEL names an analog channel outside 1.." + std::to_string(rec.analogs.size());
    fp.channels.push_back(c);
  }
  if (pp.corners->numbers.size() < 12 * (i + 1) || pp.origin->numbers.size() < 3 * (i + 1))
    return "FORCE_PLATFORM:CORNERS or ORIGIN is too short";
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) fp.corners(r, c) = pp.corners->numbers[12 * i + 3 * c + r] * length_unit;
  for (int r = 0; r < 3; ++r) fp.origin[r] = pp.origin->numbers[3 * i + r] * length_unit;
  if (fp.type == 4) {
    if (!pp.cal || pp.cal->numbers.size() < 36 * (i + 1))
      return "type 4 needs FORCE_PLATFORM:CAL_MATRIX (6 x 6 per plate)";
    fp.cal_matrix = Eigen::Map<const Eigen::Matrix<double, 6, 6>>(pp.cal->numbers.data() + 36 * i);
  }
  return "";
}

// The plate's axes in the lab (columns of R, from its corners) and its
// transducer origin in the lab.
struct PlateFrame {
  Eigen::Matrix3d R;
  Eigen::Vector3d transducer;
};

std::optional<PlateFrame> plate_frame(const ForcePlate& fp) {
  const Eigen::Matrix<double, 3, 4>& c = fp.corners;
  Eigen::Vector3d ex = (c.col(0) + c.col(3)) - (c.col(1) + c.col(2));
  Eigen::Vector3d ey = (c.col(0) + c.col(1)) - (c.col(2) + c.col(3));
  if (ex.norm() <= 0 || ey.norm() <= 0 || ex.cross(ey).norm() <= 1e-9 * ex.norm() * ey.norm()) return std::nullopt;
  ex.normalize();
  const Eigen::Vector3d ez = ex.cross(ey).normalized();
  ey = ez.cross(ex);
  PlateFrame f;
  f.R << ex, ey, ez;
  // Type 3: ORIGIN.x/y are the sensor offsets a, b, not a shift of the transducer origin.
  const Eigen::Vector3d shift = fp.type == 3 ? Eigen::Vector3d(0, 0, fp.origin.z()) : fp.origin;
  f.transducer = c.rowwise().mean() - f.R * shift;
  return f;
}

// Unit factors of the plate's channels: forces to N, moments to N·m, type-1 COP to m.
std::vector<double> channel_factors(const ForcePlate& fp, const Recording& rec, double length_unit) {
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
  std::vector<double> k(fp.channels.size(), 1.0);
  if (fp.type == 1) k = {kforce(0), kforce(1), kforce(2), klength(3), klength(4), kmoment(5)};
  if (fp.type == 2) k = {kforce(0), kforce(1), kforce(2), kmoment(3), kmoment(4), kmoment(5)};
  if (fp.type == 3)
    for (std::size_t j = 0; j < 8; ++j) k[j] = kforce(j);
  if (fp.type == 4) k[3] = kmoment(3);  // scales the calibrated moments (CAL_MATRIX gives F in N)
  return k;
}

// Ground reaction, COP and free moment at every analog sample, in the lab.
void plate_outputs(ForcePlate& fp, const Recording& rec, const PlateFrame& frame, const std::vector<double>& k,
                   double cop_threshold) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index n = rec.analog_samples();
  const double oz = fp.origin.z();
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
      for (std::size_t j = 0; j < 6; ++j)
        raw[static_cast<Eigen::Index>(j)] = rec.analogs[static_cast<std::size_t>(fp.channels[j])].values[s];
      const Eigen::Matrix<double, 6, 1> w = fp.cal_matrix * raw;
      F = w.head<3>();
      M = w.tail<3>() * k[3];
    }
    fp.force.col(s) = frame.R * F;
    if (std::abs(F.z()) < cop_threshold || !std::isfinite(F.z())) {
      fp.cop.col(s).setConstant(nan);
      fp.moment.col(s).setConstant(nan);
      continue;
    }
    if (!direct_cop) {
      px = (oz * F.x() - M.y()) / F.z();
      py = (oz * F.y() + M.x()) / F.z();
      tz = M.z() - px * F.y() + py * F.x();
    }
    fp.cop.col(s) = frame.transducer + frame.R * Eigen::Vector3d(px, py, oz);
    fp.moment.col(s) = frame.R * Eigen::Vector3d(0, 0, tz);
  }
}

}  // namespace

void compute_force_plates(Recording& rec, const ForcePlateOptions& options, double length_unit) {
  const ParameterSet& ps = rec.parameters;
  const Parameter* used_p = ps.find("FORCE_PLATFORM", "USED");
  if (!used_p || used_p->numbers.empty() || used_p->numbers[0] <= 0) return;
  const auto used = static_cast<std::size_t>(as_int(std::min(used_p->numbers[0], 64.0), 0));
  PlateParameters pp;
  pp.type = ps.find("FORCE_PLATFORM", "TYPE");
  pp.corners = ps.find("FORCE_PLATFORM", "CORNERS");
  pp.origin = ps.find("FORCE_PLATFORM", "ORIGIN");
  pp.channel = ps.find("FORCE_PLATFORM", "CHANNEL");
  pp.cal = ps.find("FORCE_PLATFORM", "CAL_MATRIX");
  if (!pp.type || !pp.corners || !pp.origin || !pp.channel) {
    rec.warnings.push_back(rec.source + ": FORCE_PLATFORM lacks TYPE, CORNERS, ORIGIN or CHANNEL; no plates computed");
    return;
  }
  pp.rows = pp.channel->dims.empty() ? 1 : static_cast<std::size_t>(pp.channel->dims[0]);
  const auto plate = [&](std::size_t i) { return rec.source + ": force plate " + std::to_string(i + 1) + ": "; };
  for (std::size_t i = 0; i < used && i < 64; ++i) {
    ForcePlate fp;
    if (const std::string why = describe_plate(pp, i, rec, length_unit, fp); !why.empty()) {
      rec.warnings.push_back(plate(i) + why + "; plate skipped");
      continue;
    }
    if (fp.origin.z() > 0) {
      // Vicon writes ORIGIN.z > 0 (c3d.org sample02 readme): by the C3D definition that puts the
      // transducer above the surface, which no plate has. Use the physical (negative) sign.
      rec.warnings.push_back(plate(i) + "FORCE_PLATFORM:ORIGIN z is " + format_number(fp.origin.z() / length_unit) +
                             " (> 0, the Vicon convention); using its negative, transducer below the surface");
      fp.origin.z() = -fp.origin.z();
    }
    const std::optional<PlateFrame> frame = plate_frame(fp);
    if (!frame) {
      rec.warnings.push_back(plate(i) + "FORCE_PLATFORM:CORNERS are degenerate (all corners on a line); plate skipped");
      continue;
    }
    fp.normal = -frame->R.col(2);  // the plate's z axis points down into it (C3D)
    plate_outputs(fp, rec, *frame, channel_factors(fp, rec, length_unit), options.cop_threshold);
    rec.force_plates.push_back(std::move(fp));
  }
}

}  // namespace bodytwin::calib
