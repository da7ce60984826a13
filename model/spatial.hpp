#pragma once
/// \file
/// Spatial (6D) algebra in Featherstone's notation ("Rigid Body Dynamics
/// Algorithms", 2008, ch. 2), templated on the scalar so the same code runs
/// with double and with automatic-differentiation scalars (ceres::Jet).
///
/// Conventions used everywhere in bodytwin:
/// - A motion vector (velocity, acceleration, joint subspace S) is stacked
///   angular first: m = [ω; v], v being the velocity of the point at the
///   frame's origin. A force vector is f = [n; f], n the moment about the origin.
/// - A Plücker transform `Transform{E, r}` maps coordinates from frame A to
///   frame B (written B_X_A): E rotates A-coordinates into B-coordinates and r
///   is the position of B's origin expressed in A (Featherstone eq. 2.24:
///   X = [E 0; -E r× E]). Poses of bodies are stored this way ("world to body").
/// - Spatial inertia of a rigid body about a frame's origin is kept as
///   (m, h = m·c, Ī) with c the centre of mass and Ī the rotational inertia
///   about the origin (Featherstone eq. 2.63).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>

namespace bodytwin {

template <typename S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Mat3 = Eigen::Matrix<S, 3, 3>;
template <typename S>
using Vec6 = Eigen::Matrix<S, 6, 1>;
template <typename S>
using Mat6 = Eigen::Matrix<S, 6, 6>;
template <typename S>
using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
/// Row-major: for matrices read or updated row by row (Jacobians of q̈, the right-hand sides of tree_ltl.hpp).
template <typename S>
using RowMatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The skew-symmetric matrix [a]× with [a]× b = a × b.
template <typename S>
inline Mat3<S> skew(const Vec3<S>& a) {
  Mat3<S> m;
  m << S(0), -a.z(), a.y(), a.z(), S(0), -a.x(), -a.y(), a.x(), S(0);
  return m;
}

/// Rotation matrix of a rotation by angle q about the unit axis a (active,
/// Rodrigues): R·x rotates x. The Plücker E of a revolute joint is R^T.
template <typename S>
inline Mat3<S> rotation_about_axis(const Vec3<S>& a, const S& q) {
  using std::cos;
  using std::sin;
  const S c = cos(q), s = sin(q), t = S(1) - c;
  Mat3<S> R;
  R(0, 0) = t * a.x() * a.x() + c;
  R(0, 1) = t * a.x() * a.y() - s * a.z();
  R(0, 2) = t * a.x() * a.z() + s * a.y();
  R(1, 0) = t * a.x() * a.y() + s * a.z();
  R(1, 1) = t * a.y() * a.y() + c;
  R(1, 2) = t * a.y() * a.z() - s * a.x();
  R(2, 0) = t * a.x() * a.z() - s * a.y();
  R(2, 1) = t * a.y() * a.z() + s * a.x();
  R(2, 2) = t * a.z() * a.z() + c;
  return R;
}

/// Plücker coordinate transform B_X_A = (E, r); see the file comment.
template <typename S>
struct Transform {
  Mat3<S> E = Mat3<S>::Identity();
  Vec3<S> r = Vec3<S>::Zero();

  Transform() = default;
  Transform(const Mat3<S>& E_, const Vec3<S>& r_) : E(E_), r(r_) {}

  static Transform identity() { return Transform(); }
  /// Frame B translated by r from A (no rotation).
  static Transform translation(const Vec3<S>& r) { return Transform(Mat3<S>::Identity(), r); }
  /// Frame B = A rotated by the active rotation R (B's axes are R's columns in A).
  static Transform rotation(const Mat3<S>& R) { return Transform(R.transpose(), Vec3<S>::Zero()); }
  /// The pose of frame B in A: B's axes (columns of R) and origin p, both in A.
  static Transform from_pose(const Mat3<S>& R, const Vec3<S>& p) { return Transform(R.transpose(), p); }

  /// Rotation of frame B's axes in A (the pose rotation), = E^T.
  Mat3<S> pose_rotation() const { return E.transpose(); }

