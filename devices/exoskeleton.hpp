#pragma once
/// \file
/// Parametrised exoskeleton models added to a (reduced) human model for
/// optimal control: every design value is fixed or a global OCP parameter.
///
/// Parts (all on the human model's bodies and DoFs; SI units, body frames):
/// - `ExoSegment`: a rigid exo part (mass, centre of mass, inertia) strapped to
///   a human body at an attachment position (a design value per axis: the
///   size parameters). Rigid attachment: its inertia is added to that body.
/// - `ExoSpring`: a torsional spring–damper across a chain of parallel hinge
///   DoFs (a back support spans hip and lumbar: thigh to trunk). Its angle is
///   θ = Σ q_i over the spanned DoFs and it applies
///       τ = −(preload + k·(θ − θ0)) − d·θ̇        [N·m]
///   to each spanned DoF (a moment between the first and the last segment of
///   a planar chain acts on every joint in between with the same value).
///   preload [N·m] is the torque at the rest angle θ0 [rad], k [N·m/rad] ≥ 0,
///   d [N·m·s/rad] ≥ 0.
/// - `ExoActuator`: a motor across spanned DoFs like a spring, driven by one
///   OCP control u [N·m] with |u| ≤ torque_max and |u·θ̇| ≤ power_max [W]
///   (a path constraint).
///
/// - `ExoCuff`: makes one segment's attachment compliant (a strap on soft
///   tissue): three extra DoFs between the human body and the segment (see
///   the struct) with a spring–damper on each (dynamic, after add_cuff_dofs),
///   or — without those DoFs — a quasi-static strap whose deflection the task
///   computes from the segment's equilibrium (predict/lifting.hpp).
///
/// Interaction (the comfort question): the wrench the exo applies to the
/// human at segment s's attachment point is
///   F = (spring/actuator moments on the segment) − (m_s (a_c − g), Ḣ_c)
/// i.e. the device's own load plus the moments it transmits, with the
/// segment's own motion: that of its human body (rigid) or of its cuff's last
/// DoF (compliant); see `interaction_wrenches`, and
/// tests/ocp/test_exoskeleton.cpp, which checks that the human equations with
/// these wrenches as external forces reproduce the coupled equations.

#include <array>
#include <string>
#include <vector>

#include "model/data.hpp"
#include "model/dynamics_common.hpp"
#include "model/kinematics.hpp"
#include "model/model.hpp"
#include "ocp/design_value.hpp"
#include "ocp/problem.hpp"

