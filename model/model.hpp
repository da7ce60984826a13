#pragma once
/// \file
/// The multibody model: a constant description of a kinematic tree, kept apart
/// from the per-call workspace (`DataTpl`, data.hpp).
///
/// Structure (Featherstone's notation, RBDA ch. 4):
/// - Every movable body i carries exactly one single-DoF joint, so the number
///   of bodies equals nv = nq, and body i is driven by coordinate q[i].
///   Bodies are numbered so that parent λ(i) < i; λ(i) = -1 is the world.
/// - X_T(i) = `X_tree[i]` maps the parent body's frame to body i's joint frame
///   at q = 0; the joint then moves body i relative to that frame. A revolute
///   joint rotates by q about `axis[i]` (a unit vector in the joint frame,
///   right-hand rule); a prismatic joint translates by q along it. So
///   λX_i(q) = X_J(q)·X_T(i) and the joint motion subspace is S_i = [axis; 0]
///   (revolute) or [0; axis] (prismatic).
/// - Multi-DoF anatomical joints (hip: 3 rotations) are `JointGroup`s of
///   consecutive single-DoF joints connected by massless intermediate bodies;
///   the group's `rotation_order` documents the sequence.
/// - The 6-DoF floating root is a group of 3 prismatic joints (world x, y, z)
///   followed by 3 revolute joints about the moving axes y, x, z (tilt, list,
///   rotation; an intrinsic Y-X'-Z'' sequence, as OpenSim's pelvis). It is
///   singular (gimbal lock) when the second angle (list) is ±90°, i.e. when the
///   pelvis lies on its side; forward lean of any amount is regular.
/// - Fixed links (URDF "fixed" joints) are `Frame`s attached to a movable body
///   (or the world); their inertia is merged into that body for dynamics.
///   Markers are named points on bodies.
///
/// Units: SI (m, kg, s, rad). Frames: body frames as described above; the
/// world frame of the template has x anterior, y left, z up, gravity -z.

#include <limits>
#include <string>
#include <vector>

#include "model/scalar.hpp"
#include "model/spatial.hpp"

namespace bodytwin {

enum class JointType { Revolute, Prismatic };

/// A fixed frame rigidly attached to a movable body (URDF fixed link).
template <typename S>
struct FrameTpl {
  std::string name;
  int body = -1;              ///< movable body it is attached to (-1 = world)
  Transform<S> X_body;        ///< body frame -> this frame (B_X_A with A = body)
  SpatialInertia<S> inertia;  ///< own inertia, about and in this frame
  std::string urdf_parent;    ///< parent link name in URDF (a body or another frame)
  template <typename T>
  FrameTpl<T> cast() const {
    return FrameTpl<T>{name, body, X_body.template cast<T>(), inertia.template cast<T>(), urdf_parent};
  }
};

/// A named point on a body (a skin marker, a landmark, a contact point) [m, body frame].
template <typename S>
struct MarkerTpl {
  std::string name;
  int body = -1;
  Vec3<S> position = Vec3<S>::Zero();
  template <typename T>
  MarkerTpl<T> cast() const {
    return MarkerTpl<T>{name, body, position.template cast<T>()};
  }
};

/// A named anatomical joint made of consecutive single-DoF joints.
struct JointGroup {
  std::string name;            ///< e.g. "hip_r"
  std::vector<int> dofs;       ///< DoF (= body) indices, in order of the chain
  std::string rotation_order;  ///< human-readable sequence, e.g. "flexion(-y), adduction(x'), rotation(z'')"
};

/// A named rigid segment: the body that carries the segment's inertia.
struct Segment {
  std::string name;  ///< e.g. "thigh_r"
  int body = -1;
};

template <typename S>
struct ModelTpl {
  // --- per body / DoF (size nv) ---
  std::vector<int> parent;           ///< λ(i); -1 = world
  std::vector<Transform<S>> X_tree;  ///< X_T(i): parent body frame -> joint frame at q = 0
  std::vector<JointType> joint_type;
  std::vector<Vec3<S>> axis;                    ///< unit joint axis in the joint frame
  std::vector<SpatialInertia<S>> body_inertia;  ///< own inertia in the body frame
  std::vector<SpatialInertia<S>> I;             ///< body inertia + merged fixed frames (dynamics uses this)
  std::vector<std::string> body_name;           ///< URDF child link name
  std::vector<std::string> dof_name;            ///< URDF joint name = coordinate name
  std::vector<S> q_min, q_max;                  ///< position limits [rad or m]; ±inf if none
  std::vector<S> qd_max;                        ///< velocity limit [rad/s or m/s]; inf if none
  std::vector<S> tau_max;                       ///< effort limit [N·m or N]; inf if none

