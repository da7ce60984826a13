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
#include <vector>

#include "core/error.hpp"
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

template <typename S>
inline bool exactly_zero(const S& x) {
  return exact_value(x, 0.0);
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
/// about the world origin (RBDA eq. 2.66). With R = E^T the body's rotation,
/// r its origin and y = R h:
///   h_w = m r + y,
///   Ī_w = R Ī R^T + (m r·r + 2 r·y) 1 − m r r^T − r y^T − y r^T
/// (the parallel-axis terms, from −[a]×[b]× = (a·b) 1 − b a^T); only the
/// six independent entries of the symmetric result are computed.
/// \return false (and a zero oI[i]) for a massless body, which the callers skip.
template <typename S>
inline bool update_world_inertia(const ModelTpl<S>& model, DataTpl<S>& data, int i) {
  const SpatialInertia<S>& Ib = model.I[i];
  SpatialInertia<S>& Iw = data.oI[i];
  if (is_massless(Ib)) {
    Iw = SpatialInertia<S>();
    return false;
  }
  const Mat3<S>& E = data.X_0[i].E;
  const Vec3<S>& r = data.X_0[i].r;
  const S m = Ib.m;
  Vec3<S> y;  // R h
  for (int a = 0; a < 3; ++a) y[a] = E(0, a) * Ib.h[0] + E(1, a) * Ib.h[1] + E(2, a) * Ib.h[2];
  Mat3<S> T;  // Ī R^T
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) T(a, b) = Ib.I(a, 0) * E(0, b) + Ib.I(a, 1) * E(1, b) + Ib.I(a, 2) * E(2, b);
  const S diag = m * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) + S(2) * (r[0] * y[0] + r[1] * y[1] + r[2] * y[2]);
  Iw.m = m;
  for (int a = 0; a < 3; ++a) Iw.h[a] = m * r[a] + y[a];
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      S v = E(0, a) * T(0, b) + E(1, a) * T(1, b) + E(2, a) * T(2, b) - m * r[a] * r[b] - r[a] * y[b] - y[a] * r[b];
      if (a == b) v += diag;
      Iw.I(a, b) = v;
      Iw.I(b, a) = v;
    }
  }
  return true;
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
