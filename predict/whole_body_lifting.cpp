#include "predict/whole_body_lifting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"
#include "devices/device_outputs.hpp"
#include "model/constrained_dynamics.hpp"
#include "model/kinematics.hpp"
#include "model/rnea.hpp"
#include "predict/grip_on_handle.hpp"

namespace bodytwin::predict {

using namespace devices;
using namespace ocp;

namespace {

constexpr int kHinges = 9;
constexpr int kRoot = 3;  ///< root_tx, root_tz, root_tilt: the model's DoFs 0–2, set by the feet
constexpr int kDofs = kRoot + kHinges;
constexpr int kStates = 2 * kHinges;  ///< x = [q; q̇] of the hinges (model DoFs 3–11, in model order)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Hinges of the lumped left/right limbs (the others are the spine's).
/// Weight of a motor's (τ/τ_max)² in the effort, beside the muscles' a²: small
/// (a motor at its limit costs what a muscle at 3 % activation does), so the
/// optimum is the muscles' as the study's, but unique (without it a motor's
/// torque is free wherever it does not change the activations).
constexpr double kMotorWeight = 1e-3;
constexpr bool kLumped[kHinges] = {true, true, true, false, false, false, true, true, true};

/// Foot flat: heel x, heel z, toe z held at their upright positions (world).
template <typename T>
std::vector<ConstraintTpl<T>> foot_set(const WholeBodyLifter& b, const Eigen::Vector3d& heel0,
                                       const Eigen::Vector3d& toe0) {
  return {
      point_constraint<T>("heel", b.foot_body, Vec3<T>(b.heel.cast<T>()), Vec3<T>(heel0.cast<T>()),
                          {Vec3<T>::UnitX(), Vec3<T>::UnitZ()}),
      point_constraint<T>("toe", b.foot_body, Vec3<T>(b.toe.cast<T>()), Vec3<T>(toe0.cast<T>()), {Vec3<T>::UnitZ()})};
}

template <typename T>
struct BodyWork {
  BodyWork(const ModelTpl<T>& m, std::vector<ConstraintTpl<T>> c)
      : model(m), data(model), set(std::move(c)), q(m.nv()), qd(m.nv()), tau(m.nv()), x_full(2 * m.nv()) {
    // In a vector: moving the workspace must not copy the Eigen factorisations,
    // whose `m_info` is uninitialised until the first compute() (UBSan: invalid enum load).
    cds.reserve(1);
    cds.emplace_back(model, set);
  }
  ConstraintDataTpl<T>& cd() { return cds[0]; }
  ModelTpl<T> model;
  DataTpl<T> data;
  std::vector<ConstraintTpl<T>> set;
  std::vector<ConstraintDataTpl<T>> cds;
  VecX<T> q, qd, tau;
  VecX<T> x_full;                                      ///< [q; q̇] of all 12 DoFs
  std::array<std::vector<SpatialInertia<T>>, 2> base;  ///< human inertias without / with the box
};

/// The held foot pose and where the pelvis is at root = 0 (close_loop).
struct FootHold {
  Eigen::Matrix3d R;         ///< foot axes in world (upright, q = 0)
  Eigen::Vector3d p;         ///< [m] foot origin in world (upright)
  Eigen::Vector3d pelvis0;   ///< [m] pelvis origin in world at root_tx = root_tz = root_tilt = 0
  double tilt_axis_y = 1.0;  ///< y component of root_tilt's axis (±1: a pitch)
};

struct BodyShared {
  WholeBodyLifter body;
  Exoskeleton exo;
  Eigen::Vector3d heel0, toe0;  ///< [m, world] held contact points
  Eigen::Vector3d handle;       ///< [m, world]
  double friction = 0.8;
  FootHold hold;
  PerScalar<BodyWork> work;
  template <typename T>
  void load_positions(BodyWork<T>& w, const T* x) const;  ///< for GripOnHandle
};

/// The feet close the kinematic loop: with the hinge angles (and rates) in
/// w.q (w.qd), sets the root's three coordinates (and rates) that keep the
/// foot at its held pose (coordinate partitioning, Wehage & Haug 1982: the
/// hinges are the independent coordinates, the root the dependent ones). So
/// the states are only the hinges', every state has the feet exactly on
/// their points, and no constraint drifts (no Baumgarte term is needed).
/// Closed form (planar chain): at root = 0 the pelvis is unrotated at
/// pelvis0, so the foot's pose there is its pose relative to the pelvis; the
/// pelvis pose is the held foot pose times its inverse. The rates: with the
/// root's at 0 the foot moves with the hinges' spatial velocity V (world,
/// [ω; v] at the origin); the root's prismatic x, z (along world x, z) and
/// the tilt about the pelvis origin p ([a; p × a]) must cancel it. Leaves
/// w.data's kinematics at root = 0 (its callers' dynamics run their own).
template <typename T>
void close_loop(const BodyShared& s, BodyWork<T>& w, bool rates) {
  using std::atan2;
  const WholeBodyLifter& b = s.body;
  const FootHold& h = s.hold;
  for (int i = 0; i < kRoot; ++i) w.q[i] = w.qd[i] = T(0);
  forward_kinematics(w.model, w.data, w.q);
  const Transform<T>& X = w.data.X_0[b.foot_body];
  const Mat3<T> R = h.R.cast<T>() * X.E;  // held foot axes × (foot axes in the pelvis)ᵀ
  const Vec3<T> p = h.p.cast<T>() - R * (X.r - h.pelvis0.cast<T>());
  w.q[b.root_pitch] = T(h.tilt_axis_y) * atan2(R(0, 2), R(0, 0));  // R = R_y(tilt)
  w.q[b.root_x] = p.x() - T(h.pelvis0.x());
  w.q[b.root_z] = p.z() - T(h.pelvis0.z());
  if (!rates) return;
  forward_kinematics(w.model, w.data, w.q, w.qd);  // root rates 0: the foot moves with the hinges
  const Vec6<T> V = w.data.X_0[b.foot_body].apply_inverse(w.data.v[b.foot_body]);  // world, at the origin
  const T tilt_rate = -V[1] / T(h.tilt_axis_y);
  w.qd[b.root_pitch] = tilt_rate;
  // p × a with a = (0, a_y, 0): (−a_y p_z, 0, a_y p_x).
  w.qd[b.root_x] = -(V[3] - tilt_rate * T(h.tilt_axis_y) * p.z());
  w.qd[b.root_z] = -(V[5] + tilt_rate * T(h.tilt_axis_y) * p.x());
}

/// The hinges' angles (and rates) from the state, then close_loop.
template <typename T>
void load_hinges(const BodyShared& s, BodyWork<T>& w, const T* x, bool rates) {
  for (int j = 0; j < kHinges; ++j) {
    w.q[kRoot + j] = x[j];
    w.qd[kRoot + j] = rates ? x[kHinges + j] : T(0);
  }
  close_loop(s, w, rates);
}

template <typename T>
void BodyShared::load_positions(BodyWork<T>& w, const T* x) const {
  load_hinges(*this, w, x, false);
}

/// Constrained forward dynamics of the loaded state; false where it has none
/// (a diverged trial point of the integration: the mass matrix of huge
/// coordinates is not numerically positive definite), for the caller to
/// report NaN, which the integrator treats as a failed evaluation.
template <typename T>
bool accelerations(const BodyShared& s, BodyWork<T>& w) {
  try {
    constrained_forward_dynamics(w.model, w.data, w.cd(), w.set, w.q, w.qd, w.tau);
    return true;
  } catch (const NumericalError&) {
    return false;
  }
}

/// Loads q, q̇ (load_hinges) and the muscle generalized forces (and the
/// device's with `with_exo`). False for a non-finite state or control.
template <typename T>
bool load_state(const BodyShared& s, BodyWork<T>& w, int box, const T* x, const T* u, const T* p, bool with_exo) {
  for (int i = 0; i < kStates; ++i)
    if (!std::isfinite(scalar_value(x[i]))) return false;
  apply_segment_inertias(s.exo, w.base[box], p, w.model);
  load_hinges(s, w, x, true);
  w.x_full << w.q, w.qd;
  if (!load_driven_state(s.body.drives, s.body.muscles, kDofs, w.x_full.data(), u, p, w.q, w.qd, w.tau)) return false;
  if (with_exo) add_exo_torques(s.exo, p, u, w.q, w.qd, w.tau);
  return true;
}

struct BodyOde {
  std::shared_ptr<BodyShared> s;
  int box = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* xdot) const {
    BodyWork<T>& w = s->work.template get<T>();
    if (!load_state(*s, w, box, x, u, p, true) || !accelerations(*s, w)) {
      for (int i = 0; i < kStates; ++i) xdot[i] = T(kNaN);
      return;
    }
    for (int j = 0; j < kHinges; ++j) {
      xdot[j] = x[kHinges + j];
      xdot[kHinges + j] = w.data.qdd[kRoot + j];
    }
  }
};

/// Heel Fz, toe Fz, μFz − Fx, μFz + Fx (all ≥ 0) [N].
struct FootForces {
  std::shared_ptr<BodyShared> s;
  int box = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* out) const {
    BodyWork<T>& w = s->work.template get<T>();
    if (!load_state(*s, w, box, x, u, p, true) || !accelerations(*s, w)) {
      for (int i = 0; i < 4; ++i) out[i] = T(kNaN);
      return;
    }
    const VecX<T>& l = w.cd().lambda;  // heel x, heel z, toe z: the ground's force on the foot
    const T fn = l[1] + l[2];
    out[0] = l[1];
    out[1] = l[2];
    out[2] = T(s->friction) * fn - l[0];
    out[3] = T(s->friction) * fn + l[0];
  }
};

