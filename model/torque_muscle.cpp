#include "model/torque_muscle.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"
#include "model/torque_muscle_curves.hpp"

namespace bodytwin {

namespace {

std::string num(double v) { return format_significant(v, 6); }

}  // namespace

std::string TorqueMuscleParams::validate() const {
  const std::string who = "torque muscle '" + (name.empty() ? std::string("(unnamed)") : name) + "': ";
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(finite(tau_iso) && tau_iso > 0)) return who + "tau_iso = " + num(tau_iso) + " N·m must be positive";
  if (!(finite(omega_max) && omega_max > 0)) return who + "omega_max = " + num(omega_max) + " rad/s must be positive";
  if (!finite(angle_offset)) return who + "angle_offset must be finite";
  if (angle_sign != 1 && angle_sign != -1) return who + "angle_sign must be +1 or -1";
  if (torque_sign != 1 && torque_sign != -1) return who + "torque_sign must be +1 or -1";
  if (!finite(theta_peak)) return who + "theta_peak must be finite";
  if (!(finite(active_width) && active_width > 0))
    return who + "active curve width (" + std::string(active == ActiveCurveKind::Anderson ? "c2" : "sigma") +
           ") = " + num(active_width) + " must be positive";
  if (!(finite(active_angle_scale) && active_angle_scale > 0))
    return who + "active_angle_scale = " + num(active_angle_scale) + " must be positive";
  if (!(finite(tv_half) && tv_half > 0 && tv_half < 0.5))
    return who + "tv_half = " + num(tv_half) + " must lie in (0, 0.5)";
  if (!(finite(tv_eccentric) && tv_eccentric > 1))
    return who + "tv_eccentric = " + num(tv_eccentric) + " must be greater than 1";
  if (passive == PassiveCurveKind::Anderson) {
    if (!(finite(passive_b) && passive_b > 0))
      return who + "Anderson passive b = " + num(passive_b) + " must be positive";
    if (!(finite(passive_k) && passive_k != 0)) return who + "Anderson passive k must be non-zero";
    if (!(finite(passive_tau_ref) && passive_tau_ref > 0))
      return who + "Anderson passive tau_ref = " + num(passive_tau_ref) + " must be positive";
  } else if (passive == PassiveCurveKind::Angles) {
    if (!(finite(passive_theta_zero) && finite(passive_theta_one) &&
          std::abs(passive_theta_one - passive_theta_zero) > 1e-6))
      return who + "passive angles are inconsistent: theta_zero = " + num(passive_theta_zero) +
             " and theta_one = " + num(passive_theta_one) + " rad must be finite and differ";
  }
  if (!finite(passive_angle_shift)) return who + "passive_angle_shift must be finite";
  if (!(finite(damping) && damping >= 0)) return who + "damping = " + num(damping) + " must be non-negative";
  for (double l : {active_blend, velocity_blend, passive_blend})
    if (!(finite(l) && l >= 0 && l <= 1)) return who + "blending variables must lie in [0, 1]";
  return "";
}

TorqueMuscle::TorqueMuscle(const TorqueMuscleParams& p) : params_(p) {
  const std::string err = p.validate();
  if (!err.empty()) throw ModelError(err);
  const std::string n = "torque muscle '" + p.name + "'";
  active_ = p.active == ActiveCurveKind::Anderson ? anderson_active_curve(p.active_width, p.theta_peak, n + " active")
                                                  : gaussian_active_curve(p.theta_peak, p.active_width, n + " active");
  velocity_ = torque_velocity_curve(p.tv_eccentric, p.tv_half, n + " velocity");
  tv_at_minus_one_ = velocity_.eval(-1.0).y;
  if (p.passive == PassiveCurveKind::Anderson)
    passive_ = anderson_passive_curve(p.passive_b, p.passive_k, p.passive_tau_ref, n + " passive");
  else if (p.passive == PassiveCurveKind::Angles)
    passive_ = angle_passive_curve(p.passive_theta_zero, p.passive_theta_one, n + " passive");
}

