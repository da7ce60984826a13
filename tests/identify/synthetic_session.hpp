#pragma once
// Synthetic dynamometer sessions from known torque-muscle parameters: a
// trapezoidal-velocity arm (acceleration phases included), maximal effort
// (a = 1) of the muscle that works concentrically, limb gravity and
// deterministic Gaussian torque noise (Box–Muller on a fixed-seed mt19937).
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "identify/dynamometer_fit.hpp"

namespace bodytwin::identify::testing {

struct SyntheticRig {
  std::array<TorqueMuscleParams, 2> truth;
  double gravity_cos = 0, gravity_sin = 0;  // N·m
  double rate_hz = 1000;
  double noise_Nm = 2.0;
  unsigned seed = 7;
};

class SessionBuilder {
 public:
  SessionBuilder(const SyntheticRig& rig) : rig_(rig), rng_(rig.seed), m0_(rig.truth[0]), m1_(rig.truth[1]) {}

  /// Moves from the current angle to q_to at `speed` [rad/s] (0.1 s linear ramps)
  /// with the concentric muscle at activation `a` (0 = relaxed).
  SessionBuilder& move(double q_to, double speed, double a) {
    const double d = q_to - q_, dir = d > 0 ? 1 : -1, ramp = 0.1;
    if (std::abs(d) < 1e-9) return *this;
    const double T = std::abs(d) / speed + ramp;
    const double dt = 1.0 / rig_.rate_hz;
    const double q_start = q_;
    for (double t = dt; t <= T + 1e-12; t += dt) {
      double s;  // distance travelled by the trapezoid at time t
      if (t < ramp)
        s = 0.5 * speed / ramp * t * t;
      else if (t < T - ramp)
        s = 0.5 * speed * ramp + speed * (t - ramp);
      else
        s = std::abs(d) - 0.5 * speed / ramp * (T - t) * (T - t);
      const double v = t < ramp ? speed * t / ramp : t < T - ramp ? speed : speed * (T - t) / ramp;
      q_ = q_start + dir * s;
      // The muscle shortening in this direction: torque_sign == direction.
      std::array<double, 2> act = {0, 0};
      act[rig_.truth[0].torque_sign == dir ? 0 : 1] = a;
      push(q_, dir * v, act);
    }
    q_ = q_to;
    return *this;
  }
  /// Holds still for `duration` [s]; muscle `m` (0/1, −1 none) ramps to a = 1
  /// over 0.4 s, holds, and relaxes over the last 0.4 s.
  SessionBuilder& hold(double duration, int m) {
    const double dt = 1.0 / rig_.rate_hz;
    for (double t = dt; t <= duration + 1e-12; t += dt) {
      std::array<double, 2> act = {0, 0};
      if (m >= 0) act[m] = std::min({1.0, t / 0.4, (duration - t) / 0.4});
      push(q_, 0, act);
    }
    return *this;
  }
  SessionBuilder& at(double q) {
    q_ = q;
    return *this;
  }
  DynamometerSession build(const std::string& name) const {
    Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(q_data_.data(), static_cast<Eigen::Index>(q_data_.size()));
    Eigen::VectorXd tau =
        Eigen::Map<const Eigen::VectorXd>(tau_data_.data(), static_cast<Eigen::Index>(tau_data_.size()));
    return make_dynamometer_session(name, rig_.rate_hz, q, tau);
  }

 private:
  void push(double q, double qdot, const std::array<double, 2>& a) {
    double tau = m0_.joint_torque(q, qdot, a[0]) + m1_.joint_torque(q, qdot, a[1]) + rig_.gravity_cos * std::cos(q) +
                 rig_.gravity_sin * std::sin(q);
    q_data_.push_back(q);
    tau_data_.push_back(tau + rig_.noise_Nm * gauss());
  }
  double gauss() {
    const double u1 = (static_cast<double>(rng_()) + 1.0) / 4294967297.0;
    const double u2 = static_cast<double>(rng_()) / 4294967296.0;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

  SyntheticRig rig_;
  std::mt19937 rng_;
  TorqueMuscle m0_, m1_;
  double q_ = 0;
  std::vector<double> q_data_, tau_data_;
};

/// A knee session set: isokinetic at several speeds (2 extension + 2 flexion
/// repetitions each, 0.1–1.6 rad), isometric holds at 6 angles for each
/// muscle, and a slow passive sweep over −0.2…2.4 rad.
inline std::vector<SessionInput> knee_sessions(const SyntheticRig& rig, const std::vector<double>& speeds_deg_s) {
  std::vector<SessionInput> out;
  for (double deg : speeds_deg_s) {
    const double w = deg * 3.14159265358979323846 / 180.0;
    SessionBuilder b(rig);
    b.at(1.6).hold(0.3, -1);
    for (int r = 0; r < 2; ++r) b.move(0.1, w, 1.0).hold(0.3, -1).move(1.6, w, 1.0).hold(0.3, -1);
    out.push_back({b.build("isokinetic_" + std::to_string(static_cast<int>(deg))), SessionKind::Isokinetic});
  }
  SessionBuilder iso(rig);
  iso.at(0.2).hold(0.5, -1);
  for (double q : {0.2, 0.5, 0.8, 1.1, 1.4, 1.7})
    iso.move(q, 0.5, 0.0).hold(0.5, -1).hold(2.0, 0).hold(0.5, -1).hold(2.0, 1).hold(0.5, -1);
  out.push_back({iso.build("isometric"), SessionKind::Isometric});
  SessionBuilder pas(rig);
  pas.at(-0.2).hold(0.5, -1).move(2.4, 0.35, 0.0).hold(0.5, -1).move(-0.2, 0.35, 0.0).hold(0.5, -1);
  out.push_back({pas.build("passive"), SessionKind::Passive});
  return out;
}

}  // namespace bodytwin::identify::testing