/// "hip" for "hip_flexion_r", "lumbar" for "lumbar_flexion".
std::string joint_name(const std::string& hinge) { return hinge.substr(0, hinge.find("_flexion")); }

const char* const kSegmentParts[] = {"_fx_N", "_fz_N", "_my_Nm", "_normal_N", "_shear_N"};

std::vector<std::string> output_names(const Exoskeleton& exo) {
  std::vector<std::string> out;
  for (const char* h : whole_body_hinges()) out.push_back(joint_name(h) + "_moment_Nm");
  for (const char* n : {"lumbar_extension_moment_Nm", "grip_x_m", "grip_z_m", "heel_fx_N", "heel_fz_N", "toe_fz_N",
                        "grf_x_N", "grf_z_N", "cop_x_m", "root_tx_m", "root_tz_m", "root_tilt_rad"})
    out.push_back(n);
  for (const auto& name : device_output_names(exo)) out.push_back(name);
  for (const auto& seg : exo.segments)
    for (const char* part : kSegmentParts) out.push_back(seg.name + part);
  return out;
}
constexpr int kHumanOutputs = kHinges + 12;

struct BodyOutputs {
  std::shared_ptr<BodyShared> s;
  int box = 0;
  int dim = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* out) const {
    if constexpr (!std::is_same_v<T, double>) {
      for (int i = 0; i < dim; ++i) out[i] = T(0);
    } else {
      BodyWork<double>& w = s->work.d;
      if (!load_state(*s, w, box, x, u, p, false)) {
        for (int i = 0; i < dim; ++i) out[i] = kNaN;
        return;
      }
      const VecX<double> human = w.tau;
      add_exo_torques(s->exo, p, u, w.q, w.qd, w.tau);
      if (!accelerations(*s, w)) {
        for (int i = 0; i < dim; ++i) out[i] = kNaN;
        return;
      }
      const WholeBodyLifter& b = s->body;
      for (int k = 0; k < kHinges; ++k) out[k] = human[b.hinge[k]];
      out[kHinges] = -human[b.lumbar()];
      const VecX<double> l = w.cd().lambda, qdd = w.data.qdd;
      forward_kinematics(w.model, w.data, w.q, w.qd, qdd);
      const Eigen::Vector3d g = point_position(w.data, b.hand_body, b.grip);
      out[kHinges + 1] = g.x();
      out[kHinges + 2] = g.z();
      out[kHinges + 3] = l[0];
      out[kHinges + 4] = l[1];
      out[kHinges + 5] = l[2];
      out[kHinges + 6] = l[0];
      out[kHinges + 7] = l[1] + l[2];
      out[kHinges + 8] = l[2] * (s->toe0.x() - s->heel0.x()) / (l[1] + l[2]);  // from the heel point
      out[kHinges + 9] = w.q[b.root_x];  // the pelvis, which follows the feet (close_loop)
      out[kHinges + 10] = w.q[b.root_z];
      out[kHinges + 11] = w.q[b.root_pitch];
      double* o = out + kHumanOutputs;
      device_outputs(s->exo, s->exo, p, u, w.q, w.qd, o);
      o += device_output_names(s->exo).size();
      const auto wr = interaction_wrenches(s->exo, w.model, w.data, p, u, w.q, w.qd);
      for (size_t k = 0; k < wr.size(); ++k) {
        const ExoSegment& seg = s->exo.segments[k];
        const Vec6<double> at = wrench_about(wr[k], attachment_position(seg, w.data, p));
        const Eigen::Vector3d f_body = w.data.X_0[seg.body].E * Eigen::Vector3d(at.tail<3>());
        *o++ = at[3];
        *o++ = at[5];
        *o++ = at[1];
        *o++ = f_body.x();
        *o++ = f_body.z();
      }
    }
  }
};

