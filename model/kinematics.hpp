#pragma once
/// \file
/// Forward kinematics, points on bodies, Jacobians and the centre of mass,
/// templated on the scalar (double or an AD scalar such as ceres::Jet).
///
/// Jacobians are "world aligned": a 6 × nv matrix J with [ω; ṗ] = J q̇, where ω
/// is the body's angular velocity and ṗ the velocity of the chosen point, both
/// in world coordinates. Featherstone RBDA §4.4 / eq. 3.39 for the column
/// of joint j: revolute [a_j; a_j × (p − o_j)], prismatic [0; a_j], with a_j
/// the joint axis and o_j the joint origin in world coordinates.

#include "model/data.hpp"

namespace bodytwin {

/// Joint transform X_J(q) of body i (RBDA Table 4.1): revolute E = R(a, q)^T,
/// prismatic r = q·a.
template <typename S>
inline Transform<S> joint_transform(const ModelTpl<S>& model, int i, const S& q) {
  if (model.joint_type[i] == JointType::Revolute)
    return Transform<S>(rotation_about_axis<S>(model.axis[i], q).transpose(), Vec3<S>::Zero());
  return Transform<S>(Mat3<S>::Identity(), model.axis[i] * q);
}

namespace detail {

/// R^T·B for the rotation R by angle q about the coordinate axis e_k with
/// c = cos q, s = sin q: only rows k1 = k+1 and k2 = k+2 (mod 3) mix,
///   row k1 = c B_k1 + s B_k2,  row k2 = −s B_k1 + c B_k2,  row k = B_k.
template <typename S>
inline void rotate_rows(int k, const S& c, const S& s, const Mat3<S>& B, Mat3<S>& out) {
  const int k1 = k == 2 ? 0 : k + 1, k2 = k == 0 ? 2 : k - 1;
  for (int col = 0; col < 3; ++col) {
    const S b1 = B(k1, col), b2 = B(k2, col);
    out(k, col) = B(k, col);
    out(k1, col) = c * b1 + s * b2;
    out(k2, col) = c * b2 - s * b1;
  }
}

/// R^T itself (rotate_rows applied to the identity).
template <typename S>
inline void rotation_rows(int k, const S& c, const S& s, Mat3<S>& out) {
  const int k1 = k == 2 ? 0 : k + 1, k2 = k == 0 ? 2 : k - 1;
  out.setZero();
  out(k, k) = S(1);
  out(k1, k1) = c;
  out(k1, k2) = s;
  out(k2, k1) = -s;
  out(k2, k2) = c;
}

/// Pose of body i from q_i and its parent's pose (which must be current):
/// fills X_J[i], X_up[i] = X_J X_T and X_0[i] = X_up X_0[λ(i)]. Written out
/// (no Transform temporaries, row rotations for coordinate axes) because
/// every dynamics algorithm starts here.
template <typename S>
inline void update_body_pose(const ModelTpl<S>& model, DataTpl<S>& data, int i, const S& qi) {
  using std::cos;
  using std::sin;
  const Transform<S>& XT = model.X_tree[i];
  Transform<S>& XJ = data.X_J[i];
  Transform<S>& Xup = data.X_up[i];
  Transform<S>& X0 = data.X_0[i];
  const int p = model.parent[i];
  const bool root = p < 0;
  const bool plain_tree = !data.tree_rotates[i];
  if (model.joint_type[i] == JointType::Revolute) {
    // A revolute X_J has no translation, so λX_i = (E_J E_T, r_T).
    const int k = data.axis_index[i];
    Xup.r = XT.r;
    if (k >= 0) {
      const S c = cos(qi), s = data.axis_sign[i] * sin(qi);
      rotation_rows(k, c, s, XJ.E);
      if (plain_tree)
        Xup.E = XJ.E;
      else
        rotate_rows(k, c, s, XT.E, Xup.E);
      if (!root) {
        if (plain_tree) {
          rotate_rows(k, c, s, data.X_0[p].E, X0.E);
        } else {
          const Mat3<S> B = XT.E * data.X_0[p].E;
          rotate_rows(k, c, s, B, X0.E);
        }
      }
    } else {
      XJ.E = rotation_about_axis<S>(model.axis[i], qi).transpose();
      Xup.E.noalias() = XJ.E * XT.E;
      if (!root) X0.E.noalias() = Xup.E * data.X_0[p].E;
    }
    XJ.r.setZero();
  } else {
    XJ.E.setIdentity();
    XJ.r = model.axis[i] * qi;
    Xup.E = XT.E;
    Xup.r = XT.r;
    if (plain_tree)
      Xup.r += XJ.r;
    else
      Xup.r.noalias() += XT.E.transpose() * XJ.r;
    if (!root) {
      if (plain_tree)
        X0.E = data.X_0[p].E;
      else
        X0.E.noalias() = Xup.E * data.X_0[p].E;
    }
  }
  if (root) {
    X0 = Xup;
  } else {
    const Transform<S>& X0p = data.X_0[p];
    X0.r = X0p.r;
    X0.r.noalias() += X0p.E.transpose() * Xup.r;
  }
}

/// World-frame joint motion subspace of body i after update_body_pose:
/// revolute [a; o × a], prismatic [0; a], with a the axis and o the joint
/// origin in world coordinates (the axis is the same in the joint and body
/// frames because X_J leaves it fixed).
template <typename S>
inline void update_world_subspace(const ModelTpl<S>& model, DataTpl<S>& data, int i) {
  const Transform<S>& X0 = data.X_0[i];
  Vec6<S>& s = data.oS[i];
  const int k = data.axis_index[i];
  // a = E^T axis; for axis ±e_k that is ± row k of E.
  Vec3<S> a;
  if (k >= 0)
    a = data.axis_sign[i] * X0.E.row(k).transpose();
  else
    a.noalias() = X0.E.transpose() * model.axis[i];
  if (model.joint_type[i] == JointType::Revolute) {
    s.template head<3>() = a;
    s.template tail<3>() = X0.r.cross(a);
  } else {
    s.template head<3>().setZero();
    s.template tail<3>() = a;
  }
}

}  // namespace detail

/// Body poses: data.X_J, data.X_up and data.X_0 (world -> body) for all bodies.
/// \param q joint coordinates (dim nv) [rad | m]
template <typename S, typename VecQ>
void forward_kinematics(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q) {
  for (int i = 0; i < model.nv(); ++i) detail::update_body_pose(model, data, i, S(q[i]));
}

/// Poses and body velocities v_i = λX_i v_λ + S_i q̇_i (RBDA eq. 5.7), body frames.
template <typename S, typename VecQ, typename VecV>
void forward_kinematics(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q, const VecV& qd) {
  forward_kinematics(model, data, q);
  for (int i = 0; i < model.nv(); ++i) {
    const int p = model.parent[i];
    const Vec6<S> vJ = data.S_[i] * S(qd[i]);
    data.v[i] = p < 0 ? vJ : Vec6<S>(data.X_up[i].apply(data.v[p]) + vJ);
  }
}

/// Poses, velocities and accelerations a_i = λX_i a_λ + S_i q̈_i + v_i ×m S_i q̇_i
/// (RBDA eq. 5.7, gravity not included), body frames.
template <typename S, typename VecQ, typename VecV, typename VecA>
void forward_kinematics(const ModelTpl<S>& model, DataTpl<S>& data, const VecQ& q, const VecV& qd, const VecA& qdd) {
  forward_kinematics(model, data, q, qd);
  for (int i = 0; i < model.nv(); ++i) {
    const int p = model.parent[i];
    Vec6<S> ai = data.S_[i] * S(qdd[i]) + cross_motion<S>(data.v[i], data.S_[i] * S(qd[i]));
    if (p >= 0) ai += data.X_up[i].apply(data.a[p]);
    data.a[i] = ai;
  }
}

/// Rotation (body axes in world) and origin [m, world] of a body after forward_kinematics.
template <typename S>
struct Pose {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> p = Vec3<S>::Zero();
};

template <typename S>
inline Pose<S> body_pose(const DataTpl<S>& data, int body) {
  if (body < 0) return Pose<S>();
  return Pose<S>{data.X_0[body].pose_rotation(), data.X_0[body].r};
}

/// World -> frame transform of a fixed frame (after forward_kinematics).
template <typename S>
inline Transform<S> frame_transform(const ModelTpl<S>& model, const DataTpl<S>& data, int frame) {
  const auto& f = model.frames[frame];
  return f.body < 0 ? f.X_body : f.X_body * data.X_0[f.body];
}

/// World position [m] of a point given in a body's frame.
template <typename S>
inline Vec3<S> point_position(const DataTpl<S>& data, int body, const Vec3<S>& p_local) {
  return body < 0 ? p_local : data.X_0[body].point_from_local(p_local);
}

/// World velocity [m/s] of a body point (needs the velocity pass).
template <typename S>
inline Vec3<S> point_velocity(const DataTpl<S>& data, int body, const Vec3<S>& p_local) {
  if (body < 0) return Vec3<S>::Zero();
  const Vec6<S>& v = data.v[body];
  const Vec3<S> vb = v.template tail<3>() + v.template head<3>().cross(p_local);
  return data.X_0[body].E.transpose() * vb;
}

/// World classical acceleration [m/s²] of a body point (needs the acceleration
/// pass): ω̇ × p + a_O + ω × (v_O + ω × p), from the spatial acceleration.
template <typename S>
inline Vec3<S> point_acceleration(const DataTpl<S>& data, int body, const Vec3<S>& p_local) {
  if (body < 0) return Vec3<S>::Zero();
  const Vec6<S>& v = data.v[body];
  const Vec6<S>& a = data.a[body];
  const Vec3<S> w = v.template head<3>();
  const Vec3<S> vp = v.template tail<3>() + w.cross(p_local);
  const Vec3<S> ab = a.template head<3>().cross(p_local) + a.template tail<3>() + w.cross(vp);
  return data.X_0[body].E.transpose() * ab;
}

/// World-aligned 6 × nv Jacobian of a point on a body (see file comment).
/// Columns of joints that do not support the body are zero.
template <typename S>
void point_jacobian6(const ModelTpl<S>& model, const DataTpl<S>& data, int body, const Vec3<S>& p_local, MatX<S>& J) {
  J.setZero(6, model.nv());
  if (body < 0) return;
  const Vec3<S> p = point_position(data, body, p_local);
  for (int j = body; j >= 0; j = model.parent[j]) {
    const Vec3<S> a = data.X_0[j].E.transpose() * model.axis[j];
    if (model.joint_type[j] == JointType::Revolute) {
      J.template block<3, 1>(0, j) = a;
      J.template block<3, 1>(3, j) = a.cross(p - data.X_0[j].r);
    } else {
      J.template block<3, 1>(3, j) = a;
    }
  }
}

/// 3 × nv Jacobian of a point's world position.
template <typename S>
void point_jacobian(const ModelTpl<S>& model, const DataTpl<S>& data, int body, const Vec3<S>& p_local, MatX<S>& J) {
  MatX<S> J6;
  point_jacobian6(model, data, body, p_local, J6);
  J = J6.template bottomRows<3>();
}

/// Whole-body centre of mass [m, world]; also fills data.subtree_mass/com.
template <typename S>
Vec3<S> center_of_mass(const ModelTpl<S>& model, DataTpl<S>& data) {
  const int n = model.nv();
  for (int i = 0; i < n; ++i) {
    data.subtree_mass[i] = model.I[i].m;
    data.subtree_com[i] = data.X_0[i].point_from_local(model.I[i].com()) * model.I[i].m;  // m·c for now
  }
  S mass(0);
  Vec3<S> mc = Vec3<S>::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const int p = model.parent[i];
    if (p >= 0) {
      data.subtree_mass[p] += data.subtree_mass[i];
      data.subtree_com[p] += data.subtree_com[i];
    } else {
      mass += data.subtree_mass[i];
      mc += data.subtree_com[i];
    }
  }
  for (int i = 0; i < n; ++i)
    if (data.subtree_mass[i] > S(0)) data.subtree_com[i] /= data.subtree_mass[i];
  data.com = mass > S(0) ? Vec3<S>(mc / mass) : Vec3<S>::Zero();
  return data.com;
}

/// 3 × nv Jacobian of the whole-body centre of mass: column j is
/// (m_subtree(j)/M)·(a_j × (c_subtree(j) − o_j)) for a revolute joint and
/// (m_subtree(j)/M)·a_j for a prismatic one. Needs forward_kinematics.
template <typename S>
void center_of_mass_jacobian(const ModelTpl<S>& model, DataTpl<S>& data, MatX<S>& J) {
  center_of_mass(model, data);
  S mass(0);
  for (int i = 0; i < model.nv(); ++i)
    if (model.parent[i] < 0) mass += data.subtree_mass[i];
  J.setZero(3, model.nv());
  if (!(mass > S(0))) return;
  for (int j = 0; j < model.nv(); ++j) {
    const Vec3<S> a = data.X_0[j].E.transpose() * model.axis[j];
    const S w = data.subtree_mass[j] / mass;
    if (model.joint_type[j] == JointType::Revolute)
      J.col(j) = w * a.cross(data.subtree_com[j] - data.X_0[j].r);
    else
      J.col(j) = w * a;
  }
}

}  // namespace bodytwin