TorqueMuscle::Params TorqueMuscle::param_array() const {
  const TorqueMuscleParams& p = params_;
  return {p.tau_iso, p.omega_max,    p.angle_offset,   p.active_angle_scale, p.passive_angle_shift,
          p.damping, p.active_blend, p.velocity_blend, p.passive_blend};
}

void TorqueMuscle::set_param_array(const Params& a) {
  TorqueMuscleParams p = params_;
  p.tau_iso = a[kTauIso];
  p.omega_max = a[kOmegaMax];
  p.angle_offset = a[kAngleOffset];
  p.active_angle_scale = a[kActiveAngleScale];
  p.passive_angle_shift = a[kPassiveAngleShift];
  p.damping = a[kDamping];
  p.active_blend = a[kActiveBlend];
  p.velocity_blend = a[kVelocityBlend];
  p.passive_blend = a[kPassiveBlend];
  const std::string err = p.validate();
  if (!err.empty()) throw ModelError(err);
  params_ = p;
}

TorqueMuscleEval TorqueMuscle::evaluate(double q, double qdot, double a) const {
  const TorqueMuscleParams& p = params_;
  const double s_theta = p.angle_sign, s_tau = p.torque_sign;
  TorqueMuscleEval r;
  r.fiber_angle = s_theta * (q - p.angle_offset);
  r.omega_norm = s_tau * qdot / p.omega_max;
  const double theta_a = (r.fiber_angle - p.theta_peak) / p.active_angle_scale + p.theta_peak;
  // Only values and slopes enter τ and its derivatives (no curvature).
  const CurvePoint A = active_.eval_slope(theta_a);
  const CurvePoint V = velocity_.eval_slope(r.omega_norm);
  CurvePoint P;
  if (!passive_.empty()) P = passive_.eval_slope(r.fiber_angle - p.passive_angle_shift);
  r.ta = (1 - p.active_blend) * A.y + p.active_blend;
  r.tv = (1 - p.velocity_blend) * V.y + p.velocity_blend * tv_at_minus_one_;
  r.tp = (1 - p.passive_blend) * P.y;
  const double damp = 1 - p.damping * r.omega_norm;
  r.fiber_torque = p.tau_iso * (a * r.ta * r.tv + r.tp * damp);
  r.joint_torque = s_tau * r.fiber_torque;
  // Chain rule: dθf/dq = sθ, dθA/dq = sθ/sA, dωn/dq̇ = sτ/ωmax.
  const double dta = (1 - p.active_blend) * A.dy * s_theta / p.active_angle_scale;
  const double dtp = (1 - p.passive_blend) * P.dy * s_theta;
  const double dtv = (1 - p.velocity_blend) * V.dy * s_tau / p.omega_max;
  r.dtau_dq = s_tau * p.tau_iso * (a * dta * r.tv + dtp * damp);
  r.dtau_dqdot = s_tau * p.tau_iso * (a * r.ta * dtv - r.tp * p.damping * s_tau / p.omega_max);
  r.dtau_da = s_tau * p.tau_iso * r.ta * r.tv;
  return r;
}

ActivationForTorque TorqueMuscle::activation_for_torque(double tau, double q, double qdot) const {
  const TorqueMuscleEval e = evaluate(q, qdot, 0.0);
  ActivationForTorque r;
  const double gain = e.ta * e.tv;
  if (!(std::abs(gain) > 1e-12)) return r;
  const double fiber = params_.torque_sign * tau;
  r.activation = (fiber / params_.tau_iso - e.tp * (1 - params_.damping * e.omega_norm)) / gain;
  r.valid = std::isfinite(r.activation);
  r.feasible = r.valid && r.activation >= -1e-9 && r.activation <= 1 + 1e-9;  // round-off at 0 and 1
  return r;
}

}  // namespace bodytwin