/// The grasp pose of the guess: nearest to a stoop posture (hip 1.0, knee
/// 0.15, lumbar 0.45, thoracic 0.2, shoulder 0.9 rad: bent mostly at the hip,
/// as the study's subjects) with the grip on the handle, the feet flat and
/// the centre of mass over the middle of the foot, where a person balances
/// it (minimum-norm Gauss–Newton steps on the hinges; close_loop places the root).
VecX<double> grasp_pose(BodyWork<double>& w, const BodyShared& s) {
  const WholeBodyLifter& b = s.body;
  w.model.I = w.base[0];
  w.q.setZero();
  const double nominal[kHinges] = {1.0, 0.15, 0.0, 0.45, 0.2, 0.0, 0.9, 0.1, 0.0};
  for (int k = 0; k < kHinges; ++k) w.q[b.hinge[k]] = nominal[k];
  const double balance_x = s.heel0.x() + 0.5 * (s.toe0.x() - s.heel0.x());
  auto residual = [&]() {
    close_loop(s, w, false);
    forward_kinematics(w.model, w.data, w.q);
    const Eigen::Vector3d g = point_position(w.data, b.hand_body, b.grip);
    const Eigen::Vector3d c = center_of_mass(w.model, w.data);
    return Eigen::Vector3d(g.x() - s.handle.x(), g.z() - s.handle.z(), c.x() - balance_x);
  };
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector3d r = residual();
    if (r.norm() < 1e-9) break;
    Eigen::Matrix<double, 3, kHinges> J;
    for (int k = 0; k < kHinges; ++k) {
      const VecX<double> q = w.q;
      w.q[b.hinge[k]] += 1e-6;
      J.col(k) = (residual() - r) / 1e-6;
      w.q = q;
    }
    const Eigen::Matrix<double, kHinges, 1> step = J.transpose() * (J * J.transpose()).ldlt().solve(-r);
    const double scale = std::min(1.0, 0.2 / std::max(1e-12, step.cwiseAbs().maxCoeff()));
    for (int k = 0; k < kHinges; ++k) w.q[b.hinge[k]] += scale * step[k];
  }
  close_loop(s, w, false);
  return w.q;
}

