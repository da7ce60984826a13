#pragma once
// Analytic phantoms for the MRI-inertia tests: a shape in its own body frame
// (symmetry axis z) is placed with rotation R and centre offset c in a voxel
// grid; a voxel gets the shape's label at its centre. The analytic mass, COM and
// inertia come from closed forms or a fine Simpson rule along z.
#include <Eigen/Geometry>
#include <cmath>
#include <functional>

#include "calib/mri/label_volume.hpp"

namespace bodytwin::mri::test {

struct Analytic {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the COM, body frame
};

struct Phantom {
  std::function<int(const Eigen::Vector3d&)> label_at;   // body-frame point -> label (0 outside)
  Eigen::Vector3d half_extent;                           // body-frame bounding box half sizes [m]
  Eigen::Vector3d box_centre = Eigen::Vector3d::Zero();  // body-frame bounding box centre [m]
  Analytic truth;
};

inline const Eigen::Matrix3d& phantom_rotation() {
  static const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return R;
}
inline const Eigen::Vector3d& phantom_offset() {
  static const Eigen::Vector3d c(0.0123, -0.0311, 0.0457);
  return c;
}

// Voxel grid (spacing h, axis-aligned, origin chosen so voxel centres are not
// aligned with the shape) holding the rotated, offset phantom.
inline LabelVolume voxelize(const Phantom& ph, double h) {
  const Eigen::Matrix3d& R = phantom_rotation();
  const Eigen::Vector3d centre = phantom_offset() + R * ph.box_centre;
  const Eigen::Vector3d half = R.cwiseAbs() * ph.half_extent + Eigen::Vector3d::Constant(2 * h);
  const Eigen::Vector3i n = (2 * half / h).array().ceil().cast<int>();
  LabelVolume v = LabelVolume::zeros(n[0], n[1], n[2], Eigen::Vector3d::Constant(h));
  const Eigen::Vector3d origin = centre - half + Eigen::Vector3d(0.37, 0.21, 0.43) * h;
  v.index_to_scanner.topRightCorner<3, 1>() = origin;
  const Eigen::Matrix3d Rt = R.transpose();
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const Eigen::Vector3d p = origin + h * Eigen::Vector3d(i, j, k);
        v.labels[v.index(i, j, k)] = ph.label_at(Rt * (p - phantom_offset()));
      }
  return v;
}

// Mass properties of a body of revolution about z on [0, L] built from layers:
// density rho_outer inside radius Ro(z), plus (rho_inner - rho_outer) inside Ri(z).
inline Analytic revolution(double L, const std::function<double(double)>& Ro, double rho_o,
                           const std::function<double(double)>& Ri, double rho_i) {
  const int N = 4000;
  double m = 0, mz = 0, mzz = 0, irr = 0;  // irr: Σ ∫ ρ π R⁴/4 (transverse disc term)
  for (int s = 0; s <= N; ++s) {
    const double z = L * s / N, w = (s == 0 || s == N) ? 1 : (s % 2 ? 4 : 2);
    const double ro = Ro(z), ri = Ri(z);
    const double a = M_PI * (rho_o * ro * ro + (rho_i - rho_o) * ri * ri);
    const double b = M_PI * (rho_o * std::pow(ro, 4) + (rho_i - rho_o) * std::pow(ri, 4)) / 4;
    m += w * a, mz += w * a * z, mzz += w * a * z * z, irr += w * b;
  }
  const double f = L / (3.0 * N);
  m *= f, mz *= f, mzz *= f, irr *= f;
  Analytic t;
  t.mass = m;
  t.com = Eigen::Vector3d(0, 0, mz / m);
  const double izz = 2 * irr;                                // ∫ ρ π R⁴ / 2
  const double ixx = irr + mzz - m * t.com.z() * t.com.z();  // disc term + ∫ z² dm about the COM
  t.inertia = Eigen::Vector3d(ixx, ixx, izz).asDiagonal();
  return t;
}

inline Phantom solid_cylinder(double R, double H, double rho) {
  Phantom p;
  p.label_at = [=](const Eigen::Vector3d& x) {
    return (x.head<2>().squaredNorm() <= R * R && std::abs(x.z()) <= H / 2) ? 1 : 0;
  };
  p.half_extent = Eigen::Vector3d(R, R, H / 2);
  p.truth.mass = rho * M_PI * R * R * H;
  const double it = p.truth.mass * (3 * R * R + H * H) / 12;
  p.truth.inertia = Eigen::Vector3d(it, it, p.truth.mass * R * R / 2).asDiagonal();
  return p;
}

inline Phantom hollow_cylinder(double R, double r, double H, double rho) {
  Phantom p;
  p.label_at = [=](const Eigen::Vector3d& x) {
    const double q = x.head<2>().squaredNorm();
    return (q <= R * R && q >= r * r && std::abs(x.z()) <= H / 2) ? 1 : 0;
  };
  p.half_extent = Eigen::Vector3d(R, R, H / 2);
  p.truth.mass = rho * M_PI * (R * R - r * r) * H;
  const double it = p.truth.mass * (3 * (R * R + r * r) + H * H) / 12;
  p.truth.inertia = Eigen::Vector3d(it, it, p.truth.mass * (R * R + r * r) / 2).asDiagonal();
  return p;
}

inline Phantom ellipsoid(double a, double b, double c, double rho) {
  Phantom p;
  p.label_at = [=](const Eigen::Vector3d& x) {
    return (x.x() * x.x() / (a * a) + x.y() * x.y() / (b * b) + x.z() * x.z() / (c * c) <= 1) ? 1 : 0;
  };
  p.half_extent = Eigen::Vector3d(a, b, c);
  p.truth.mass = rho * 4.0 / 3.0 * M_PI * a * b * c;
  const double m5 = p.truth.mass / 5;
  p.truth.inertia = Eigen::Vector3d(m5 * (b * b + c * c), m5 * (a * a + c * c), m5 * (a * a + b * b)).asDiagonal();
  return p;
}

// A limb-like frustum on z in [0, L]: muscle (label 1) with radius R1 -> R2
// around a cylindrical bone core (label 2) of radius rc.
inline Phantom two_tissue_frustum(double R1, double R2, double L, double rc, double rho_muscle, double rho_bone) {
  Phantom p;
  const auto Ro = [=](double z) { return R1 + (R2 - R1) * z / L; };
  const auto Ri = [=](double) { return rc; };
  p.label_at = [=](const Eigen::Vector3d& x) {
    if (x.z() < 0 || x.z() > L) return 0;
    const double q = x.head<2>().squaredNorm();
    if (q <= rc * rc) return 2;
    return q <= Ro(x.z()) * Ro(x.z()) ? 1 : 0;
  };
  p.half_extent = Eigen::Vector3d(std::max(R1, R2), std::max(R1, R2), L / 2);
  p.box_centre = Eigen::Vector3d(0, 0, L / 2);
  p.truth = revolution(L, Ro, rho_muscle, Ri, rho_bone);
  return p;
}

}  // namespace bodytwin::mri::test
