#pragma once
/// \file
/// Integration of one shooting interval and its exact forward sensitivities.
///
/// On interval k of a stage with duration T and N intervals, h = T/N and the
/// ODE is integrated in normalised time τ ∈ [0, 1] (t = (k + τ) h):
///
///     dz/dτ = h · [ f(t, x, u(τ), p) ; L(t, x, u(τ), p) ],   z = [x; q]
///
/// where q accumulates the Lagrange integral ∫ L dt and u(τ) = (1-τ) u_a + τ u_b
/// (piecewise linear) or u_a (piecewise constant).
///
/// Sensitivities are the exact derivatives of the discrete integrator
/// ("internal numerical differentiation", Bock 1981): the same RK scheme runs
/// on ceres::Jet scalars seeded with the inputs (x0, u_a, u_b, p, T), in chunks
/// of kJetSize directions. The adaptive method chooses its steps from the value
/// part only, so every chunk follows the same step sequence as the plain run;
/// the derivative of the step-size choice itself is neglected (it is of the
/// order of the tolerance). When the ODE's NodeFunction has an analytic
/// Jacobian (NodeFunction::with_jacobian, e.g. ModelDynamics' ABA
/// derivatives), the fixed-step methods get the same derivatives by the chain
/// rule through each RK stage instead, one Jacobian per stage (the Lagrange
/// integrand's by Jets at the stage point).

#include <string>
#include <vector>

#include "ocp/function.hpp"

namespace bodytwin::ocp {

enum class IntegratorMethod {
  Euler,  ///< explicit Euler, order 1 (cheap; for tests and rough guesses)
  RK2,    ///< explicit midpoint, order 2
  RK4,    ///< classical Runge–Kutta, order 4 (default)
  RKF45,  ///< adaptive Fehlberg 4(5) pair (Fehlberg 1969), advances with the 5th-order solution
  /// L-stable two-stage singly diagonally implicit RK, order 2 (Alexander
  /// 1977, SIAM J. Numer. Anal. 14:1006, γ = 1 − √2/2), for stiff dynamics:
  /// stable for any sub-step, where explicit RK4 needs |λ|·h < 2.78. Each
  /// stage solves K = f(z + h(Σ a_ij K_j + γK)) by simplified Newton with a
  /// finite-difference Jacobian of f at the sub-step's start; Jet scalars
  /// iterate until their derivative parts converge too, so the sensitivities
  /// are those of the discrete scheme. Fixed sub-steps (`substeps`).
  SDIRK2,
};

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::RK4;
  /// Fixed methods: number of equal sub-steps per shooting interval.
  /// RKF45: the first trial step is 1/substeps of the interval.
  int substeps = 4;
  /// RKF45 error control per component: |err_i| <= atol + rtol·|z_i|.
  double rtol = 1e-8;
  double atol = 1e-10;
  /// RKF45: maximum accepted + rejected steps per interval before giving up.
  int max_steps = 10000;

  /// Empty if valid, otherwise a one-line message naming the option.
  std::string validate() const;
};

/// What one interval integration needs; pointers stay owned by the caller.
struct IntervalSpec {
  const NodeFunction* dynamics = nullptr;
  const NodeFunction* lagrange = nullptr;  ///< nullptr or empty: no quadrature
  bool piecewise_linear = true;
  int nx = 0, nu = 0, np = 0;
  int interval = 0;   ///< k
  int intervals = 1;  ///< N
};

/// Integrates one interval with scalar T (double or Jet). x1 (nx) receives the
/// end state, q the Lagrange integral [objective units]. Returns false if the
/// adaptive method exceeded max_steps or a value became non-finite.
template <typename T>
bool integrate_interval(const IntervalSpec& spec, const IntegratorOptions& opt, const T* x0, const T* ua, const T* ub,
                        const T* p, const T& duration, T* x1, T& q);

/// Result of integrate_with_sensitivities. Columns of the Jacobians follow the
/// input order [x0 (nx) | u_a (nu) | u_b (nu, piecewise linear only) | p (np) |
/// T (1, only if with_duration)].
struct IntervalResult {
  std::vector<double> x1;   ///< end state, size nx
  double q = 0;             ///< ∫ L dt over the interval
  std::vector<double> dx1;  ///< nx × ncols, row-major
  std::vector<double> dq;   ///< ncols
  int ncols = 0;
};

/// Values and exact sensitivities of one interval (see file comment).
bool integrate_with_sensitivities(const IntervalSpec& spec, const IntegratorOptions& opt, const double* x0,
                                  const double* ua, const double* ub, const double* p, double duration,
                                  bool with_duration, IntervalResult& out);

/// Exact Hessian of Σ_r wx[r]·x1_r + wq·q (one interval's share of the
/// Lagrangian) w.r.t. the inputs [x0 | u_a | u_b | p | T] (the columns of
/// IntervalResult), ncols × ncols row-major, by second-order forward AD (Jet2)
/// through the same integrator; the dynamics (and the Lagrange integrand if
/// wq != 0) must be second-order NodeFunctions. For RKF45 the step sequence is
/// that of the plain run, as for the first derivatives.
bool integrate_hessian(const IntervalSpec& spec, const IntegratorOptions& opt, const double* x0, const double* ua,
                       const double* ub, const double* p, double duration, bool with_duration, const double* wx,
                       double wq, std::vector<double>& hessian);

}  // namespace bodytwin::ocp