/// Activations that move the body along (q, q̇, q̈) with the feet held: the
/// ground's 3 forces take the root rows of the inverse dynamics, the hinges
/// the rest, each split into its agonist (clamped to [0, 1]).
std::vector<double> path_activations(BodyShared& s, BodyWork<double>& w, int box, const VecX<double>& q,
                                     const VecX<double>& qd, const VecX<double>& qdd, const double* p, int nu) {
  const WholeBodyLifter& b = s.body;
  std::vector<double> x(kStates, 0.0), u(nu, 0.0);
  for (int j = 0; j < kHinges; ++j) {
    x[j] = q[kRoot + j];
    x[kHinges + j] = qd[kRoot + j];
  }
  load_state(s, w, box, x.data(), u.data(), p, true);  // muscle torques at zero activation, exo torques
  const VecX<double> tau0 = w.tau;
  const VecX<double> need_all = rnea(w.model, w.data, w.q, w.qd, qdd) - tau0;  // muscles + ground
  accelerations(s, w);                                                         // fills the constraint Jacobian G
  const MatX<double>& G = w.cd().G;
  const std::array<int, 3> root{b.root_x, b.root_z, b.root_pitch};
  Eigen::Matrix3d Gr;
  Eigen::Vector3d gr;
  for (int j = 0; j < 3; ++j) {
    gr[j] = need_all[root[j]];
    for (int r = 0; r < 3; ++r) Gr(r, j) = G(r, root[j]);
  }
  const Eigen::Vector3d lambda = Gr.transpose().colPivHouseholderQr().solve(gr);
  const VecX<double> need = need_all - G.transpose() * lambda;
  for (size_t m = 0; m < b.drives.size(); ++m) {
    const MuscleDrive& d = b.drives[m];
    const TorqueMuscle& mu = b.muscles.muscles[d.muscle];
    const double full =
        d.gain * (mu.joint_torque(q[d.dof], qd[d.dof], 1.0) - mu.joint_torque(q[d.dof], qd[d.dof], 0.0));
    u[m] = std::clamp(need[d.dof] / full, 0.0, 1.0);
  }
  return u;
}

