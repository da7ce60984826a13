#pragma once
/// \file
/// Excitation → activation dynamics of the torque muscles (Thelen 2003 form
/// as used by the seed model; Thelen 2003, J Biomech Eng 125:70-77):
///
///   ȧ = (e − a)·[e/tca + (1 − e)/tcd]   if e ≥ a  (activation)
///   ȧ = (e − a)/tcd                      if e < a  (deactivation)
///
/// e = excitation, a = activation (both dimensionless, normally in [0, 1]).
/// From a = 0 under e = 1 this is ȧ = (1 − a)/tca: a(t) = 1 − exp(−t/tca);
/// from a = 1 under e = 0, a(t) = exp(−t/tcd).
///
/// The switch makes ∂ȧ/∂e and ∂ȧ/∂a jump at e = a, which upsets
/// gradient-based optimal control (ocp/). `activation_rate_smooth` replaces
/// it by a blend with s = ½·(1 + tanh((e − a)/ε)):
///
///   ȧ = (e − a)·[s·(e/tca + (1 − e)/tcd) + (1 − s)/tcd]
///
/// which is C∞ and differs from the switch only where |e − a| ≲ 2ε (there
/// the factor (e − a) keeps the difference below 2ε·(1/tca)).
/// Both functions are templated on the scalar (double or ceres::Jet).

#include <cmath>
#include <string>

namespace bodytwin {

struct ActivationDynamicsOptions {
  /// Activation time constant tca [s]; the seed's 0.011 s (RBDL's Lua model
  /// defaults use 0.015 s).
  double tca = 0.011;
  /// Deactivation time constant tcd [s]; the seed's 0.068 s (RBDL: 0.05 s).
  double tcd = 0.068;
  /// Width ε of the smooth switch in activation_rate_smooth (dimensionless, > 0).
  double smooth_width = 0.01;

  /// Empty if usable, else a one-line message naming the bad field.
  std::string validate() const {
    if (!(std::isfinite(tca) && tca > 0)) return "activation dynamics: tca must be positive [s]";
    if (!(std::isfinite(tcd) && tcd > 0)) return "activation dynamics: tcd must be positive [s]";
    if (!(std::isfinite(smooth_width) && smooth_width > 0)) return "activation dynamics: smooth_width must be positive";
    return "";
  }
};

/// ȧ [1/s] with the exact switch.
template <typename T>
T activation_rate(const T& e, const T& a, const ActivationDynamicsOptions& o = {}) {
  if (e >= a) return (e - a) * (e / T(o.tca) + (T(1.0) - e) / T(o.tcd));
  return (e - a) / T(o.tcd);
}

/// ȧ [1/s] with the smooth blend (see the file comment).
template <typename T>
T activation_rate_smooth(const T& e, const T& a, const ActivationDynamicsOptions& o = {}) {
  using std::tanh;
  const T s = T(0.5) * (T(1.0) + tanh((e - a) / T(o.smooth_width)));
  const T rise = e / T(o.tca) + (T(1.0) - e) / T(o.tcd);
  return (e - a) * (s * rise + (T(1.0) - s) / T(o.tcd));
}

}  // namespace bodytwin
