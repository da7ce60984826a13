// Inverse dynamics (calib/inverse_dynamics.hpp) against synthetic truth: a
// known smooth motion of the 39-DoF template with a known ground reaction on
// its right foot; the torques that produce it (RNEA with the exact
// derivatives) are what ID must recover from the sampled motion and a force
// plate carrying that reaction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "calib/inverse_dynamics.hpp"
#include "core/error.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"
#include "model/rnea.hpp"

namespace bodytwin::calib {
namespace {

/// q(t) = mid + A sin(ω t + φ) per DoF (exact q̇, q̈), a slow walk forward.
struct Motion {
  Eigen::VectorXd mid, amp, phase;
  double omega = 2 * M_PI * 0.8;
  Eigen::VectorXd q(double t) const { return mid + (amp.array() * (omega * t + phase.array()).sin()).matrix(); }
  Eigen::VectorXd qd(double t) const { return (omega * amp.array() * (omega * t + phase.array()).cos()).matrix(); }
  Eigen::VectorXd qdd(double t) const {
    return (-omega * omega * amp.array() * (omega * t + phase.array()).sin()).matrix();
  }
};

Motion motion(const Model& m) {
  Motion mo;
  const int n = m.nv();
  mo.mid = Eigen::VectorXd::Zero(n);
  mo.amp = Eigen::VectorXd::Zero(n);
  mo.phase = Eigen::VectorXd::LinSpaced(n, 0, 3);
  for (int j = 0; j < n; ++j)
    if (m.joint_type[j] == JointType::Revolute) mo.amp[j] = 0.2;
  mo.mid[m.require_dof("root_tz")] = 0.95;
  mo.amp[m.require_dof("root_tx")] = 0.3;
  return mo;
}

TEST(InverseDynamics, RecoversTheTorquesOfAKnownMotionAndGroundReaction) {
  const Model m = build_fullbody_model(generic_dimensions(1.75, 75.0));
  const Motion mo = motion(m);
  const double rate = 1000, T = 0.5;  // 1 kHz: the central differences' error (h² q''') is ~1e-5 of q̈
  const int n = static_cast<int>(T * rate) + 1;
  const int foot = m.require_body("foot_r");
  const int heel = m.marker_index("RHEEL_CONTACT");
  ASSERT_GE(heel, 0);
  // The plate: a constant-direction reaction under the right heel, growing and falling smoothly.
  Recording plates;
  plates.source = "synthetic.c3d";
  plates.analog_rate = rate;
  plates.time = Eigen::VectorXd::Zero(1);
  ForcePlate fp;
  fp.force.resize(3, n);
  fp.moment.resize(3, n);
  fp.cop.resize(3, n);
  std::vector<double> time;
  Eigen::MatrixXd q(n, m.nv()), tau_true(n, m.nv());
  Data d(m);
  for (int k = 0; k < n; ++k) {
    const double t = k / rate;
    time.push_back(t);
    q.row(k) = mo.q(t).transpose();
    forward_kinematics(m, d, mo.q(t));
    const Eigen::Vector3d c = point_position(d, foot, m.markers[heel].position);
    const Eigen::Vector3d F(60 * std::sin(M_PI * t / T), 10, 700 * std::sin(M_PI * t / T) + 30);
    const Eigen::Vector3d Tz(0, 0, 3 * std::cos(M_PI * t / T));
    fp.force.col(k) = F;
    fp.cop.col(k) = c;
    fp.moment.col(k) = Tz;
    std::vector<Vec6<double>> f_ext(m.nv(), Vec6<double>::Zero());
    f_ext[foot] << c.cross(F) + Tz, F;
    tau_true.row(k) = rnea(m, d, mo.q(t), mo.qd(t), mo.qdd(t), f_ext).transpose();
  }
  plates.force_plates.push_back(fp);
  IdOptions o;
  o.filter_hz = 0;  // the truth is smooth; filtering would only bias it
  const IdSummary s = inverse_dynamics(m, time, q, plates, o);
  ASSERT_EQ(s.contacts.size(), 1u);
  EXPECT_EQ(s.contacts[0].body, "foot_r");
  EXPECT_EQ(s.contacts[0].samples, n);
  // Interior samples (the one-sided end differences are first order).
  double worst = 0, scale = 0;
  for (int k = 2; k + 2 < n; ++k) {
    worst = std::max(worst, (s.tau.row(k) - tau_true.row(k)).cwiseAbs().maxCoeff());
    scale = std::max(scale, tau_true.row(k).cwiseAbs().maxCoeff());
  }
  std::printf("ID of a known motion: largest torque error %.3g of %.3g (%.2g %%)\n", worst, scale, 100 * worst / scale);
  EXPECT_LT(worst, 0.01 * scale);
  // Without the plate the root must supply the reaction: its vertical slide
  // needs exactly the plate's vertical force more.
  Recording none = plates;
  none.force_plates.clear();
  const IdSummary r = inverse_dynamics(m, time, q, none, o);
  const int tz = m.require_dof("root_tz");
  for (int k : {100, 250, 400}) EXPECT_NEAR(r.tau(k, tz) - s.tau(k, tz), fp.force(2, k), 1e-6 * fp.force(2, k)) << k;
}

// Two plates, one under each heel, that carry the body exactly: their
// vertical forces add up to M (g + a_com) of the template's motion (the COM
// acceleration by a 0.1 ms central difference of the exact motion). The mass
// the plates imply is then the model's, to the 1 ms differencing of ID
// (0.1 %); a model built 20 % lighter on the same motion hears of it.
TEST(InverseDynamics, ThePlatesImplyTheMassTheyCarry) {
  const Model m = build_fullbody_model(generic_dimensions(1.75, 75.0));
  const Motion mo = motion(m);
  const double rate = 1000, T = 0.5, g = m.gravity.norm();
  const int n = static_cast<int>(T * rate) + 1;
  Recording plates;
  plates.source = "synthetic.c3d";
  plates.analog_rate = rate;
  plates.time = Eigen::VectorXd::Zero(1);
  std::vector<double> time;
  Eigen::MatrixXd q(n, m.nv());
  Data d(m);
  const auto com_z = [&](double t) {
    forward_kinematics(m, d, mo.q(t));
    return center_of_mass(m, d).z();
  };
  for (const char* side : {"r", "l"}) {
    ForcePlate fp;
    fp.force.resize(3, n), fp.moment = Eigen::Matrix3Xd::Zero(3, n), fp.cop.resize(3, n);
    const int foot = m.require_body(std::string("foot_") + side);
    const int heel = m.marker_index(std::string(side) == "r" ? "RHEEL_CONTACT" : "LHEEL_CONTACT");
    for (int k = 0; k < n; ++k) {
      const double t = k / rate, dt = 1e-4;
      const double a = (com_z(t + dt) - 2 * com_z(t) + com_z(t - dt)) / (dt * dt);
      const double share = std::string(side) == "r" ? 0.3 + 0.4 * t / T : 0.7 - 0.4 * t / T;
      forward_kinematics(m, d, mo.q(t));
      fp.cop.col(k) = point_position(d, foot, m.markers[heel].position);
      fp.force.col(k) = Eigen::Vector3d(5, 0, share * m.total_mass() * (g + a));
      if (std::string(side) == "r") time.push_back(t), q.row(k) = mo.q(t).transpose();
    }
    plates.force_plates.push_back(fp);
  }
  IdOptions o;
  o.filter_hz = 0;
  const IdSummary s = inverse_dynamics(m, time, q, plates, o);
  EXPECT_EQ(s.plate_mass_samples, n - 2);  // every interior sample: both feet on their plates
  EXPECT_EQ(s.supported_samples, n);
  EXPECT_NEAR(s.plate_mass, 75.0, 0.075);
  for (const auto& w : s.warnings) EXPECT_EQ(w.find("as if it weighed"), std::string::npos) << w;
  const Model light = build_fullbody_model(generic_dimensions(1.75, 60.0));
  const IdSummary l = inverse_dynamics(light, time, q, plates, o);
  EXPECT_NEAR(l.plate_mass, 75.0, 0.075);  // the same COM path: the plates' answer does not change
  bool warned = false;
  for (const auto& w : l.warnings) warned = warned || w.find("as if it weighed 75 kg") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(InverseDynamics, BadMotionsAreRefused) {
  const Model m = build_fullbody_model(generic_dimensions(1.75, 75.0));
  const Recording none;
  std::vector<double> t = {0, 0.01, 0.02, 0.03, 0.04, 0.05};
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(6, m.nv());
  EXPECT_NO_THROW(inverse_dynamics(m, t, q, none));
  Eigen::MatrixXd nan = q;
  nan(3, 4) = NAN;
  EXPECT_THROW(inverse_dynamics(m, t, nan, none), InputError);
  EXPECT_THROW(inverse_dynamics(m, {0, 0.01, 0.02}, q.topRows(3), none), InputError);
  std::vector<double> uneven = t;
  uneven[3] = 0.035;
  EXPECT_THROW(inverse_dynamics(m, uneven, q, none), InputError);
  EXPECT_THROW(inverse_dynamics(m, t, q.leftCols(5), none), InputError);
}

}  // namespace
}  // namespace bodytwin::calib