/// Initial guess: a smooth joint-space path upright → grasp pose (bend),
/// held (pause), back (lift), the root placing the feet on their points at
/// every sample (close_loop), velocities and accelerations by finite differences, and
/// the activations of that motion (path_activations): close to a trajectory
/// of the dynamics, so the shooting intervals start near continuity.
void body_guess(BodyShared& s, const WholeBodyLiftingOptions& o, int nu, InitialGuess& guess) {
  BodyWork<double>& w = s.work.d;
  const VecX<double> grasp = grasp_pose(w, s);
  const int per_stage = 10;
  const std::vector<double> p = guess.parameters;
  const double* pp = p.empty() ? nullptr : p.data();
  auto pose = [&](int stage, double r) {
    r = std::clamp(r, 0.0, 1.0);
    const double f = stage == 0 ? r * r * (3 - 2 * r) : stage == 1 ? 1.0 : 1 - r * r * (3 - 2 * r);
    w.q = f * grasp;
    close_loop(s, w, false);
    return VecX<double>(w.q);
  };
  double t0 = 0;
  for (int k = 0; k < 3; ++k) {
    const double T = o.lifting.durations[k], h = 1e-3;
    for (int j = k == 0 ? 0 : 1; j <= per_stage; ++j) {
      const double r = static_cast<double>(j) / per_stage;
      const VecX<double> q = pose(k, r), qa = pose(k, r - h), qb = pose(k, r + h);
      // One-sided at the stage ends (the smoothstep has zero slope there).
      const VecX<double> qd = (qb - qa) / ((std::min(1.0, r + h) - std::max(0.0, r - h)) * T);
      const VecX<double> qdd =
          j == 0 || j == per_stage ? VecX<double>::Zero(kDofs) : VecX<double>((qb - 2 * q + qa) / (h * h * T * T));
      std::vector<double> x(kStates);
      for (int j = 0; j < kHinges; ++j) {
        x[j] = q[kRoot + j];
        x[kHinges + j] = qd[kRoot + j];
      }
      guess.sample_time.push_back(t0 + r * T);
      guess.sample_states.push_back(x);
      guess.sample_controls.push_back(path_activations(s, w, k == 2 ? 1 : 0, q, qd, qdd, pp, nu));
    }
    t0 += T;
  }
}

}  // namespace

const std::array<const char*, 9>& whole_body_hinges() {
  static const std::array<const char*, 9> names = {"hip_flexion_r",      "knee_flexion_r",   "ankle_flexion_r",
                                                   "lumbar_flexion",     "thoracic_flexion", "neck_flexion",
                                                   "shoulder_flexion_r", "elbow_flexion_r",  "wrist_flexion_r"};
  return names;
}

const std::vector<std::string>& whole_body_lifting_dofs() {
  static const std::vector<std::string> dofs = [] {
    std::vector<std::string> d = {"root_tx", "root_tz", "root_tilt"};
    for (const char* h : whole_body_hinges()) d.push_back(devices::lumped_name(h));
    return d;
  }();
  return dofs;
}

