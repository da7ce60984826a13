// The torque muscle: formulation, derivatives, inverse, parameter data.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "model/torque_muscle.hpp"
#include "model/torque_muscle_data.hpp"

namespace bodytwin {
namespace {

TorqueMuscle hip_extensor(double mass = 80, double height = 1.8) {
  return TorqueMuscle(muscle_from_data_set("anderson2007", "hip_extension", mass, height));
}

TEST(TorqueMuscle, AndersonScalingMatchesTheReferenceFormulasExactly) {
  const double m = 80, h = 1.8;
  for (const Anderson2007Row& r : anderson2007_young_males()) {
    const TorqueMuscleParams p = muscle_from_data_set("anderson2007", r.muscle, m, h);
    EXPECT_DOUBLE_EQ(p.tau_iso, r.c1 * m * h * 9.81) << r.muscle;
    EXPECT_DOUBLE_EQ(p.omega_max, std::abs(2 * r.c4 * r.c5 / (r.c5 - 3 * r.c4))) << r.muscle;
    EXPECT_DOUBLE_EQ(p.theta_peak, r.c3);
    EXPECT_DOUBLE_EQ(p.active_width, r.c2);
    EXPECT_DOUBLE_EQ(p.tv_eccentric, 1.1 + 0.2 * r.c6);
    const double w = 0.5 * p.omega_max;
    const double tv = (2 * r.c4 * r.c5 + w * (r.c5 - 3 * r.c4)) / (2 * r.c4 * r.c5 + w * (2 * r.c5 - 4 * r.c4));
    EXPECT_DOUBLE_EQ(p.tv_half, std::min(tv, 0.45)) << r.muscle;
  }
  // Hand-computed: hip extension, 80 kg, 1.8 m.
  const TorqueMuscleParams p = muscle_from_data_set("anderson2007", "hip_extension", m, h);
  EXPECT_NEAR(p.tau_iso, 227.43504, 1e-5);   // 0.161·80·1.8·9.81
  EXPECT_NEAR(p.omega_max, 6.520492, 1e-6);  // 2·1.578·3.19/1.544
  // Anderson's TV is 0.75 at c4 and 0.5 at c5.
  const Anderson2007Row& r = anderson2007_young_males()[0];
  EXPECT_DOUBLE_EQ(anderson2007_tv(r, r.c4), 0.75);
  EXPECT_DOUBLE_EQ(anderson2007_tv(r, r.c5), 0.5);
  // The Gymnast ankle extensor's ωmax and tV½ are the Anderson-derived ones.
  const TorqueMuscleParams ank = muscle_from_data_set("anderson2007", "ankle_extension", m, h);
  const TorqueMuscleParams gym = muscle_from_data_set("gymnast", "ankle_extension", m, h);
  EXPECT_NEAR(ank.omega_max, gym.omega_max, 1e-4);
  EXPECT_NEAR(ank.tv_half, gym.tv_half, 1e-5);
  // Knee extension has no passive term with b > 0.
  EXPECT_EQ(muscle_from_data_set("anderson2007", "knee_extension", m, h).passive, PassiveCurveKind::None);
}

TEST(TorqueMuscle, CurvesHaveTheirDefiningValuesInTheMuscle) {
  const TorqueMuscle mu = hip_extensor();
  const TorqueMuscleParams& p = mu.params();
  // q = θpeak, q̇ = 0: tA = 1, tV = 1.
  const TorqueMuscleEval e = mu.evaluate(p.theta_peak, 0.0, 1.0);
  EXPECT_DOUBLE_EQ(e.ta, 1.0);
  EXPECT_DOUBLE_EQ(e.tv, 1.0);
  EXPECT_NEAR(e.fiber_torque, p.tau_iso * (1.0 + e.tp), 1e-9);
  // Concentric at ωmax (extending: q̇ = −ωmax since sτ = −1): tV = 0.
  EXPECT_NEAR(mu.evaluate(p.theta_peak, -p.omega_max, 1.0).tv, 0.0, 1e-15);
  EXPECT_NEAR(mu.evaluate(p.theta_peak, p.omega_max, 1.0).tv, p.tv_eccentric, 1e-12);
  // Passive is 1 where the exponential reaches τiso.
  const double x3 = std::log(p.passive_tau_ref / p.passive_b) / p.passive_k;
  EXPECT_NEAR(mu.evaluate(x3, 0.0, 0.0).tp, 1.0, 1e-12);
}

TEST(TorqueMuscle, DerivativesMatchFiniteDifferencesAndJets) {
  TorqueMuscleParams p = muscle_from_data_set("gymnast", "knee_flexion", 75, 1.75);
  p.torque_sign = 1;
  p.angle_sign = -1;
  p.angle_offset = 0.2;
  p.active_angle_scale = 1.3;
  p.passive_angle_shift = 0.05;
  p.damping = 0.2;
  p.active_blend = 0.1;
  p.velocity_blend = 0.2;
  p.passive_blend = 0.3;
  const TorqueMuscle mu(p);
  using J = ceres::Jet<double, 3>;
  for (double q : {-1.4, -0.9, -0.3, 0.1, 0.6}) {
    for (double qd : {-12.0, -3.0, 0.0, 2.5, 9.0}) {
      const double a = 0.6, h = 1e-6;
      const TorqueMuscleEval e = mu.evaluate(q, qd, a);
      auto tau = [&](double qq, double qqd, double aa) { return mu.evaluate(qq, qqd, aa).joint_torque; };
      const double scale = 1 + std::abs(e.joint_torque);
      EXPECT_NEAR(e.dtau_dq, (tau(q + h, qd, a) - tau(q - h, qd, a)) / (2 * h), 1e-5 * scale);
      EXPECT_NEAR(e.dtau_dqdot, (tau(q, qd + h, a) - tau(q, qd - h, a)) / (2 * h), 1e-5 * scale);
      EXPECT_NEAR(e.dtau_da, (tau(q, qd, a + h) - tau(q, qd, a - h)) / (2 * h), 1e-5 * scale);
      const J tj = mu.joint_torque(J(q, 0), J(qd, 1), J(a, 2));
      EXPECT_NEAR(tj.a, e.joint_torque, 1e-10 * scale);
      EXPECT_NEAR(tj.v[0], e.dtau_dq, 1e-8 * scale);
      EXPECT_NEAR(tj.v[1], e.dtau_dqdot, 1e-8 * scale);
      EXPECT_NEAR(tj.v[2], e.dtau_da, 1e-8 * scale);
    }
  }
}

TEST(TorqueMuscle, ParameterArrayDrivesTheTorqueAndItsJetGradient) {
  TorqueMuscle mu = hip_extensor();
  TorqueMuscle::Params p = mu.param_array();
  EXPECT_DOUBLE_EQ(p[TorqueMuscle::kTauIso], mu.params().tau_iso);
  p[TorqueMuscle::kTauIso] *= 1.5;
  p[TorqueMuscle::kActiveAngleScale] = 1.2;
  const double q = 0.4, qd = -1.0, a = 0.7;
  const double direct = mu.joint_torque(p.data(), q, qd, a);
  mu.set_param_array(p);
  EXPECT_NEAR(mu.evaluate(q, qd, a).joint_torque, direct, 1e-10);
  // ∂τ/∂τiso = τ/τiso (τ is linear in τiso).
  using J = ceres::Jet<double, TorqueMuscle::kNumParams>;
  std::array<J, TorqueMuscle::kNumParams> pj;
  for (int i = 0; i < TorqueMuscle::kNumParams; ++i) pj[i] = J(p[i], i);
  const J t = mu.joint_torque(pj.data(), J(q), J(qd), J(a));
  EXPECT_NEAR(t.v[TorqueMuscle::kTauIso], direct / p[TorqueMuscle::kTauIso], 1e-10);
  p[TorqueMuscle::kOmegaMax] = 0;
  EXPECT_THROW(mu.set_param_array(p), ModelError);
}

TEST(TorqueMuscle, ActivationInverseReproducesTheInput) {
  for (const std::string name : {"hip_extension", "knee_extension", "ankle_flexion"}) {
    const TorqueMuscle mu(muscle_from_data_set("anderson2007", name, 70, 1.7));
    for (double q : {-0.2, 0.3, 0.9}) {
      for (double qd : {-4.0, 0.0, 3.0}) {
        for (double a : {0.0, 0.25, 0.8, 1.0}) {
          const TorqueMuscleEval e = mu.evaluate(q, qd, a);
          const ActivationForTorque inv = mu.activation_for_torque(e.joint_torque, q, qd);
          if (e.ta * e.tv < 1e-4) continue;  // (nearly) outside the active range: a is ill-determined
          ASSERT_TRUE(inv.valid) << name << " q " << q << " qd " << qd;
          EXPECT_NEAR(inv.activation, a, 1e-9) << name << " q " << q << " qd " << qd;
          EXPECT_TRUE(inv.feasible);
        }
      }
    }
  }
  // At ωmax no activation changes the torque.
  const TorqueMuscle mu = hip_extensor();
  EXPECT_FALSE(mu.activation_for_torque(-100, 0.9, -mu.params().omega_max * 1.1).valid);
}

TEST(TorqueMuscle, SignConventionsOfFlexorsAndExtensors) {
  // Anderson angles: hip flexion positive. An extensor pulls towards extension.
  const TorqueMuscle ext = hip_extensor();
  const TorqueMuscle flex(muscle_from_data_set("anderson2007", "hip_flexion", 80, 1.8));
  EXPECT_EQ(ext.params().torque_sign, -1);
  EXPECT_EQ(flex.params().torque_sign, 1);
  EXPECT_LT(ext.evaluate(0.9, 0, 1).joint_torque, 0);
  EXPECT_GT(flex.evaluate(-0.2, 0, 1).joint_torque, 0);
  // Concentric (extending, q̇ < 0) is weaker than isometric, eccentric stronger.
  const double iso = ext.evaluate(0.9, 0, 1).joint_torque;
  EXPECT_GT(ext.evaluate(0.9, -3, 1).joint_torque, iso);
  EXPECT_LT(ext.evaluate(0.9, 3, 1).joint_torque, iso);
  EXPECT_GT(ext.evaluate(0.9, -3, 1).omega_norm, 0);  // concentric = positive ωn
  // Passive: the extensor resists flexion, the flexor resists extension.
  EXPECT_LT(ext.evaluate(1.6, 0, 0).joint_torque, -1.0);
  EXPECT_NEAR(ext.evaluate(-0.5, 0, 0).joint_torque, 0.0, 1e-9);
  EXPECT_GT(flex.evaluate(-0.6, 0, 0).joint_torque, 1.0);
  // Flipping the angle sign mirrors the fiber angle: θf = −(q − q0).
  TorqueMuscleParams p = ext.params();
  p.angle_sign = -1;
  p.angle_offset = 0.1;
  const TorqueMuscle mirrored(p);
  EXPECT_NEAR(mirrored.evaluate(0.1 - 0.9, 0, 1).joint_torque, iso, 1e-9);
  // Flipping the torque sign flips the torque and what counts as concentric.
  p = ext.params();
  p.torque_sign = 1;
  const TorqueMuscle flipped(p);
  EXPECT_NEAR(flipped.evaluate(0.9, 3, 1).joint_torque, -ext.evaluate(0.9, -3, 1).joint_torque, 1e-9);
}

TEST(TorqueMuscle, BadParameterSetsAreRejectedWithClearErrors) {
  auto message = [](TorqueMuscleParams p) {
    try {
      TorqueMuscle m(p);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  TorqueMuscleParams p = muscle_from_data_set("gymnast", "hip_flexion", 0, 0);
  p.name = "hip_flexion_r.flexor";
  TorqueMuscleParams bad = p;
  bad.tau_iso = -10;
  EXPECT_NE(message(bad).find("'hip_flexion_r.flexor': tau_iso = -10"), std::string::npos) << message(bad);
  bad = p;
  bad.omega_max = 0;
  EXPECT_NE(message(bad).find("omega_max = 0"), std::string::npos) << message(bad);
  bad = p;
  bad.passive_theta_one = bad.passive_theta_zero;
  EXPECT_NE(message(bad).find("passive angles are inconsistent"), std::string::npos) << message(bad);
  bad = p;
  bad.tv_half = 0.6;
  EXPECT_NE(message(bad).find("tv_half"), std::string::npos);
  bad = p;
  bad.torque_sign = 0;
  EXPECT_NE(message(bad).find("torque_sign"), std::string::npos);
  bad = p;
  bad.active_width = -1;
  EXPECT_NE(message(bad).find("sigma"), std::string::npos);
  EXPECT_EQ(message(p), "");
  EXPECT_THROW(muscle_from_data_set("anderson2007", "hip_extension", -70, 1.7), InputError);
  EXPECT_THROW(muscle_from_data_set("anderson2007", "shoulder_extension", 70, 1.7), InputError);
  EXPECT_THROW(muscle_from_data_set("anderson2008", "hip_extension", 70, 1.7), InputError);
}

}  // namespace
}  // namespace bodytwin
