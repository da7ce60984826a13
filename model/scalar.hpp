#pragma once
/// \file
/// Getting the plain value out of a scalar that may be an AD type (ceres::Jet).

#include <type_traits>

namespace bodytwin {

template <typename S, typename = void>
struct ScalarValue {
  static double get(const S& s) { return static_cast<double>(s); }
};
/// Jets (and any type with a public member `a` holding the value).
template <typename S>
struct ScalarValue<S, std::void_t<decltype(std::declval<S>().a)>> {
  static double get(const S& s) { return ScalarValue<std::decay_t<decltype(s.a)>>::get(s.a); }
};

template <typename S>
inline double scalar_value(const S& s) {
  return ScalarValue<S>::get(s);
}

}  // namespace bodytwin