namespace bodytwin::devices {

using ocp::DesignValue;
using ocp::kInf;
using ocp::Problem;

struct ExoSegment {
  std::string name;
  int body = -1;                                          ///< human body it is strapped to
  std::array<DesignValue, 3> attachment;                  ///< [m] segment origin in the body frame
  double mass = 0;                                        ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          ///< [m] in the segment frame (axes = body axes)
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  ///< [kg·m²] about the com
};

struct ExoSpring {
  std::string name;
  std::vector<int> dofs;                           ///< spanned human DoFs (parallel hinges of one chain)
  DesignValue stiffness = DesignValue::fixed(0);   ///< k [N·m/rad]
  DesignValue rest_angle = DesignValue::fixed(0);  ///< θ0 [rad]
  DesignValue preload = DesignValue::fixed(0);     ///< [N·m] at θ0
  DesignValue damping = DesignValue::fixed(0);     ///< d [N·m·s/rad]
  int body = -1;  ///< body that receives the moment (the last spanned DoF's), for interaction output
  /// Segments that pass the moment on to the human, for interaction output:
  /// `segment` receives +τ about the last spanned DoF's axis (-1: the first
  /// segment on `body`), `reaction_segment` the opposite moment (-1: none, the
  /// other end is not a segment of the device, e.g. the pelvis).
  int segment = -1, reaction_segment = -1;
  /// Clutch: engaged only while this human body is on the ground (a task
  /// knows its stages' contacts, see Exoskeleton::engaged); -1 = always engaged.
  int clutch_body = -1;
  /// Name its design values take ("<group>.stiffness"); parts with the same
  /// group share them (one design for both sides of a symmetric device).
  /// Empty: the spring's own name.
  std::string group;
};

struct ExoActuator {
  std::string name;
  std::vector<int> dofs;
  double torque_max = 0;    ///< [N·m]
  double power_max = kInf;  ///< [W]
  int control = -1;         ///< OCP control index once added to a problem
  int body = -1;
  int segment = -1, reaction_segment = -1;  ///< as ExoSpring's
};

/// Compliant cuff (strap) of one segment: instead of rigidly, the segment sits
/// on its human body through three DoFs that add_cuff_dofs appends to the
/// model (after the human's, so the human's indices stay): slide δx, δz [m]
/// along the body's x and z axes from the attachment point, then tilt δθ
/// [rad] about the body's y axis (the sagittal plane of a hinge-about-y
/// chain). The strap pushes back on each with
///     f = −k δ − d δ̇   (k, d translational for δx, δz; rotational for δθ).
/// The segment's inertia moves to the tilt body (its frame is the attachment
/// frame when δ = 0); a spring or actuator pushing on the segment must then
/// span the tilt DoF too, as its last DoF (its moment acts on the segment).
/// A cuff whose DoFs were not added (dofs = -1) is quasi-static: the segment
/// rides on its body (segment_carrier is the body, its inertia there),
/// add_exo_torques skips it, and the task that made it supplies the strap's
/// deflection and the spring torque in series with it (interaction_wrenches
/// would credit the spring as if rigid: predict/lifting.cpp uses the frame alone).
/// Damping has no effect on a quasi-static cuff (no deflection rates).
struct ExoCuff {
  std::string name;
  int segment = -1;                               ///< index into Exoskeleton::segments (its attachment must be fixed)
  DesignValue stiffness = DesignValue::fixed(0);  ///< k [N/m] along body x and z, > 0
  DesignValue damping = DesignValue::fixed(0);    ///< d [N·s/m], >= 0
  DesignValue rotational_stiffness = DesignValue::fixed(0);  ///< [N·m/rad] about body y, > 0
  DesignValue rotational_damping = DesignValue::fixed(0);    ///< [N·m·s/rad], >= 0
  std::array<int, 3> dofs{-1, -1, -1};                       ///< δx, δz, δθ in the model (set by add_cuff_dofs)
};

struct Exoskeleton {
  std::string name;  ///< the devices it is made of, "+"-joined (e.g. "back-spring")
  std::vector<ExoSegment> segments;
  std::vector<ExoSpring> springs;
  std::vector<ExoActuator> actuators;
  std::vector<ExoCuff> cuffs;