WholeBodyLifter make_whole_body_lifter(const Model& subject, const MuscleSet& set) {
  ReduceOptions ro;
  ro.keep = {"root_tx", "root_tz", "root_tilt"};
  for (const char* h : whole_body_hinges()) ro.keep.push_back(h);
  for (const char* dof : {"hip_flexion_l", "shoulder_flexion_l"})
    ro.remove_bodies.push_back(subject.body_name[subject.require_dof(dof)]);
  WholeBodyLifter out;
  out.reduced = reduce_model(subject, ro);
  Model& m = out.reduced.model;
  out.root_x = m.require_dof("root_tx");
  out.root_z = m.require_dof("root_tz");
  out.root_pitch = m.require_dof("root_tilt");
  // close_loop's closed form: the root's DoFs come first (x, z prismatic
  // along world x, z; a pitch about the pelvis origin), the 9 hinges after.
  const Eigen::Vector3d ax = m.axis[out.root_x], az = m.axis[out.root_z], at = m.axis[out.root_pitch];
  if (m.nv() != kDofs || out.root_x != 0 || out.root_z != 1 || out.root_pitch != 2 ||
      m.joint_type[0] != JointType::Prismatic || m.joint_type[1] != JointType::Prismatic ||
      m.joint_type[2] != JointType::Revolute || !ax.isApprox(Eigen::Vector3d::UnitX()) ||
      !az.isApprox(Eigen::Vector3d::UnitZ()) || std::abs(std::abs(at.y()) - 1) > 1e-12 ||
      !(m.X_tree[0].E * m.X_tree[1].E * m.X_tree[2].E).isIdentity(1e-12))
    throw ModelError("whole-body lifter: the model's root is not the template's (root_tx, root_tz, root_tilt first)");
  for (int k = 0; k < kHinges; ++k) out.hinge[k] = m.require_dof(whole_body_hinges()[k]);
  // Lumped limbs: both sides' inertia on the kept (right) one, named without the side.
  for (int b = 0; b < m.nv(); ++b) {
    int a = b;
    while (a >= 0 && a != out.hinge[0] && a != out.hinge[6]) a = m.parent[a];
    if (a < 0) continue;
    m.I[b] += m.I[b];
    m.body_inertia[b] += m.body_inertia[b];
  }
  for (int k = 0; k < kHinges; ++k) m.dof_name[out.hinge[k]] = lumped_name(m.dof_name[out.hinge[k]]);
  out.foot_body = out.hinge[2];
  for (const char* pt : {"RHEEL_CONTACT", "RTOE_CONTACT"}) {
    const int k = subject.marker_index(pt);
    if (k < 0)
      throw ModelError(std::string("whole-body lifter: the model has no contact marker '") + pt +
                       "'; use a 39-DoF template model");
    const auto& mk = subject.markers[k];
    if (out.reduced.anchor[mk.body] != out.foot_body)
      throw ModelError(std::string("whole-body lifter: marker '") + pt +
                       "' is not on the foot moved by ankle_flexion_r");
    (pt[1] == 'H' ? out.heel : out.toe) = out.reduced.point_in_anchor(mk.body, mk.position);
  }
  const int hand = subject.require_body("hand_r");
  out.hand_body = out.reduced.anchor[hand];
  out.grip = out.reduced.point_in_anchor(hand, subject.I[hand].com());
  out.muscles = without_passive_torques(set);  // why: predict/muscle_drive.hpp
  for (int k = 0; k < kHinges; ++k)
    for (const char* role : {".extensor", ".flexor"}) {
      const std::string name = std::string(whole_body_hinges()[k]) + role;
      const int idx = set.index(name);
      if (idx < 0)
        throw ModelError("whole-body lifter: the muscle set has no muscle '" + name + "'; use a full-body set");
      out.drives.push_back(MuscleDrive{idx, out.hinge[k], kLumped[k] ? 2.0 : 1.0});
    }
  return out;
}

std::string WholeBodyLiftingOptions::validate(const std::map<std::string, std::string>& names) const {
  if (const std::string bad = lifting.validate(names); !bad.empty()) return bad;
  auto name = [&](const std::string& field) {
    const auto it = names.find(field);
    return it == names.end() ? field : it->second;
  };
  if (!(handle[0] > 0 && handle[0] < 1.5 && handle[1] >= 0 && handle[1] < 1.5))
    return name("handle") + ": the box handle must be 0–1.5 m ahead of the heel and 0–1.5 m above the ground";
  if (!(friction >= 0 && friction < 10)) return name("friction") + ": give the friction coefficient, in [0, 10)";
  return "";
}

