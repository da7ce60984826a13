#pragma once
/// \file
/// Reference problems built with the public API: worked examples for users of
/// ocp/ and the problems the tests and benchmarks solve.

#include "model/model.hpp"
#include "ocp/problem.hpp"
#include "ocp/solver.hpp"

namespace bodytwin::ocp::examples {

/// Cart-pole physical constants (M. Kelly, "An Introduction to Trajectory
/// Optimization", SIAM Review 59(4), 2017, sec. 6 and appendix E).
struct CartPole {
  double cart_mass = 1.0;   ///< m1 [kg]
  double pole_mass = 0.3;   ///< m2 [kg]
  double pole_length = 0.5; ///< ℓ [m]
  double gravity = 9.81;    ///< g [m/s²]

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
Problem cart_pole_swing_up(int intervals = 50, double duration = 2.0, double distance = 1.0,
                           double max_force = 20.0, double max_travel = 2.0, const CartPole& cp = {});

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

}  // namespace bodytwin::ocp::examples