  std::vector<FrameTpl<S>> frames;
  std::vector<MarkerTpl<S>> markers;
  std::vector<JointGroup> groups;
  std::vector<Segment> segments;
  std::string name = "bodytwin";
  std::string root_link = "world";                  ///< name of the URDF root link
  Vec3<S> gravity = Vec3<S>(S(0), S(0), S(-9.81));  ///< [m/s²] in world

  int nv() const { return static_cast<int>(parent.size()); }
  int nq() const { return nv(); }

  /// Adds a movable body with a single-DoF joint; returns its index.
  int add_body(int parent_body, const Transform<S>& X_T, JointType type, const Vec3<S>& joint_axis,
               const SpatialInertia<S>& inertia, const std::string& body, const std::string& dof,
               S lower = -std::numeric_limits<double>::infinity(), S upper = std::numeric_limits<double>::infinity());
  /// Adds a fixed frame on `body` (-1 world); returns its index in `frames`.
  int add_frame(const std::string& frame_name, int body, const Transform<S>& X_body,
                const SpatialInertia<S>& inertia = SpatialInertia<S>(), const std::string& urdf_parent = "");
  int add_marker(const std::string& marker_name, int body, const Vec3<S>& position);

  /// Recomputes `I` from `body_inertia` and the frames (call after editing either).
  void update_inertias();
  /// Checks the invariants (parent order, unit axes, symmetric positive
  /// semi-definite inertias, triangle inequality, unique names); throws ModelError.
  void validate() const;

  int dof_index(const std::string& dof) const;        ///< -1 if absent
  int body_index(const std::string& body) const;      ///< -1 if absent
  int marker_index(const std::string& marker) const;  ///< -1 if absent
  int segment_index(const std::string& segment) const;
  /// Like dof_index but throws ModelError("unknown DoF 'x'; the model has: ...").
  int require_dof(const std::string& dof) const;
  int require_body(const std::string& body) const;

  S total_mass() const;

  /// The same model with another scalar (for AD with respect to model parameters).
  template <typename T>
  ModelTpl<T> cast() const;
};

using Model = ModelTpl<double>;

// ----------------------------------------------------------------------------
template <typename S>
template <typename T>
ModelTpl<T> ModelTpl<S>::cast() const {
  ModelTpl<T> m;
  m.parent = parent;
  m.joint_type = joint_type;
  m.body_name = body_name;
  m.dof_name = dof_name;
  m.groups = groups;
  m.segments = segments;
  m.name = name;
  m.root_link = root_link;
  m.gravity = gravity.template cast<T>();
  for (int i = 0; i < nv(); ++i) {
    m.X_tree.push_back(X_tree[i].template cast<T>());
    m.axis.push_back(axis[i].template cast<T>());
    m.body_inertia.push_back(body_inertia[i].template cast<T>());
    m.I.push_back(I[i].template cast<T>());
    m.q_min.push_back(T(q_min[i]));
    m.q_max.push_back(T(q_max[i]));
    m.qd_max.push_back(T(qd_max[i]));
    m.tau_max.push_back(T(tau_max[i]));
  }
  for (const auto& f : frames) m.frames.push_back(f.template cast<T>());
  for (const auto& mk : markers) m.markers.push_back(mk.template cast<T>());
  return m;
}

}  // namespace bodytwin

#include "model/model-inl.hpp"