namespace {

/// State bounds: the model's joint limits for the hinges [rad], rates ±15
/// rad/s (the pelvis pose follows from the legs' angles: close_loop).
void state_bounds(const WholeBodyLifter& b, std::vector<double>& xl, std::vector<double>& xu) {
  const Model& m = b.reduced.model;
  xl.assign(kStates, -15.0);
  xu.assign(kStates, 15.0);
  for (int j = 0; j < kHinges; ++j) {
    xl[j] = std::isfinite(m.q_min[kRoot + j]) ? m.q_min[kRoot + j] : -1.0;
    xu[j] = std::isfinite(m.q_max[kRoot + j]) ? m.q_max[kRoot + j] : 1.0;
  }
}

void add_stages(const std::shared_ptr<BodyShared>& shared, const WholeBodyLiftingOptions& o, LiftingTask& task) {
  Problem& pb = task.problem;
  std::vector<double> xl, xu;
  state_bounds(shared->body, xl, xu);
  const int nu = pb.nu(), nm = static_cast<int>(shared->body.drives.size());
  std::vector<double> ul(nu, 0.0), uu(nu, 1.0);
  actuator_control_bounds(task.exo, ul, uu);
  // The motors' rates: model DoF d ≥ kRoot (a device spans hinges only:
  // whole_body_lifting_task checks) is state kHinges + d − kRoot.
  const PathConstraint power = actuator_power_limits(task.exo, kHinges - kRoot);
  std::vector<std::pair<int, double>> motors;  // control, 1 / torque_max
  for (const auto& a : task.exo.actuators) motors.emplace_back(a.control, 1.0 / a.torque_max);
  const int dim = static_cast<int>(task.output_names.size());
  const char* names[3] = {"bend", "pause", "lift"};
  for (int k = 0; k < 3; ++k) {
    Stage st;
    st.name = names[k];
    st.intervals = o.lifting.intervals[k];
    st.duration = o.lifting.durations[k];
    const int box = k == 2 ? 1 : 0;
    st.dynamics = NodeFunction(kStates, BodyOde{shared, box});
    // The pelvis and the middle trunk, light bodies between the strong hip,
    // lumbar and thoracic muscles, make modes decaying at up to ~1000/s (the
    // muscles' force–velocity slope is their damping): explicit RK4 on the
    // study's grid (sub-steps of 15–28 ms) diverges; SDIRK2 is L-stable.
    st.stiff = true;
    st.lagrange = NodeFunction(1, [nm, motors](const auto&, const auto*, const auto* u, const auto*, auto* l) {
      l[0] = u[0] * u[0];
      for (int j = 1; j < nm; ++j) l[0] += u[j] * u[j];
      for (const auto& [c, scale] : motors) l[0] += kMotorWeight * (u[c] * scale) * (u[c] * scale);
    });
    st.outputs = NodeFunction(dim, BodyOutputs{shared, box, dim});
    st.output_names = task.output_names;
    st.path.push_back(PathConstraint{"foot forces (centre of pressure inside the foot, friction cone)",
                                     NodeFunction(4, FootForces{shared, box}), std::vector<double>(4, 0.0),
                                     std::vector<double>(4, kInf), std::vector<double>(4, 500.0)});
    if (power.g.dim() > 0) st.path.push_back(power);
    // The pause starts on the bend's last node (same state, control and load):
    // its first node would repeat the bend's rows; the lift carries the box,
    // so its foot forces differ, but the motors' power does not.
    for (auto& c : st.path) c.at_first_node = k == 0 || (k == 2 && c.name != power.name);
    st.x_lower = xl;
    st.x_upper = xu;
    if (k == 1)  // pause: the hands hold the box, which rests on the floor, so the body is still
      for (int i = kHinges; i < kStates; ++i) st.x_lower[i] = st.x_upper[i] = 0.0;
    st.u_lower = ul;
    st.u_upper = uu;
    pb.stages.push_back(st);
  }
  // The grip reaches the handle at the bend's end (the pause's first node, the
  // same state). Only there: with the velocities 0 at every node of the pause
  // the body stays where it is, so the grip at a later node would repeat
  // this one up to the interval's tiny motion — a nearly dependent row whose
  // multiplier IPOPT cannot settle (dual infeasibility stalls at ~10).
  pb.point_constraints.push_back(
      PointConstraint{"grip on handle", 1, 0, NodeFunction(2, GripOnHandle<BodyShared>{shared}), {0, 0}, {0, 0}});
  // Upright rest at the start; at the end too, the arm holding the box where it is.
  std::vector<double> rest(kStates, 0.0), end_lo = rest, end_hi = rest;
  for (int k = 6; k < kHinges; ++k) {
    const int j = shared->body.hinge[k] - kRoot;
    end_lo[j] = xl[j];
    end_hi[j] = xu[j];
  }
  pb.bound_state(0, 0, rest, rest);
  pb.bound_state(2, -1, end_lo, end_hi);
}

}  // namespace