  /// X·m for a motion vector (eq. 2.24).
  Vec6<S> apply(const Vec6<S>& m) const {
    Vec6<S> out;
    const Vec3<S> w = m.template head<3>();
    out.template head<3>() = E * w;
    out.template tail<3>() = E * (m.template tail<3>() - r.cross(w));
    return out;
  }
  /// X^{-1}·m for a motion vector in B, giving it in A.
  Vec6<S> apply_inverse(const Vec6<S>& m) const {
    Vec6<S> out;
    const Vec3<S> w = E.transpose() * m.template head<3>();
    out.template head<3>() = w;
    out.template tail<3>() = E.transpose() * m.template tail<3>() + r.cross(w);
    return out;
  }
  /// X*·f for a force vector in A, giving it in B.
  Vec6<S> apply_force(const Vec6<S>& f) const {
    Vec6<S> out;
    const Vec3<S> lin = f.template tail<3>();
    out.template head<3>() = E * (f.template head<3>() - r.cross(lin));
    out.template tail<3>() = E * lin;
    return out;
  }
  /// X^T·f: a force in B expressed in A (the transpose used in RNEA's
  /// backward pass, eq. 5.7 f_λ += λX_i^* f_i ).
  Vec6<S> apply_transpose_force(const Vec6<S>& f) const {
    Vec6<S> out;
    const Vec3<S> lin = E.transpose() * f.template tail<3>();
    out.template head<3>() = E.transpose() * f.template head<3>() + r.cross(lin);
    out.template tail<3>() = lin;
    return out;
  }
  /// Composition: (this = C_X_B) * (other = B_X_A) = C_X_A.
  Transform operator*(const Transform& other) const {
    return Transform(E * other.E, other.r + other.E.transpose() * r);
  }
  /// A_X_B.
  Transform inverse() const { return Transform(E.transpose(), -(E * r)); }
  /// A point given in A expressed in B.
  Vec3<S> point_to_local(const Vec3<S>& pA) const { return E * (pA - r); }
  /// A point given in B expressed in A.
  Vec3<S> point_from_local(const Vec3<S>& pB) const { return E.transpose() * pB + r; }
  /// The 6×6 matrix (for tests and slow paths).
  Mat6<S> matrix() const {
    Mat6<S> X = Mat6<S>::Zero();
    X.template topLeftCorner<3, 3>() = E;
    X.template bottomRightCorner<3, 3>() = E;
    X.template bottomLeftCorner<3, 3>() = -E * skew(r);
    return X;
  }
  template <typename T>
  Transform<T> cast() const {
    return Transform<T>(E.template cast<T>(), r.template cast<T>());
  }
};

/// v ×m (motion cross product, eq. 2.31).
template <typename S>
inline Vec6<S> cross_motion(const Vec6<S>& v, const Vec6<S>& m) {
  const Vec3<S> w = v.template head<3>(), vo = v.template tail<3>();
  const Vec3<S> mw = m.template head<3>(), mv = m.template tail<3>();
  Vec6<S> out;
  out.template head<3>() = w.cross(mw);
  out.template tail<3>() = w.cross(mv) + vo.cross(mw);
  return out;
}

/// v ×* f (force cross product, eq. 2.32).
template <typename S>
inline Vec6<S> cross_force(const Vec6<S>& v, const Vec6<S>& f) {
  const Vec3<S> w = v.template head<3>(), vo = v.template tail<3>();
  const Vec3<S> n = f.template head<3>(), fl = f.template tail<3>();
  Vec6<S> out;
  out.template head<3>() = w.cross(n) + vo.cross(fl);
  out.template tail<3>() = w.cross(fl);
  return out;
}

/// Spatial inertia of a rigid body about a frame's origin (eq. 2.63):
/// mass m [kg], first moment h = m·c [kg·m], rotational inertia Ī about the
/// origin [kg·m²].
template <typename S>
struct SpatialInertia {
  S m = S(0);
  Vec3<S> h = Vec3<S>::Zero();
  Mat3<S> I = Mat3<S>::Zero();

  SpatialInertia() = default;
  SpatialInertia(const S& m_, const Vec3<S>& h_, const Mat3<S>& I_) : m(m_), h(h_), I(I_) {}

  /// From mass, centre of mass c and the 3×3 inertia about the centre of mass,
  /// all in the body frame (parallel-axis theorem, eq. 2.63).
  static SpatialInertia from_com(const S& mass, const Vec3<S>& c, const Mat3<S>& I_com) {
    const Mat3<S> cx = skew(c);
    return SpatialInertia(mass, mass * c, I_com - mass * cx * cx);
  }
  Vec3<S> com() const { return m > S(0) ? Vec3<S>(h / m) : Vec3<S>::Zero(); }
  /// Inertia about the centre of mass.
  Mat3<S> inertia_about_com() const {
    if (!(m > S(0))) return I;
    const Mat3<S> hx = skew(h);
    return I + hx * hx / m;
  }
  /// I·v (a momentum, force-type vector).
  Vec6<S> operator*(const Vec6<S>& v) const {
    const Vec3<S> w = v.template head<3>(), vo = v.template tail<3>();
    Vec6<S> out;
    out.template head<3>() = I * w + h.cross(vo);
    out.template tail<3>() = m * vo - h.cross(w);
    return out;
  }
  SpatialInertia operator+(const SpatialInertia& o) const { return SpatialInertia(m + o.m, h + o.h, I + o.I); }
  SpatialInertia& operator+=(const SpatialInertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  /// This inertia (given in frame B) expressed in frame A, where X = B_X_A:
  /// X^T I X (Featherstone eq. 2.66 written for the (m, h, Ī) form).
  SpatialInertia expressed_in_parent(const Transform<S>& X) const {
    const Vec3<S> y = X.E.transpose() * h;
    const Mat3<S> rx = skew(X.r);
    const Mat3<S> Ir = X.E.transpose() * I * X.E;
    const Vec3<S> hA = y + m * X.r;
    return SpatialInertia(m, hA, Ir - rx * skew(y) - skew(hA) * rx);
  }
  Mat6<S> matrix() const {
    Mat6<S> M;
    const Mat3<S> hx = skew(h);
    M.template topLeftCorner<3, 3>() = I;
    M.template topRightCorner<3, 3>() = hx;
    M.template bottomLeftCorner<3, 3>() = -hx;
    M.template bottomRightCorner<3, 3>() = m * Mat3<S>::Identity();
    return M;
  }
  template <typename T>
  SpatialInertia<T> cast() const {
    return SpatialInertia<T>(T(m), h.template cast<T>(), I.template cast<T>());
  }
};

}  // namespace bodytwin
