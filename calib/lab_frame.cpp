#include "calib/lab_frame.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.hpp"
#include "core/text.hpp"

namespace bodytwin::calib {

Eigen::Matrix3d parse_lab_rotation(const std::string& spec, const std::string& flag) {
  const std::string hint = "; give rotations about the lab axes in degrees, e.g. x:90 (y-up to z-up) or x:90,z:180";
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  const auto parts = textio::split_cells(spec, ',');
  if (textio::trim(spec).empty()) throw InputError(flag + ": empty" + hint);
  for (const auto& raw : parts) {
    const std::string_view part = textio::trim(raw);
    double deg = NAN;
    if (part.size() < 3 || part[1] != ':' || (part[0] != 'x' && part[0] != 'y' && part[0] != 'z') ||
        textio::parse_cell(part.substr(2), deg) != textio::CellKind::Number || !std::isfinite(deg))
      throw InputError(flag + ": '" + std::string(part) + "' is not AXIS:DEGREES" + hint);
    const Eigen::Vector3d axis = part[0] == 'x'   ? Eigen::Vector3d::UnitX()
                                 : part[0] == 'y' ? Eigen::Vector3d::UnitY()
                                                  : Eigen::Vector3d::UnitZ();
    // Quarter turns exactly (cos 90° is 6e-17 in floating point): a y-up lab's
    // heights become exactly z.
    const double quarter = deg / 90.0;
    Eigen::Matrix3d step = Eigen::AngleAxisd(deg * M_PI / 180.0, axis).toRotationMatrix();
    if (quarter == std::round(quarter)) step = step.array().round().matrix();
    R = step * R;  // each rotation about the fixed lab axes, after the previous ones
  }
  return R;
}

void rotate_lab(Recording& rec, const Eigen::Matrix3d& R) {
  if (!((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9) || !(std::abs(R.determinant() - 1) < 1e-9))
    throw InputError("lab rotation: the matrix is not a rotation (orthonormal with determinant +1)");
  const Eigen::Matrix3f Rf = R.cast<float>();
  for (auto& m : rec.markers) m.position = Rf * m.position;  // NaN (missing) stays NaN
  for (auto& fp : rec.force_plates) {
    fp.corners = R * fp.corners;
    fp.normal = R * fp.normal;
    fp.force = R * fp.force;
    fp.moment = R * fp.moment;
    fp.cop = R * fp.cop;
  }
  // The plates' CORNERS are lab coordinates (in the file's length unit): a
  // C3D written from the recording must hold the rotated ones.
  if (const Parameter* corners = rec.parameters.find("FORCE_PLATFORM", "CORNERS")) {
    Parameter p = *corners;
    for (size_t i = 0; i + 2 < p.numbers.size(); i += 3) {
      const Eigen::Vector3d c = R * Eigen::Vector3d(p.numbers[i], p.numbers[i + 1], p.numbers[i + 2]);
      for (int a = 0; a < 3; ++a) p.numbers[i + a] = c[a];
    }
    rec.parameters.set("FORCE_PLATFORM", p);
  }
}

}  // namespace bodytwin::calib
