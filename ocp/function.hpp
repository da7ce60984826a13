#pragma once
/// \file
/// User functions of an optimal-control problem, written once as a templated
/// functor and evaluated both with `double` and with the forward-mode AD scalar
/// `ocp::Jet` (ceres::Jet), so every derivative the solver needs is exact (no
/// finite differences).
///
/// A *node function* has the signature
///
///     template <typename T>
///     void operator()(const T& t, const T* x, const T* u, const T* p, T* out) const;
///
/// - `t`  stage-local time [s] (0 at the start of the stage),
/// - `x`  differential states (problem.nx() values),
/// - `u`  controls (problem.nu() values),
/// - `p`  global parameters (problem.np() values; may be nullptr when np = 0),
/// - `out` the `dim` results to write.
///
/// The same signature serves ODE right-hand sides (out = ẋ), Lagrange
/// integrands, Mayer terms, path and point constraints, least-squares residuals
/// and stage transitions. A generic lambda works too:
///
///     ocp::NodeFunction ode(2, [](const auto& t, const auto* x, const auto* u,
///                                 const auto* p, auto* xdot) {
///       xdot[0] = x[1];
///       xdot[1] = u[0];
///     });
///
/// A *link function* couples two nodes (periodicity, symmetry):
///
///     template <typename T>
///     void operator()(const T* xa, const T* xb, const T* p, T* out) const;
///
/// User functions must be pure (no hidden state that changes results between
/// calls) and must not throw; they may keep mutable scratch space (e.g. a
/// DataTpl<T> workspace) because the solver calls them from one thread only.

#include <functional>
#include <type_traits>
#include <utility>

#include "ocp/jet2.hpp"

namespace bodytwin::ocp {

// kJetSize (directions per AD pass; larger problems are differentiated in
// several passes: chunked forward mode), Jet and the second-order Jet2 are
// defined in ocp/jet2.hpp.

/// Tag: the function can also be evaluated with Jet2 (second derivatives), as
/// HessianApproximation::Exact needs. Opt-in, because a functor with a typed
/// workspace per scalar (PerScalar) needs a Jet2 workspace too:
///
///     NodeFunction ode(4, CartPole{}, SecondOrder{});
struct SecondOrder {};

template <typename T>
using NodeSignature = void(const T& t, const T* x, const T* u, const T* p, T* out);

/// An analytic Jacobian of a node function: writes the dim values `out` and
/// J (dim × (nx + nu + np + 1), row-major, columns x | u | p | t) at one
/// point, np being the problem's parameter count. The fixed-step integrators
/// then propagate sensitivities with it instead of running the function on
/// Jets (ocp/integrator.hpp).
using NodeJacobian =
    std::function<void(double t, const double* x, const double* u, const double* p, int np, double* out, double* J)>;
template <typename T>
using LinkSignature = void(const T* xa, const T* xb, const T* p, T* out);

/// out (dim values) = f(t, x, u, p), callable with double and Jet.
class NodeFunction {
 public:
  NodeFunction() = default;
  /// `f` must be callable with both scalar types (a templated operator() or a
  /// generic lambda). `dim` is the number of outputs.
  template <typename F>
  NodeFunction(int dim, F f) : dim_(dim), d_(f), j_(std::move(f)) {}
  /// Also callable with Jet2 (see SecondOrder).
  template <typename F>
  NodeFunction(int dim, F f, SecondOrder) : dim_(dim), d_(f), j_(f), h_(std::move(f)) {}

  int dim() const { return dim_; }
  bool empty() const { return !d_; }
  bool second_order() const { return static_cast<bool>(h_); }
  void operator()(const double& t, const double* x, const double* u, const double* p, double* out) const {
    d_(t, x, u, p, out);
  }
  /// Attaches an analytic Jacobian (see NodeJacobian); it must agree with the function.
  NodeFunction& with_jacobian(NodeJacobian j) {
    jac_ = std::move(j);
    return *this;
  }
  bool has_jacobian() const { return static_cast<bool>(jac_); }
  void jacobian(double t, const double* x, const double* u, const double* p, int np, double* out, double* J) const {
    jac_(t, x, u, p, np, out, J);
  }
  void operator()(const Jet& t, const Jet* x, const Jet* u, const Jet* p, Jet* out) const { j_(t, x, u, p, out); }
  /// Only if second_order().
  void operator()(const Jet2& t, const Jet2* x, const Jet2* u, const Jet2* p, Jet2* out) const { h_(t, x, u, p, out); }

 private:
  int dim_ = 0;
  std::function<NodeSignature<double>> d_;
  std::function<NodeSignature<Jet>> j_;
  std::function<NodeSignature<Jet2>> h_;
  NodeJacobian jac_;
};

/// out (dim values) = g(xa, xb, p), callable with double and Jet.
class LinkFunction {
 public:
  LinkFunction() = default;
  template <typename F>
  LinkFunction(int dim, F f) : dim_(dim), d_(f), j_(std::move(f)) {}
  template <typename F>
  LinkFunction(int dim, F f, SecondOrder) : dim_(dim), d_(f), j_(f), h_(std::move(f)) {}

  int dim() const { return dim_; }
  bool empty() const { return !d_; }
  bool second_order() const { return static_cast<bool>(h_); }
  void operator()(const double* xa, const double* xb, const double* p, double* out) const { d_(xa, xb, p, out); }
  void operator()(const Jet* xa, const Jet* xb, const Jet* p, Jet* out) const { j_(xa, xb, p, out); }
  void operator()(const Jet2* xa, const Jet2* xb, const Jet2* p, Jet2* out) const { h_(xa, xb, p, out); }

 private:
  int dim_ = 0;
  std::function<LinkSignature<double>> d_;
  std::function<LinkSignature<Jet>> j_;
  std::function<LinkSignature<Jet2>> h_;
};

/// Holds one object per scalar type, for functors that need typed workspace
/// (e.g. a ModelTpl<T> and DataTpl<T> for forward dynamics):
/// `PerScalar<MyWork> w{MyWork<double>(...), MyWork<Jet>(...)}; w.get<T>()`.
template <template <typename> class W>
struct PerScalar {
  W<double> d;
  W<Jet> j;
  template <typename T>
  W<T>& get() {
    if constexpr (std::is_same_v<T, double>)
      return d;
    else
      return j;
  }
};

}  // namespace bodytwin::ocp
