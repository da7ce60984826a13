#pragma once
/// \file
/// The whole-body lifter's per-call workspace and state loading, shared by
/// predict/whole_body_lifting.cpp (the task) and predict/whole_body_guess.cpp
/// (its initial guess). Internal to predict/: not an API.

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "core/error.hpp"
#include "devices/exoskeleton.hpp"
#include "model/constrained_dynamics.hpp"
#include "model/kinematics.hpp"
#include "ocp/function.hpp"
#include "predict/muscle_drive.hpp"
#include "predict/whole_body_lifting.hpp"

namespace bodytwin::predict::whole_body {

using devices::Exoskeleton;
using ocp::PerScalar;

constexpr int kHinges = 9;
constexpr int kRoot = 3;  ///< root_tx, root_tz, root_tilt: the model's DoFs 0–2, set by the feet
constexpr int kDofs = kRoot + kHinges;
constexpr int kStates = 2 * kHinges;  ///< x = [q; q̇] of the hinges (model DoFs 3–11, in model order)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
      : model(m), data(model), set(std::move(c)), q(m.nv()), qd(m.nv()), tau(m.nv()) {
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
  for (size_t m = 0; m < s.body.drives.size(); ++m)
    if (!std::isfinite(scalar_value(u[m]))) return false;
  apply_segment_inertias(s.exo, w.base[box], p, w.model);
  load_hinges(s, w, x, true);
  w.tau.setConstant(T(0));
  add_drive_torques(
      s.body.drives, s.body.muscles, p, [u](size_t m) { return u[m]; }, w.q, w.qd, w.tau);
  if (with_exo) add_exo_torques(s.exo, p, u, w.q, w.qd, w.tau);
  return true;
}

/// The task's initial guess (whole_body_guess.cpp): the grasp pose, a smooth
/// path to it and back, and that path's activations.
void body_guess(BodyShared& s, const WholeBodyLiftingOptions& o, int nu, ocp::InitialGuess& guess);

}  // namespace bodytwin::predict::whole_body
