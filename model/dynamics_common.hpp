#pragma once
/// \file
/// Small pieces shared by the dynamics algorithms (rnea.hpp, crba.hpp,
/// nle.hpp, aba.hpp, constrained_dynamics.hpp, impact.hpp): external forces,
/// world-frame inertias and input-size checks.
///
/// External forces: `f_ext` is either empty or holds one spatial force per
/// body, [n; f] in world coordinates with the moment n about the world origin
/// [N·m; N] (RBDL's convention). `spatial_force_at` builds one from a force
/// applied at a point. They are treated as fixed in the world (a force that
/// turns with the body must be rebuilt by the caller at every state).

#include <string>
#include <type_traits>
#include <vector>

#include "model/error.hpp"
#include "model/kinematics.hpp"

namespace bodytwin {

/// Spatial force [p × f + n; f] (world, about the world origin) of a force f
/// [N] applied at the world point p [m] plus a free moment n [N·m].
template <typename S>
inline Vec6<S> spatial_force_at(const Vec3<S>& p, const Vec3<S>& f, const Vec3<S>& n = Vec3<S>::Zero()) {
  Vec6<S> out;
  out.template head<3>() = p.cross(f) + n;
  out.template tail<3>() = f;
  return out;
}

namespace detail {

/// True when x is exactly zero, derivative parts included for AD scalars
/// (ceres::Jet compares only values with ==), so skipping work on it never
/// drops a derivative.
template <typename S, typename = void>
struct ExactlyZero {
  static bool get(const S& x) { return x == S(0); }
};
template <typename S>
struct ExactlyZero<S, std::void_t<decltype(std::declval<S>().v)>> {
  static bool get(const S& x) {
    if (!ExactlyZero<std::decay_t<decltype(x.a)>>::get(x.a)) return false;
    for (int k = 0; k < x.v.size(); ++k)
      if (!ExactlyZero<std::decay_t<decltype(x.v[k])>>::get(x.v[k])) return false;
    return true;
  }
};
template <typename S>
inline bool exactly_zero(const S& x) {
  return ExactlyZero<S>::get(x);
}

/// A body without mass or inertia (the intermediate bodies of multi-DoF joints).
template <typename S>
inline bool is_massless(const SpatialInertia<S>& I) {
  if (!exactly_zero(I.m)) return false;
  for (int k = 0; k < 3; ++k)
    if (!exactly_zero(I.h[k])) return false;
  for (int k = 0; k < 9; ++k)
    if (!exactly_zero(I.I(k))) return false;
  return true;
}

/// data.oI[i]: body i's inertia (merged frames included) in world coordinates
/// about the world origin, X_0^T I X_0 (RBDA eq. 2.66). Needs X_0[i].
template <typename S>
inline void update_world_inertia(const ModelTpl<S>& model, DataTpl<S>& data, int i) {
  if (is_massless(model.I[i]))
    data.oI[i] = SpatialInertia<S>();
  else
    data.oI[i] = model.I[i].expressed_in_parent(data.X_0[i]);
}

/// Throws InputError unless v has n entries.
template <typename Vec>
inline void check_size(const Vec& v, int n, const char* what) {
  if (static_cast<int>(v.size()) != n)
    throw InputError(std::string(what) + ": has " + std::to_string(v.size()) + " entries but the model has " +
                     std::to_string(n) + " DoFs; give one value per DoF in model order");
}
template <typename S>
inline void check_external_forces(const std::vector<Vec6<S>>& f_ext, int n) {
  if (!f_ext.empty() && static_cast<int>(f_ext.size()) != n)
    throw InputError("external forces: " + std::to_string(f_ext.size()) + " given for " + std::to_string(n) +
                     " bodies; give none or one spatial force per body");
}

}  // namespace detail
}  // namespace bodytwin
