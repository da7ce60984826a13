#pragma once
/// \file
/// Reference problems built with the public API: worked examples for users of
/// ocp/ and the problems the tests and benchmarks solve.

#include <functional>
#include <map>
#include <string>

#include "model/model.hpp"
#include "ocp/problem.hpp"
#include "ocp/solver.hpp"

namespace bodytwin::ocp::examples {

/// ẍ = u on one stage "move" of `duration` s: states (position [m], velocity
/// [m/s]), control acceleration [m/s²]; no objective or boundary conditions.
Problem double_integrator(int intervals, double duration);

/// Rest to rest over 1 m in 1 s minimising ∫u² dt: u*(t) = 6 - 12t, J* = 12
/// (linear u and the cubic path are exact for piecewise-linear controls and RK4).
Problem min_energy_double_integrator(int intervals = 20);

/// Bryson & Ho (1975) sec. 3.11: ẍ = u, x(0) = 0, v(0) = 1, x(1) = 0,
/// v(1) = -1, path constraint x <= l, min ½∫u² dt. For l <= 1/6 the optimum
/// is J* = 4/(9l), the constraint is active on [3l, 1-3l] and u(0) = -2/(3l).
Problem bryson_denham(int intervals = 90, double l = 1.0 / 9);

/// Horizontal pendulum I θ'' = τ - k θ with a parallel spring of stiffness k
/// [N·m/rad] (the global parameter "stiffness", 0 <= k <= 4 k*), forced to
/// oscillate with period P [s]: θ(0) = A, θ'(0) = 0, θ(P/2) = -A ("half_cycle"
/// at node intervals/2, so intervals must be even), periodic, min ∫τ² dt.
/// The free oscillation does it with τ ≡ 0 at k* = I (2π/P)², so the optimum
/// is k = k*, J* = 0. `guess` (if given) starts the stiffness at k*/4.
Problem spring_pendulum(int intervals = 40, InitialGuess* guess = nullptr, double inertia = 0.5, double period = 1.0,
                        double amplitude = 0.5);

/// Cart-pole physical constants (M. Kelly, "An Introduction to Trajectory
/// Optimization", SIAM Review 59(4), 2017, sec. 6 and appendix E).
struct CartPole {
  double cart_mass = 1.0;    ///< m1 [kg]
  double pole_mass = 0.3;    ///< m2 [kg]
  double pole_length = 0.5;  ///< ℓ [m]
  double gravity = 9.81;     ///< g [m/s²]

  /// States x = [q1 cart position (m), q2 pole angle (rad, 0 = hanging down),
  /// q1', q2'], control u = horizontal force on the cart [N] (Kelly eq. E.1–E.2).
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T*, T* xdot) const {
    using std::cos;
    using std::sin;
    const T s = sin(x[1]), c = cos(x[1]);
    const double m1 = cart_mass, m2 = pole_mass, l = pole_length, g = gravity;
    const T den = m1 + m2 * (1.0 - c * c);
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = (l * m2 * s * x[3] * x[3] + u[0] + m2 * g * c * s) / den;
    xdot[3] = -(l * m2 * c * s * x[3] * x[3] + u[0] * c + (m1 + m2) * g * s) / (l * den);
  }
};

/// Swing-up of Kelly (2017) sec. 6: from rest hanging down at q1 = 0 to rest
/// upright (q2 = π) at q1 = distance after `duration`, |u| <= max_force,
/// |q1| <= max_travel, minimising ∫ u² dt.
Problem cart_pole_swing_up(int intervals = 50, double duration = 2.0, double distance = 1.0, double max_force = 20.0,
                           double max_travel = 2.0, const CartPole& cp = {});

/// A 12-DoF sagittal-plane body fixed at the ankles (feet on the ground),
/// all joints revolute about world y (x anterior, z up; positive = the distal
/// segment tilts forward): 0 ankle, 1 knee, 2 hip (both legs moving together,
/// double shank and thigh mass), 3 lumbar, 4 thoracic, 5 neck, 6–8 right
/// shoulder/elbow/wrist, 9–11 left shoulder/elbow/wrist (arms hang down at q = 0).
/// Segment masses, lengths, centres of mass and transverse radii of gyration
/// from De Leva (1996) Table 4 (male), lengths scaled by stature / 1.741 m and
/// masses by body mass.
Model planar_body_model(double body_mass = 73.0, double stature = 1.741);

/// Squat to stand with the planar body: from rest in a squat (ankle 0.5,
/// knee -1.3, hip 1.1 rad, arms 0.3 rad forward) to rest upright (q = 0) in
/// `duration` seconds, |τ_i| <= τ_max,i, minimising ∫ Σ (τ_i/τ_max,i)² dt. States and
/// controls as ModelDynamics names them. `guess` receives a straight-line
/// initial guess in joint space.
Problem squat_to_stand(int intervals, double duration, InitialGuess* guess = nullptr);

/// The squat to stand as a least-squares problem for
/// HessianApproximation::GaussNewton (same dynamics, bounds, boundary states
/// and guess): minimise the trapezoidal rule at the shooting nodes of
/// Σ (τ_i/τ_max,i)² + velocity_weight·Σ q̇_i² [velocity_weight in (rad/s)⁻²].
/// The small velocity term gives the node states curvature of their own,
/// which the Gauss–Newton Hessian (blind to the dynamics' curvature)
/// otherwise lacks: without it IPOPT's steps oscillate and stall.
Problem squat_to_stand_least_squares(int intervals, double duration, InitialGuess* guess = nullptr,
                                     double velocity_weight = 1e-4);

/// A worked example as `bodytwin ocp example NAME` and the Python module's
/// `ocp_example` solve it: the problem for a number of intervals (filling an
/// initial guess where it has one) and the solver settings it needs.
struct WorkedExample {
  int default_intervals = 0;
  std::string title;
  std::function<Problem(int intervals, InitialGuess* guess)> make;
  HessianApproximation hessian = HessianApproximation::LimitedMemory;  ///< for hessian "auto"
  double tolerance = 1e-8;                                             ///< IPOPT tol unless one is given
  int substeps = 4;                                                    ///< RK4 sub-steps per interval
};
/// By name: cartpole, double-integrator, bryson-denham, pendulum-spring, squat, squat-effort.
const std::map<std::string, WorkedExample>& worked_examples();
/// The example `name`; InputError("ocp example: unknown example 'x'; choose one of ...") otherwise.
const WorkedExample& worked_example(const std::string& name);
/// "auto" (gives `automatic`), "lbfgs", "exact", "gauss-newton" or "block-sr1";
/// InputError("<option>: 'x' is not one of ...") otherwise.
HessianApproximation parse_hessian(const std::string& text, HessianApproximation automatic, const std::string& option);
/// The solver settings `ex` is solved with: the Hessian by name (parse_hessian;
/// `option` names the setting in errors), IPOPT max_iter, tol (0: the
/// example's) and the example's RK4 sub-steps; no progress. Throws
/// InputError("ocp example: ...") for settings SolverOptions::validate refuses.
SolverOptions worked_example_options(const WorkedExample& ex, const std::string& hessian, int max_iterations,
                                     double tolerance, const std::string& option);

}  // namespace bodytwin::ocp::examples
