// Exoskeleton parts (devices/exoskeleton.hpp) and the sagittal reduction of the
// 39-DoF body (ocp/reduced_model.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "devices/exoskeleton.hpp"
#include "model/aba.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"
#include "model/rnea.hpp"
#include "ocp/reduced_model.hpp"

namespace bodytwin::devices {
using namespace ocp;
namespace {

TEST(OcpReducedModel, LockedPosesAndTorquesMatchTheFullModel) {
  const Model full = build_fullbody_model(generic_dimensions(1.73, 81.68));
  ReduceOptions ro;
  ro.keep = {"root_tilt", "lumbar_flexion", "shoulder_flexion_r", "elbow_flexion_r"};
  ro.locked_values = {{"thoracic_flexion", 0.2}, {"hip_flexion_l", 0.4}, {"root_tz", 0.9}};
  const ReducedModel red = reduce_model(full, ro);
  const Model& m = red.model;
  ASSERT_EQ(m.nv(), 4);
  EXPECT_NEAR(m.total_mass(), full.total_mass(),
              1e-9);  // nothing removed, nothing welded to the world but the root translations (massless)

  Eigen::VectorXd qf = Eigen::VectorXd::Zero(full.nv()), qr(4);
  qr << 0.7, 0.3, 1.1, 0.4;
  for (const auto& [name, v] : ro.locked_values) qf[full.require_dof(name)] = v;
  for (int i = 0; i < 4; ++i) qf[full.require_dof(m.dof_name[i])] = qr[i];
  Data df(full), dr(m);
  forward_kinematics(full, df, qf);
  forward_kinematics(m, dr, qr);
  const int hand = full.require_body("hand_r");
  const Eigen::Vector3d p(0.01, -0.02, -0.05);
  EXPECT_LT((point_position(df, hand, p) - point_position(dr, red.anchor[hand], red.point_in_anchor(hand, p))).norm(),
            1e-12);
  // Static torques: the kept joints carry the same gravity load in both models.
  const Eigen::VectorXd tf = rnea(full, df, qf, Eigen::VectorXd::Zero(full.nv()), Eigen::VectorXd::Zero(full.nv()));
  const Eigen::VectorXd tr = rnea(m, dr, qr, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(tr[i], tf[full.require_dof(m.dof_name[i])], 1e-9) << m.dof_name[i];

  ReduceOptions bad = ro;
  bad.remove_bodies = {full.body_name[full.require_dof("shoulder_flexion_r")]};
  EXPECT_THROW(reduce_model(full, bad), ModelError);  // a kept DoF inside a removed subtree
  bad = ro;
  bad.keep.push_back("no_such_dof");
  EXPECT_THROW(reduce_model(full, bad), ModelError);
}

Model two_link() {
  Model m;
  const Mat3<double> I = Mat3<double>::Identity() * 0.01;
  m.add_body(-1, Transform<double>(), JointType::Revolute, Vec3<double>(0, 1, 0),
             SpatialInertia<double>::from_com(3.0, Vec3<double>(0, 0, 0.2), I), "a", "qa");
  m.add_body(0, Transform<double>::translation(Vec3<double>(0, 0, 0.4)), JointType::Revolute, Vec3<double>(0, 1, 0),
             SpatialInertia<double>::from_com(2.0, Vec3<double>(0, 0, 0.2), I), "b", "qb");
  return m;
}

TEST(OcpExoskeleton, SpringTorqueParametersAndInteractionBalance) {
  const Model human = two_link();
  Exoskeleton exo;
  exo.name = "test";
  ExoSegment seg;
  seg.name = "plate";
  seg.body = 1;
  seg.attachment = {DesignValue::free(-0.1, -0.2, 0.0), DesignValue::fixed(0), DesignValue::fixed(0.1)};
  seg.mass = 1.5;
  seg.inertia_com = Mat3<double>::Identity() * 0.02;
  exo.segments.push_back(seg);
  ExoSpring sp;
  sp.name = "spring";
  sp.dofs = {0, 1};
  sp.body = 1;
  sp.stiffness = DesignValue::free(50, 0, 100);
  sp.rest_angle = DesignValue::fixed(0.2);
  sp.preload = DesignValue::fixed(3);
  sp.damping = DesignValue::fixed(0.5);
  exo.springs.push_back(sp);
  exo.validate(human);
  Problem pb;
  EXPECT_EQ(exo.add_to_problem(pb), 2);
  EXPECT_EQ(pb.parameter_names, (std::vector<std::string>{"plate.attachment_x", "spring.stiffness"}));
  EXPECT_EQ(pb.p_lower, (std::vector<double>{-0.2, 0}));

  const double p[2] = {-0.05, 80};
  // τ = −(preload + k(θ − θ0)) − d θ̇ with θ = qa + qb.
  EXPECT_NEAR(spring_torque(exo.springs[0], p, 0.7, 2.0), -(3 + 80 * (0.7 - 0.2)) - 0.5 * 2.0, 1e-12);

  // Coupled equations (human + rigid exo mass + spring) against the human alone
  // with the interaction wrench as an external force: same joint torques.
  Model coupled = human;
  std::vector<SpatialInertia<double>> base = human.I;
  apply_segment_inertias(exo, base, p, coupled);
  EXPECT_NEAR(coupled.total_mass(), 6.5, 1e-12);
  VecX<double> q(2), qd(2), qdd(2), tau_exo = VecX<double>::Zero(2);
  q << 0.4, 0.3;
  qd << 1.0, -0.5;
  qdd << 2.0, 3.0;
  add_exo_torques(exo, p, static_cast<const double*>(nullptr), q, qd, tau_exo);
  Data dc(coupled), dh(human);
  const VecX<double> tau_coupled = rnea(coupled, dc, q, qd, qdd) - tau_exo;  // what the human's muscles supply
  forward_kinematics(human, dh, q, qd, qdd);
  const auto w = interaction_wrenches(exo, human, dh, p, nullptr, q, qd);
  ASSERT_EQ(w.size(), 1u);
  std::vector<Vec6<double>> f_ext(2, Vec6<double>::Zero());
  f_ext[1] = w[0];
  const VecX<double> tau_human = rnea(human, dh, q, qd, qdd, f_ext);
  EXPECT_NEAR(tau_human[0], tau_coupled[0], 1e-9);
  EXPECT_NEAR(tau_human[1], tau_coupled[1], 1e-9);

  Exoskeleton bad = exo;
  bad.segments.clear();
  EXPECT_THROW(bad.validate(human), ModelError);  // the spring has nothing to push on
}

/// A 2 kg plate on link b of two_link through a compliant cuff, and a spring
/// from the world to the plate (spanning both hinges and the cuff's tilt).
Exoskeleton cuffed_plate() {
  Exoskeleton exo;
  exo.name = "cuffed";
  ExoSegment seg;
  seg.name = "plate";
  seg.body = 1;
  seg.attachment = {DesignValue::fixed(-0.1), DesignValue::fixed(0), DesignValue::fixed(0.1)};
  seg.mass = 2.0;
  seg.com = Vec3<double>(-0.02, 0, 0.03);
  seg.inertia_com = Mat3<double>::Identity() * 0.02;
  exo.segments.push_back(seg);
  ExoCuff cuff;
  cuff.name = "strap";
  cuff.segment = 0;
  cuff.stiffness = DesignValue::free(4000, 500, 20000);
  cuff.damping = DesignValue::fixed(40);
  cuff.rotational_stiffness = DesignValue::fixed(150);
  cuff.rotational_damping = DesignValue::fixed(1.5);
  exo.cuffs.push_back(cuff);
  return exo;
}

TEST(OcpExoskeleton, CompliantCuffSagsUnderTheSegmentsWeightAndPassesItOn) {
  const Model human = two_link();
  Exoskeleton exo = cuffed_plate();
  Model m = human;  // human + the cuff's DoFs, no exo inertia yet
  ASSERT_EQ(add_cuff_dofs(exo, m), 3);
  ASSERT_EQ(m.nv(), 5);
  EXPECT_EQ(m.dof_name[4], "strap_dtheta");
  EXPECT_EQ(exo.cuffs[0].dofs, (std::array<int, 3>{2, 3, 4}));
  exo.validate(m);
  Problem pb;
  ASSERT_EQ(exo.add_to_problem(pb), 1);
  EXPECT_EQ(pb.parameter_names[0], "strap.stiffness");
  const double p[1] = {4000};
  Model coupled = m;
  apply_segment_inertias(exo, m.I, p, coupled);
  EXPECT_NEAR(coupled.total_mass(), human.total_mass() + 2.0, 1e-12);

  // Static equilibrium with both hinges upright (body axes = world axes):
  // the plate hangs δz = −m g / k below its attachment, and its weight, at the
  // com r = (−0.02, 0, 0.03) tilted by δθ about y, has the moment
  // m g (r_x cos δθ + r_z sin δθ) about the tilt axis, which k_r δθ balances.
  const double k = p[0], g = 9.81;
  VecX<double> q = VecX<double>::Zero(5), zero = VecX<double>::Zero(5);
  q[3] = -2.0 * g / k;
  for (int it = 0; it < 30; ++it) q[4] = 2.0 * g * (-0.02 * std::cos(q[4]) + 0.03 * std::sin(q[4])) / 150.0;
  EXPECT_LT(q[4], -0.002);
  Data dc(coupled), dh(m);
  VecX<double> tau_exo = VecX<double>::Zero(5);
  add_exo_torques(exo, p, static_cast<const double*>(nullptr), q, zero, tau_exo);
  const VecX<double> need = rnea(coupled, dc, q, zero, zero);
  for (int i = 2; i < 5; ++i) EXPECT_NEAR(need[i], tau_exo[i], 1e-9) << m.dof_name[i];  // the strap holds the plate
  // ... and the human feels the plate's weight at the attachment (no spring here).
  forward_kinematics(m, dh, q, zero, zero);
  const Vec6<double> w = interaction_wrenches(exo, m, dh, p, nullptr, q, zero)[0];
  EXPECT_NEAR(w[5], -2.0 * g, 1e-9);
  EXPECT_NEAR(w[3], 0.0, 1e-12);

  // Dynamics: the coupled model's accelerations, driven by muscle torques on
  // the hinges and a spring from the world to the plate, are reproduced by the
  // human (cuff DoFs massless) loaded only by the strap's interaction wrench.
  ExoSpring sp;
  sp.name = "spring";
  sp.dofs = {0, 1, 4};
  sp.body = 1;
  sp.stiffness = DesignValue::fixed(30);
  sp.rest_angle = DesignValue::fixed(0.1);
  sp.damping = DesignValue::fixed(0.4);
  exo.springs.push_back(sp);
  exo.validate(m);
  VecX<double> qd(5), tau = VecX<double>::Zero(5);
  q << 0.4, 0.3, 0.004, -0.006, 0.02;
  qd << 1.0, -0.5, 0.05, 0.02, -0.3;
  tau[0] = 12.0;
  tau[1] = -4.0;  // muscles
  add_exo_torques(exo, p, static_cast<const double*>(nullptr), q, qd, tau);
  const VecX<double> qdd = aba(coupled, dc, q, qd, tau);
  forward_kinematics(m, dh, q, qd, qdd);
  std::vector<Vec6<double>> f_ext(5, Vec6<double>::Zero());
  f_ext[1] = interaction_wrenches(exo, m, dh, p, nullptr, q, qd)[0];
  const VecX<double> tau_human = rnea(m, dh, q, qd, qdd, f_ext);
  EXPECT_NEAR(tau_human[0], 12.0, 1e-9);
  EXPECT_NEAR(tau_human[1], -4.0, 1e-9);

  Exoskeleton bad = cuffed_plate();
  bad.segments[0].attachment[0] = DesignValue::free(-0.1, -0.2, 0);
  EXPECT_THROW(bad.validate(human), ModelError);  // a cuff needs a fixed attachment
  bad = cuffed_plate();
  bad.cuffs[0].stiffness = DesignValue::free(4000, 0, 20000);
  EXPECT_THROW(bad.validate(human), ModelError);  // a strap without stiffness lets the plate drift
  bad = cuffed_plate();
  bad.cuffs[0].segment = 3;
  EXPECT_THROW(bad.validate(human), ModelError);
}

}  // namespace
}  // namespace bodytwin::devices
