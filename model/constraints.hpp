#pragma once
/// \file
/// Kinematic constraints for constrained forward dynamics and impacts: rows
/// of "body B moves like body A along these axes", and their Jacobian G (the
/// velocity constraint is G q̇ = 0) with the acceleration bias k (G q̈ + k = 0
/// differentiates it in time).
///
/// A constraint joins a frame on body A (`body_a`, -1 = world) and a frame on
/// body B. Each axis is a 6D direction [angular; linear] in A's constraint
/// frame, either purely rotational or purely translational:
/// - translational axis e (e_w = R_a e in world): the velocity of B's frame
///   origin minus that of A's, along e_w, is zero;
/// - rotational axis e: the angular velocity of B minus that of A along e_w is zero.
/// Position errors (for Baumgarte stabilisation): e_w·(p_b − p_a) and
/// e_w·θ with θ the small-angle rotation vector of R_b R_a^T (world).
/// The constraint force λ_k of a row is the force [N] along e_w (or moment
/// [N·m] about e_w) that A applies on B; its reaction acts on A.
/// A point of a body held along world directions (foot flat on the ground,
/// hand on a box) is the special case A = world: see `point_constraint`.

#include <string>
#include <vector>

#include "model/dynamics_common.hpp"

namespace bodytwin {

template <typename S>
struct ConstraintTpl {
  std::string name;
  int body_a = -1;       ///< -1 = world
  Transform<S> frame_a;  ///< body A frame -> constraint frame (as FrameTpl::X_body)
  int body_b = -1;
  Transform<S> frame_b;       ///< body B frame -> its constraint frame
  std::vector<Vec6<S>> axes;  ///< [angular; linear] unit directions in A's constraint frame
};
using Constraint = ConstraintTpl<double>;

/// The world point `target` [m] and the body point `point_local` [m, body
/// frame] must move together along each world direction (unit vectors).
template <typename S>
ConstraintTpl<S> point_constraint(const std::string& name, int body, const Vec3<S>& point_local, const Vec3<S>& target,
                                  const std::vector<Vec3<S>>& directions) {
  ConstraintTpl<S> c;
  c.name = name;
  c.body_a = -1;
  c.frame_a = Transform<S>::translation(target);
  c.body_b = body;
  c.frame_b = Transform<S>::translation(point_local);
  for (const auto& d : directions) {
    Vec6<S> ax = Vec6<S>::Zero();
    ax.template tail<3>() = d;
    c.axes.push_back(ax);
  }
  return c;
}

/// Total number of rows of a constraint set; throws ModelError for a bad
/// body index or an axis that is not purely rotational or translational.
template <typename S>
int constraint_rows(const ModelTpl<S>& model, const std::vector<ConstraintTpl<S>>& set) {
  int m = 0;
  for (const auto& c : set) {
    if (c.body_a < -1 || c.body_a >= model.nv() || c.body_b < -1 || c.body_b >= model.nv() || c.body_a == c.body_b)
      throw ModelError("constraint '" + c.name + "': bodies must be two different bodies of the model (or -1 = world)");
    for (const auto& ax : c.axes) {
      const bool rot = !(ax.template head<3>().norm() == S(0)), trans = !(ax.template tail<3>().norm() == S(0));
      if (rot == trans)
        throw ModelError("constraint '" + c.name + "': each axis must be purely rotational or purely translational");
    }
    m += static_cast<int>(c.axes.size());
  }
  return m;
}

namespace detail {

/// World pose of a constraint frame: rotation R (frame axes in world) and origin p.
template <typename S>
inline void constraint_frame(const DataTpl<S>& data, int body, const Transform<S>& X, Mat3<S>& R, Vec3<S>& p) {
  const Transform<S> Xw = body < 0 ? X : X * data.X_0[body];
  R = Xw.E.transpose();
  p = Xw.r;
}

/// Classical acceleration of the world point p moving with a body whose
/// world spatial velocity is v and spatial acceleration a: a_lin + ω̇ × p + ω × ṗ.
template <typename S>
inline Vec3<S> point_acceleration_world(const Vec6<S>& v, const Vec6<S>& a, const Vec3<S>& p) {
  const Vec3<S> w = v.template head<3>();
  const Vec3<S> vp = v.template tail<3>() + w.cross(p);
  return a.template tail<3>() + a.template head<3>().cross(p) + w.cross(vp);
}

}  // namespace detail

/// Constraint Jacobian G (rows × nv), velocity residual G q̇, position error
/// and acceleration bias k (G q̈ + k = 0), from the world-frame state left in
/// `data` by the RNEA with q̈ = 0 (data.ov and data.oa − a_0 are the
/// velocities and velocity-product accelerations).
template <typename S>
void constraint_rows_eval(const ModelTpl<S>& model, const DataTpl<S>& data, const std::vector<ConstraintTpl<S>>& set,
                          MatX<S>& G, VecX<S>& velocity, VecX<S>& position, VecX<S>& bias) {
  Vec6<S> a_base;
  a_base << S(0), S(0), S(0), -model.gravity;
  auto vel = [&](int b) { return b < 0 ? Vec6<S>(Vec6<S>::Zero()) : data.ov[b]; };
  auto acc = [&](int b) { return b < 0 ? Vec6<S>(Vec6<S>::Zero()) : Vec6<S>(data.oa[b] - a_base); };
  G.setZero();
  int row = 0;
  for (const auto& c : set) {
    Mat3<S> Ra, Rb;
    Vec3<S> pa, pb;
    detail::constraint_frame(data, c.body_a, c.frame_a, Ra, pa);
    detail::constraint_frame(data, c.body_b, c.frame_b, Rb, pb);
    const Vec6<S> va = vel(c.body_a), vb = vel(c.body_b), aa = acc(c.body_a), ab = acc(c.body_b);
    const Vec3<S> wa = va.template head<3>(), wb = vb.template head<3>();
    for (const auto& ax : c.axes) {
      const bool rot = !(ax.template head<3>().norm() == S(0));
      const Vec3<S> e = Ra * (rot ? Vec3<S>(ax.template head<3>()) : Vec3<S>(ax.template tail<3>()));
      const Vec3<S> edot = wa.cross(e);
      Vec6<S> phi_a, phi_b;  // G row = φ_b·S_j (ancestors of B) − φ_a·S_j (ancestors of A)
      if (rot) {
        phi_a << e, Vec3<S>::Zero();
        phi_b = phi_a;
        const Mat3<S> Rr = Rb * Ra.transpose();
        const Vec3<S> theta(S(0.5) * (Rr(2, 1) - Rr(1, 2)), S(0.5) * (Rr(0, 2) - Rr(2, 0)),
                            S(0.5) * (Rr(1, 0) - Rr(0, 1)));
        const Vec3<S> dw = wb - wa;
        position[row] = e.dot(theta);
        velocity[row] = e.dot(dw);
        bias[row] = e.dot(Vec3<S>(ab.template head<3>() - aa.template head<3>())) + edot.dot(dw);
      } else {
        phi_a << pa.cross(e), e;
        phi_b << pb.cross(e), e;
        const Vec3<S> vpa = va.template tail<3>() + wa.cross(pa), vpb = vb.template tail<3>() + wb.cross(pb);
        position[row] = e.dot(pb - pa);
        velocity[row] = e.dot(vpb - vpa);
        bias[row] = e.dot(detail::point_acceleration_world(vb, ab, pb) - detail::point_acceleration_world(va, aa, pa)) +
                    edot.dot(vpb - vpa);
      }
      for (int j = c.body_b; j >= 0; j = model.parent[j]) G(row, j) += phi_b.dot(data.oS[j]);
      for (int j = c.body_a; j >= 0; j = model.parent[j]) G(row, j) -= phi_a.dot(data.oS[j]);
      ++row;
    }
  }
}

}  // namespace bodytwin
