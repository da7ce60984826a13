#pragma once
/// \file
/// Exact structural tests on model numbers, used to pick fast paths (joint
/// axes along a coordinate axis, tree transforms without rotation, massless
/// bodies). "Exact" includes every derivative of an AD scalar (ceres::Jet's ==
/// compares values only), so a fast path never drops a derivative.

#include <type_traits>
#include <vector>

#include "model/spatial.hpp"

namespace bodytwin::detail {

/// x == value exactly; for an AD scalar (a type with members a and v, like
/// ceres::Jet) also every derivative must be zero.
template <typename S, typename = void>
struct ExactValue {
  static bool get(const S& x, double value) { return x == S(value); }
};
template <typename S>
struct ExactValue<S, std::void_t<decltype(std::declval<S>().v)>> {
  static bool get(const S& x, double value) {
    if (!ExactValue<std::decay_t<decltype(x.a)>>::get(x.a, value)) return false;
    for (int k = 0; k < x.v.size(); ++k)
      if (!ExactValue<std::decay_t<decltype(x.v[k])>>::get(x.v[k], 0.0)) return false;
    return true;
  }
};
template <typename S>
inline bool exact_value(const S& x, double value) {
  return ExactValue<S>::get(x, value);
}

/// Index k (0, 1, 2) of the coordinate axis that `a` is exactly (±e_k), with
/// its sign in `sign`, or -1 for a general axis.
template <typename S>
inline int coordinate_axis(const Vec3<S>& a, S& sign) {
  for (int k = 0; k < 3; ++k) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    if (!exact_value(a[k1], 0.0) || !exact_value(a[k2], 0.0)) continue;
    if (exact_value(a[k], 1.0)) {
      sign = S(1);
      return k;
    }
    if (exact_value(a[k], -1.0)) {
      sign = S(-1);
      return k;
    }
  }
  return -1;
}

/// Whether E is exactly the identity (the template's X_T have no rotation).
template <typename S>
inline bool is_identity(const Mat3<S>& E) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (!exact_value(E(r, c), r == c ? 1.0 : 0.0)) return false;
  return true;
}

/// For a tree given by parent indices (parent[i] < i, -1 for roots): one
/// past the last index of each body's subtree when every subtree is the
/// contiguous range [i, end[i]) (depth-first numbering); empty when some is
/// not. CRBA then fills each row of the mass matrix as one dense product.
inline std::vector<int> contiguous_subtree_ends(const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  std::vector<int> size(n, 1);
  for (int i = n - 1; i >= 0; --i)
    if (parent[i] >= 0) size[parent[i]] += size[i];
  std::vector<int> end(n);
  for (int i = 0; i < n; ++i) end[i] = i + size[i];
  // Each range has exactly size[j] slots and holds only members (every body
  // lies inside the ranges of all its ancestors), so range == subtree.
  for (int i = 0; i < n; ++i)
    for (int j = parent[i]; j >= 0; j = parent[j])
      if (!(j < i && i < end[j])) return {};
  return end;
}

}  // namespace bodytwin::detail
