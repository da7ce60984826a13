// Synthetic star / hinge trials with known joint centres and axes.
#include "calib/joint_motion_sim.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "model/spatial.hpp"

namespace bodytwin::calib {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3Xd columns(std::initializer_list<Eigen::Vector3d> pts) {
  Eigen::Matrix3Xd m(3, pts.size());
  int k = 0;
  for (const auto& p : pts) m.col(k++) = p;
  return m;
}

SegmentGeometry geometry(const Eigen::Matrix3Xd& lab, std::vector<std::string> names) {
  SegmentGeometry g;
  g.origin_lab = lab.rowwise().mean();
  g.local = lab.colwise() - g.origin_lab;
  g.marker_names = std::move(names);
  return g;
}

}  // namespace

SimulatedJointTrial simulate_joint_trial(const JointMotionOptions& o) {
  // Neutral pose (lab, metres): a pelvis with ASIS/PSIS markers, the left hip
  // centre about where a clinical pelvis puts it, and a lateral thigh cluster.
  const Eigen::Vector3d mid_asis(0.0, 0.0, 1.0);
  const Eigen::Matrix3Xd pelvis =
      columns({mid_asis + Eigen::Vector3d(0.0, 0.12, 0.0), mid_asis + Eigen::Vector3d(0.0, -0.12, 0.0),
               mid_asis + Eigen::Vector3d(-0.16, 0.045, 0.03), mid_asis + Eigen::Vector3d(-0.16, -0.045, 0.03)});
  const Eigen::Vector3d hip = mid_asis + Eigen::Vector3d(-0.065, 0.09, -0.08);
  // A plate of about 10 cm × 14 cm on the lateral thigh, 17–31 cm below the hip.
  const Eigen::Matrix3Xd thigh =
      columns({hip + Eigen::Vector3d(0.05, 0.08, -0.17), hip + Eigen::Vector3d(-0.04, 0.09, -0.20),
               hip + Eigen::Vector3d(0.06, 0.07, -0.29), hip + Eigen::Vector3d(-0.03, 0.085, -0.31)});
  SimulatedJointTrial s;
  s.parent_geometry = geometry(pelvis, {"LASI", "RASI", "LPSI", "RPSI"});
  s.child_geometry = geometry(thigh, {"LF01", "LF02", "LF03", "LF04"});
  s.centre_parent = hip - s.parent_geometry.origin_lab;
  s.centre_child = hip - s.child_geometry.origin_lab;
  const Eigen::Vector3d axis = o.hinge_axis.normalized();
  s.axis_parent = o.hinge ? axis : Eigen::Vector3d::Zero();
  s.axis_child = s.axis_parent;

  const int n = std::max(o.frames, 1);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d sta_dir = Eigen::Vector3d(0.3, 0.3, 1.0).normalized();
  const int rays = std::max(o.rays, 1);

  s.parent_markers.assign(4, MarkerTrajectory(n, 3));
  s.child_markers.assign(4, MarkerTrajectory(n, 3));
  s.centre_lab.resize(n);
  s.joint_angle.resize(n);
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / n;  // 0 .. 1 over the trial
    // Parent: slow rotation about a wandering axis and translation.
    const Eigen::Vector3d prot(std::sin(2 * kPi * 1.3 * u), std::sin(2 * kPi * 0.7 * u + 1.0),
                               std::sin(2 * kPi * 0.9 * u + 2.0));
    const Eigen::Matrix3d Rp =
        prot.norm() > 1e-12
            ? rotation_about_axis<double>(prot.normalized(), o.parent_rotation * prot.norm() / std::sqrt(3.0))
            : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d tp =
        s.parent_geometry.origin_lab + o.parent_translation * Eigen::Vector3d(std::sin(2 * kPi * 1.1 * u),
                                                                              std::sin(2 * kPi * 0.6 * u),
                                                                              0.3 * std::sin(2 * kPi * 2.0 * u));
    // Joint: relative rotation of the child about the centre, in the parent frame.
    Eigen::Matrix3d Rrel;
    double angle;
    if (o.hinge) {
      angle = 0.5 * o.amplitude * (1.0 - std::cos(2 * kPi * rays * u));
      Rrel = rotation_about_axis<double>(axis, angle);
    } else {
      const int ray = std::min(static_cast<int>(u * rays), rays - 1);
      const double sr = u * rays - ray;  // 0 .. 1 within the ray
      const double psi = 2 * kPi * ray / rays;
      angle = o.amplitude * std::sin(kPi * sr);
      Rrel = rotation_about_axis<double>(Eigen::Vector3d(std::cos(psi), std::sin(psi), 0.0), angle) *
             rotation_about_axis<double>(Eigen::Vector3d::UnitZ(), o.axial_rotation * std::sin(2 * kPi * sr));
    }
    s.joint_angle(i) = angle;
    // Child pose: x_lab = R_p (c_p + R_rel (x_d − c_d)) + t_p.
    const Eigen::Matrix3d Rd = Rp * Rrel;
    const Eigen::Vector3d td = Rp * s.centre_parent + tp - Rd * s.centre_child;
    s.centre_lab[i] = Rp * s.centre_parent + tp;
    const Eigen::Vector3d sta = (o.amplitude > 0 ? o.soft_tissue * angle / o.amplitude : 0.0) * sta_dir;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector3d p = Rp * s.parent_geometry.local.col(k) + tp;
      Eigen::Vector3d c = Rd * (s.child_geometry.local.col(k) + sta) + td;
      for (int j = 0; j < 3; ++j) {
        p(j) += o.noise * noise(rng);
        c(j) += o.noise * noise(rng);
      }
      if (o.missing_fraction > 0 && unit(rng) < o.missing_fraction) p.setConstant(nan);
      if (o.missing_fraction > 0 && unit(rng) < o.missing_fraction) c.setConstant(nan);
      s.parent_markers[k].row(i) = p.transpose();
      s.child_markers[k].row(i) = c.transpose();
    }
  }
  return s;
}

}  // namespace bodytwin::calib