  bool empty() const { return segments.empty() && springs.empty() && actuators.empty() && cuffs.empty(); }
  /// Assigns parameter indices to the free design values, appending their
  /// names ("<part or group>.<value>") and bounds to the problem
  /// (ocp::add_design_parameter: one parameter per name, so a group shares
  /// it), and the actuator controls to `problem.control_names`. Returns the
  /// number of parameters added.
  int add_to_problem(Problem& problem);
  /// Free design values with names, for reports: {name, DesignValue}.
  std::vector<std::pair<std::string, const DesignValue*>> design_values() const;
  /// Throws ModelError naming the part with a bad body/DoF index or negative mass.
  void validate(const Model& human) const;
  /// The device as it acts while the bodies in `on_ground` are in contact:
  /// without the springs whose clutch body is not among them.
  Exoskeleton engaged(const std::vector<int>& on_ground) const;
};

/// Sets the actuators' entries of a stage's control bounds (size nu, after
/// add_to_problem) to [−torque_max, torque_max] [N·m].
void actuator_control_bounds(const Exoskeleton& exo, std::vector<double>& lower, std::vector<double>& upper);

/// Spatial inertia of segment s in its body's frame for the parameters p.
template <typename T>
SpatialInertia<T> segment_inertia(const ExoSegment& s, const T* p) {
  const Vec3<T> r(s.attachment[0].get(p), s.attachment[1].get(p), s.attachment[2].get(p));
  return SpatialInertia<T>::from_com(T(s.mass), r + s.com.cast<T>(), s.inertia_com.cast<T>());
}

/// The body whose motion segment k follows: its cuff's tilt body if it has a
/// compliant cuff (once add_cuff_dofs ran), else the human body it is strapped to.
int segment_carrier(const Exoskeleton& exo, size_t k);

/// Appends the three DoFs of every cuff (bodies and DoFs "<cuff>_dx",
/// "<cuff>_dz", "<cuff>_dtheta", no inertia of their own) to `model` and
/// records them in ExoCuff::dofs. Call once, before add_to_problem; base
/// inertias for apply_segment_inertias are then those of the extended model.
/// Throws ModelError for a bad cuff (see validate). Returns the DoFs added.
int add_cuff_dofs(Exoskeleton& exo, Model& model);

/// Sets model.I = base + exo segment inertias (on the human body, or on the
/// cuff's tilt body for a compliant cuff).
template <typename T>
void apply_segment_inertias(const Exoskeleton& exo, const std::vector<SpatialInertia<T>>& base, const T* p,
                            ModelTpl<T>& model) {
  model.I = base;
  for (size_t k = 0; k < exo.segments.size(); ++k) {
    const ExoSegment& s = exo.segments[k];
    const int carrier = segment_carrier(exo, k);
    if (carrier == s.body)
      model.I[s.body] += segment_inertia(s, p);
    else  // the tilt body's frame is the attachment frame
      model.I[carrier] += SpatialInertia<T>::from_com(T(s.mass), s.com.cast<T>(), s.inertia_com.cast<T>());
  }
}

/// Spring angle θ = Σ q_i and rate over the spanned DoFs.
template <typename T, typename V>
T span_sum(const std::vector<int>& dofs, const V& q) {
  T s(0);
  for (int i : dofs) s += q[i];
  return s;
}

template <typename T>
T spring_torque(const ExoSpring& sp, const T* p, const T& theta, const T& theta_dot) {
  return -(sp.preload.get(p) + sp.stiffness.get(p) * (theta - sp.rest_angle.get(p))) - sp.damping.get(p) * theta_dot;
}

/// Adds the springs' and actuators' generalized forces to tau (size nv).
/// `u` are the OCP controls (actuator torques at ExoActuator::control).
template <typename T, typename V>
void add_exo_torques(const Exoskeleton& exo, const T* p, const T* u, const V& q, const V& qd, VecX<T>& tau) {
  for (const auto& sp : exo.springs) {
    const T t = spring_torque(sp, p, span_sum<T>(sp.dofs, q), span_sum<T>(sp.dofs, qd));
    for (int i : sp.dofs) tau[i] += t;
  }
  for (const auto& a : exo.actuators)
    for (int i : a.dofs) tau[i] += u[a.control];
  for (const auto& c : exo.cuffs) {
    if (c.dofs[0] < 0) continue;  // quasi-static: no DoFs to load
    const T k = c.stiffness.get(p), d = c.damping.get(p);
    const T kr = c.rotational_stiffness.get(p), dr = c.rotational_damping.get(p);
    for (int j = 0; j < 3; ++j) {
      const int i = c.dofs[j];
      tau[i] -= (j < 2 ? k : kr) * q[i] + (j < 2 ? d : dr) * qd[i];
    }
  }
}

/// The power limit of each actuator with a finite power_max, as a path
/// constraint every stage of a task adds: τ·θ̇ ∈ [−power_max, power_max] [W]
/// (θ̇ the sum of the spanned DoFs' rates, states at `rate_offset` + DoF).
/// Empty without such an actuator.
ocp::PathConstraint actuator_power_limits(const Exoskeleton& exo, int rate_offset);

/// Interaction wrench of each segment on the human body it is strapped to:
/// [moment; force] in world coordinates about the world origin (the f_ext
/// convention of model/dynamics_common.hpp) [N·m; N]. `data` must hold
/// forward_kinematics(human, data, q, qd, qdd) of the human model (with the
/// cuff DoFs if there are cuffs; body-frame v and a). The moments of springs
/// and actuators go to their `segment` (by default the first segment on their
/// `body`; validate() requires one) and, opposite, to their
/// `reaction_segment`. With a compliant cuff this is the strap's wrench on the human.
std::vector<Vec6<double>> interaction_wrenches(const Exoskeleton& exo, const Model& human, const DataTpl<double>& data,
                                               const double* p, const double* u, const VecX<double>& q,
                                               const VecX<double>& qd);
/// The same wrench about the world point `point` [m].
Vec6<double> wrench_about(const Vec6<double>& w_origin, const Eigen::Vector3d& point);
/// World position [m] of segment s's attachment point.
Eigen::Vector3d attachment_position(const ExoSegment& s, const DataTpl<double>& data, const double* p);

}  // namespace bodytwin::devices
