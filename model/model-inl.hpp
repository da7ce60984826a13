#pragma once
// Implementation of ModelTpl's small member functions (header so that every
// scalar type gets them).

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace bodytwin {

template <typename S>
int ModelTpl<S>::add_body(int parent_body, const Transform<S>& X_T, JointType type, const Vec3<S>& joint_axis,
                          const SpatialInertia<S>& inertia, const std::string& body, const std::string& dof, S lower,
                          S upper) {
  if (parent_body < -1 || parent_body >= nv())
    throw ModelError("body '" + body + "': parent index " + std::to_string(parent_body) + " does not exist yet");
  parent.push_back(parent_body);
  X_tree.push_back(X_T);
  joint_type.push_back(type);
  axis.push_back(joint_axis);
  body_inertia.push_back(inertia);
  I.push_back(inertia);
  body_name.push_back(body);
  dof_name.push_back(dof);
  q_min.push_back(lower);
  q_max.push_back(upper);
  qd_max.push_back(S(std::numeric_limits<double>::infinity()));
  tau_max.push_back(S(std::numeric_limits<double>::infinity()));
  return nv() - 1;
}

template <typename S>
int ModelTpl<S>::add_frame(const std::string& frame_name, int body, const Transform<S>& X_body,
                           const SpatialInertia<S>& inertia, const std::string& urdf_parent) {
  if (body < -1 || body >= nv()) throw ModelError("frame '" + frame_name + "': body index out of range");
  frames.push_back(FrameTpl<S>{frame_name, body, X_body, inertia,
                               urdf_parent.empty() ? (body < 0 ? root_link : body_name[body]) : urdf_parent});
  if (!(inertia.m == S(0))) update_inertias();
  return static_cast<int>(frames.size()) - 1;
}

template <typename S>
int ModelTpl<S>::add_marker(const std::string& marker_name, int body, const Vec3<S>& position) {
  if (body < -1 || body >= nv()) throw ModelError("marker '" + marker_name + "': body index out of range");
  markers.push_back(MarkerTpl<S>{marker_name, body, position});
  return static_cast<int>(markers.size()) - 1;
}

template <typename S>
void ModelTpl<S>::update_inertias() {
  I = body_inertia;
  for (const auto& f : frames) {
    if (f.body >= 0) I[f.body] += f.inertia.expressed_in_parent(f.X_body);
  }
}

template <typename S>
S ModelTpl<S>::total_mass() const {
  S m(0);
  for (const auto& In : I) m += In.m;
  return m;
}

template <typename S>
int ModelTpl<S>::dof_index(const std::string& dof) const {
  for (int i = 0; i < nv(); ++i)
    if (dof_name[i] == dof) return i;
  return -1;
}
template <typename S>
int ModelTpl<S>::body_index(const std::string& body) const {
  for (int i = 0; i < nv(); ++i)
    if (body_name[i] == body) return i;
  return -1;
}
template <typename S>
int ModelTpl<S>::marker_index(const std::string& marker) const {
  for (size_t i = 0; i < markers.size(); ++i)
    if (markers[i].name == marker) return static_cast<int>(i);
  return -1;
}
template <typename S>
int ModelTpl<S>::segment_index(const std::string& segment) const {
  for (size_t i = 0; i < segments.size(); ++i)
    if (segments[i].name == segment) return static_cast<int>(i);
  return -1;
}

namespace detail {
inline std::string join_names(const std::vector<std::string>& names, size_t max = 12) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < max; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > max) s += ", ... (" + std::to_string(names.size()) + " in all)";
  return s;
}
}  // namespace detail

template <typename S>
int ModelTpl<S>::require_dof(const std::string& dof) const {
  const int i = dof_index(dof);
  if (i < 0) throw ModelError("unknown DoF '" + dof + "'; the model has: " + detail::join_names(dof_name));
  return i;
}
template <typename S>
int ModelTpl<S>::require_body(const std::string& body) const {
  const int i = body_index(body);
  if (i < 0) throw ModelError("unknown body '" + body + "'; the model has: " + detail::join_names(body_name));
  return i;
}

template <typename S>
void ModelTpl<S>::validate() const {
  using std::abs;
  const int n = nv();
  auto sized = [&](size_t k, const char* what) {
    if (static_cast<int>(k) != n) throw ModelError(std::string("model: '") + what + "' has the wrong size");
  };
  sized(X_tree.size(), "X_tree");
  sized(joint_type.size(), "joint_type");
  sized(axis.size(), "axis");
  sized(body_inertia.size(), "body_inertia");
  sized(I.size(), "I");
  sized(body_name.size(), "body_name");
  sized(dof_name.size(), "dof_name");
  sized(q_min.size(), "q_min");
  sized(q_max.size(), "q_max");
  for (int i = 0; i < n; ++i) {
    const std::string who = "body '" + body_name[i] + "' (joint '" + dof_name[i] + "')";
    if (parent[i] < -1 || parent[i] >= i) throw ModelError(who + ": parent must come before the body");
    if (abs(axis[i].norm() - S(1)) > S(1e-9)) throw ModelError(who + ": joint axis is not a unit vector");
    if (q_min[i] > q_max[i]) throw ModelError(who + ": lower limit above upper limit");
    const auto& In = body_inertia[i];
    if (In.m < S(0)) throw ModelError(who + ": negative mass");
    const Mat3<S> Ic = In.inertia_about_com();
    if (abs(Ic(0, 1) - Ic(1, 0)) > S(1e-9) || abs(Ic(0, 2) - Ic(2, 0)) > S(1e-9) || abs(Ic(1, 2) - Ic(2, 1)) > S(1e-9))
      throw ModelError(who + ": inertia tensor is not symmetric");
    if (In.m > S(0)) {
      // Principal moments must be non-negative and obey the triangle inequality.
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      Eigen::Matrix3d Icd;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Icd(r, c) = static_cast<double>(scalar_value(Ic(r, c)));
      es.compute(Icd);
      const Eigen::Vector3d p = es.eigenvalues();
      const double tol = 1e-9 * std::max(1.0, p.cwiseAbs().maxCoeff());
      if (p.minCoeff() < -tol) throw ModelError(who + ": inertia tensor is not positive semi-definite");
      if (p(0) + p(1) < p(2) - tol) throw ModelError(who + ": principal moments violate the triangle inequality");
    }
    for (int j = 0; j < i; ++j) {
      if (dof_name[j] == dof_name[i]) throw ModelError("model: two joints are named '" + dof_name[i] + "'");
      if (body_name[j] == body_name[i]) throw ModelError("model: two bodies are named '" + body_name[i] + "'");
    }
  }
}

}  // namespace bodytwin
