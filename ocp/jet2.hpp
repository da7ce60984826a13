#pragma once
/// \file
/// Second-order forward-mode AD scalar `ocp::Jet2` = Jet of Jets (ceres::Jet
/// nested once): value, kJetSize "inner" and kJetSize "outer" directions and
/// their mixed second derivatives. Seeding the inner directions with inputs
/// w_A and the outer ones with w_B gives ∂²y/∂w_A∂w_B in y.v[b].v[a]. Used for
/// HessianApproximation::Exact (exact Hessian of the Lagrangian).
///
/// ceres::Jet (2.1) only mixes a Jet<T> with its own T, so a nested Jet could
/// not be multiplied by a double; this header adds those mixed operators and
/// makes Jet2 constructible from a double, so user functions written for
/// `double` and `ocp::Jet` compile unchanged with Jet2.

#include <ceres/jet.h>

#include <limits>

namespace bodytwin::ocp {

constexpr int kJetSize = 8;
using Jet = ceres::Jet<double, kJetSize>;

// (Inside the class `Jet` would name the base class, hence the qualified names.)
struct Jet2 : ceres::Jet<::bodytwin::ocp::Jet, kJetSize> {
  using Base = ceres::Jet<::bodytwin::ocp::Jet, kJetSize>;
  Jet2() = default;
  Jet2(const Base& b) : Base(b) {}  // NOLINT: results of ceres operations convert back
  explicit Jet2(double value) : Base(::bodytwin::ocp::Jet(value)) {}
  explicit Jet2(const ::bodytwin::ocp::Jet& value) : Base(value) {}
};

}  // namespace bodytwin::ocp

namespace ceres {

// Mixed Jet<Jet<double>> ∘ double operators (found by ADL, also for Jet2), and
// comparisons (by value) that also accept the derived Jet2.
#define BODYTWIN_JET2_ARITH(op)                                                          \
  template <int M, int N>                                                                \
  inline Jet<Jet<double, M>, N> operator op(const Jet<Jet<double, M>, N>& f, double s) { \
    return f op Jet<double, M>(s);                                                       \
  }                                                                                      \
  template <int M, int N>                                                                \
  inline Jet<Jet<double, M>, N> operator op(double s, const Jet<Jet<double, M>, N>& f) { \
    return Jet<double, M>(s) op f;                                                       \
  }
BODYTWIN_JET2_ARITH(+)
BODYTWIN_JET2_ARITH(-)
BODYTWIN_JET2_ARITH(*)
BODYTWIN_JET2_ARITH(/)
#undef BODYTWIN_JET2_ARITH

#define BODYTWIN_JET2_CMP(op)                                                                 \
  template <int M, int N>                                                                     \
  inline bool operator op(const Jet<Jet<double, M>, N>& f, double s) {                        \
    return f.a.a op s;                                                                        \
  }                                                                                           \
  template <int M, int N>                                                                     \
  inline bool operator op(double s, const Jet<Jet<double, M>, N>& f) {                        \
    return s op f.a.a;                                                                        \
  }                                                                                           \
  template <int M, int N>                                                                     \
  inline bool operator op(const Jet<Jet<double, M>, N>& f, const Jet<Jet<double, M>, N>& g) { \
    return f.a.a op g.a.a;                                                                    \
  }
BODYTWIN_JET2_CMP(<)
BODYTWIN_JET2_CMP(<=)
BODYTWIN_JET2_CMP(>)
BODYTWIN_JET2_CMP(>=)
BODYTWIN_JET2_CMP(==)
BODYTWIN_JET2_CMP(!=)
#undef BODYTWIN_JET2_CMP

}  // namespace ceres

namespace Eigen {

template <>
struct NumTraits<bodytwin::ocp::Jet2> : NumTraits<bodytwin::ocp::Jet2::Base> {
  using Real = bodytwin::ocp::Jet2;
  using NonInteger = bodytwin::ocp::Jet2;
  using Nested = bodytwin::ocp::Jet2;
  using Literal = bodytwin::ocp::Jet2;
  static Real dummy_precision() { return Real(1e-12); }
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
};

template <typename BinaryOp>
struct ScalarBinaryOpTraits<bodytwin::ocp::Jet2, double, BinaryOp> {
  using ReturnType = bodytwin::ocp::Jet2;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, bodytwin::ocp::Jet2, BinaryOp> {
  using ReturnType = bodytwin::ocp::Jet2;
};

}  // namespace Eigen
