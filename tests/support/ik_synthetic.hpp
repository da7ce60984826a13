#pragma once
/// \file
/// Synthetic truth for inverse kinematics (tests/calib/test_inverse_kinematics.cpp,
/// bench/bench_ik.cpp): the 39-DoF template with extra markers, a smooth known
/// motion, and the markers it produces with Gaussian noise (fixed seeds).

#include <cmath>
#include <random>
#include <string>

#include "calib/recording.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"

namespace bodytwin::testing {

using calib::Marker;
using calib::Recording;

/// The template with three extra markers per body, 0.1 m from its origin
/// along each axis: every segment's pose is then seen (the template's own 25
/// anatomical markers leave forearm rotation, wrists, neck and toes unseen),
/// so the test measures the solver, not the marker set. Without noise IK must
/// return the motion itself; with 1 mm noise and 0.1 m lever arms a
/// segment's orientation is known to about 1 mm / 0.1 m / √3 ≈ 0.33° (one
/// SD), so the RMS angle error is held to 0.5° and the worst of the 1320
/// angles (≈ 3.5 SD) to 1.5°: a wrong Jacobian or a local minimum breaks
/// both by far.
inline Model observed_model(int per_body = 3) {
  Model m = build_fullbody_model(generic_dimensions(1.75, 75.0));
  for (int b = 0; b < m.nv(); ++b) {
    if (m.joint_type[b] != JointType::Revolute) continue;  // the root's translation bodies share the pelvis origin
    for (int a = 0; a < per_body; ++a)
      m.add_marker(m.body_name[b] + "_m" + std::to_string(a), b, 0.1 * Eigen::Vector3d::Unit(a));
  }
  return m;
}

/// A smooth motion inside every joint's range, walking along −x (so the
/// first frame's heading search matters): q(t) per DoF.
inline Eigen::MatrixXd truth_motion(const Model& m, int frames, double rate) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::MatrixXd q(frames, m.nv());
  for (int j = 0; j < m.nv(); ++j) {
    const double lo = std::isfinite(m.q_min[j]) ? m.q_min[j] : -0.5, hi = std::isfinite(m.q_max[j]) ? m.q_max[j] : 0.5;
    const double mid = 0.5 * (lo + hi), amp = 0.3 * (hi - lo) * u(rng), phase = 2 * M_PI * u(rng);
    for (int f = 0; f < frames; ++f) q(f, j) = mid + std::min(amp, 0.6) * std::sin(2 * M_PI * 1.0 * f / rate + phase);
  }
  const int tx = m.require_dof("root_tx"), ty = m.require_dof("root_ty"), tz = m.require_dof("root_tz");
  const int yaw = m.require_dof("root_rotation");
  for (int f = 0; f < frames; ++f) {
    q(f, tx) = 2.0 - 1.3 * f / rate;
    q(f, ty) = 0.3;
    q(f, tz) = 0.95 + 0.02 * std::sin(4 * M_PI * f / rate);
    q(f, yaw) = M_PI + 0.1 * std::sin(2 * M_PI * f / rate);
  }
  return q;
}

inline Recording observe(const Model& m, const Eigen::MatrixXd& q, double rate, double noise_m) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, noise_m);
  Recording r;
  r.source = "synthetic.trc";
  r.point_rate = rate;
  r.time = Eigen::VectorXd::LinSpaced(q.rows(), 0, (q.rows() - 1) / rate);
  Data d(m);
  for (const auto& mk : m.markers) {
    Marker out;
    out.name = mk.name;
    out.position.resize(3, q.rows());
    r.markers.push_back(out);
  }
  for (Eigen::Index f = 0; f < q.rows(); ++f) {
    forward_kinematics(m, d, Eigen::VectorXd(q.row(f).transpose()));
    for (size_t k = 0; k < m.markers.size(); ++k) {
      const Eigen::Vector3d p = point_position(d, m.markers[k].body, m.markers[k].position);
      r.markers[k].position.col(f) = (p + Eigen::Vector3d(n(rng), n(rng), n(rng))).cast<float>();
    }
  }
  return r;
}

}  // namespace bodytwin::testing