LiftingTask whole_body_lifting_task(const WholeBodyLifter& body, const WholeBodyLiftingOptions& o,
                                    const Exoskeleton& exo) {
  if (const std::string bad = o.validate(); !bad.empty()) throw InputError("whole-body lifting task: " + bad);
  LiftingTask task;
  Problem& pb = task.problem;
  task.model = body.reduced.model;
  const Model& m = task.model;
  for (const auto& d : body.drives) pb.control_names.push_back(body.muscles.muscles[d.muscle].params().name);
  task.exo = exo;
  if (!exo.empty()) {
    exo.validate(m);
    if (!exo.cuffs.empty())
      throw InputError("whole-body lifting task: exoskeleton " + exo.name +
                       ": compliant cuffs are not modelled in the whole-body lifter; use attachment rigid, or "
                       "--model-detail spine for the back spring's strap");
    for (const auto& a : exo.actuators)
      for (int d : a.dofs)
        if (d < kRoot)
          throw InputError("whole-body lifting task: exoskeleton " + exo.name + ": a motor on " + m.dof_name[d] +
                           " (the pelvis follows the feet here); span hinges only");
    task.exo.add_to_problem(pb);
  }
  for (int i = kRoot; i < kDofs; ++i) pb.state_names.push_back(m.dof_name[i]);
  for (int i = kRoot; i < kDofs; ++i) pb.state_names.push_back(m.dof_name[i] + "_dot");

  // Held contact points: where the foot's are upright (q = 0).
  DataTpl<double> data(m);
  forward_kinematics(m, data, VecX<double>(VecX<double>::Zero(kDofs)));
  const Eigen::Vector3d heel0 = point_position(data, body.foot_body, body.heel);
  Eigen::Vector3d toe0 = point_position(data, body.foot_body, body.toe);
  const Eigen::Vector3d handle = heel0 + Eigen::Vector3d(o.handle[0], 0, o.handle[1] - heel0.z());
  const Transform<double>& foot = data.X_0[body.foot_body];
  const FootHold hold{foot.pose_rotation(), foot.r, data.X_0[body.root_pitch].r, m.axis[body.root_pitch].y()};
  auto shared = std::make_shared<BodyShared>(
      BodyShared{body, task.exo, heel0, toe0, handle, o.friction, hold,
                 PerScalar<BodyWork>{BodyWork<double>(m, foot_set<double>(body, heel0, toe0)),
                                     BodyWork<Jet>(m.cast<Jet>(), foot_set<Jet>(body, heel0, toe0))}});
  std::array<std::vector<SpatialInertia<double>>, 2> base{m.I, m.I};
  const double e = o.lifting.box_size, mb = o.lifting.box_mass;
  base[1][body.hand_body] +=
      SpatialInertia<double>::from_com(mb, body.grip, Eigen::Matrix3d::Identity() * mb * e * e / 6.0);
  shared->work.d.base = base;
  for (int k = 0; k < 2; ++k)
    for (const auto& I : base[k]) shared->work.j.base[k].push_back(I.template cast<Jet>());

  task.output_names = output_names(task.exo);
  add_stages(shared, o, task);
  pb.state_scale.assign(kStates, 1.0);
  for (int i = kHinges; i < kStates; ++i) pb.state_scale[i] = 3.0;
  for (const auto& [name, v] : task.exo.design_values())
    if (v->optimise) task.guess.parameters.push_back(v->value);
  body_guess(*shared, o, pb.nu(), task.guess);
  return task;
}

SolverOptions whole_body_solver_options(SolverOptions base) {
  base.hessian = HessianApproximation::BlockSr1;
  base.integrator.substeps = 2;
  return base;
}

WholeBodyLiftingReport whole_body_lifting_report(const LiftingTask& task, const Solution& sol) {
  WholeBodyLiftingReport r;
  r.common = lifting_report(task, sol);
  auto col = [&](const std::string& name) {
    return static_cast<int>(std::find(task.output_names.begin(), task.output_names.end(), name) -
                            task.output_names.begin());
  };
  const int hz = col("heel_fz_N"), tz = col("toe_fz_N"), gz = col("grf_z_N"), cop = col("cop_x_m");
  r.min_normal_force = kInf;
  r.cop_min = kInf;
  r.cop_max = -kInf;
  for (const auto& seg : task.exo.segments) r.cuff_peaks.push_back({seg.name, {0, 0, 0}});
  for (const auto& st : sol.stages)
    for (const auto& o : st.outputs) {
      r.min_normal_force = std::min({r.min_normal_force, o[hz], o[tz]});
      r.cop_min = std::min(r.cop_min, o[cop]);
      r.cop_max = std::max(r.cop_max, o[cop]);
      r.peak_grf_z = std::max(r.peak_grf_z, o[gz]);
      for (auto& [name, peak] : r.cuff_peaks) {
        const double v[3] = {o[col(name + "_normal_N")], o[col(name + "_shear_N")], o[col(name + "_my_Nm")]};
        for (int i = 0; i < 3; ++i) peak[i] = std::max(peak[i], std::abs(v[i]));
      }
    }
  return r;
}

}  // namespace bodytwin::predict
