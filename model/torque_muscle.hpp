#pragma once
/// \file
/// A "torque muscle": the lumped torque of all muscles that turn one DoF in
/// one direction, as a function of joint angle q [rad], joint velocity q̇
/// [rad/s] and activation a ∈ [0, 1]. Formulation of Millard's torque muscle
/// (RBDL `Millard2016TorqueMuscle`) on Anderson et al. (2007) data, so that
/// parameter sets move between bodytwin and RBDL-based work (Millard et al.
/// 2013, J Biomech Eng 135:021005; Anderson et al. 2007, J Biomech 40:3105-3113):
///
///   fiber angle      θf = sθ·(q − q0)
///   fiber velocity   ωf = sτ·q̇  (positive = concentric),  ωn = ωf/ωmax
///   active angle     θA = (θf − θpeak)/sA + θpeak
///   blended curves   tA = (1−λA)·A(θA) + λA·1
///                    tV = (1−λV)·V(ωn) + λV·V(−1)
///                    tP = (1−λP)·P(θf − ΔP)
///   fiber torque     τf = τiso·[a·tA·tV + tP·(1 − β·ωn)]
///   joint torque     τ  = sτ·τf   [N·m, acting on q]
///   inverse          a  = (τf/τiso − tP·(1 − β·ωn)) / (tA·tV)
///
/// A, V, P are the normalized curves of torque_muscle_curves.hpp, fixed when
/// the muscle is built. Everything that identification may fit (τiso, ωmax,
/// q0, sA, ΔP, β, λA, λV, λP) stays outside the curves and is available as a
/// plain array (`TorqueMuscle::Params`), so a Ceres cost can take it as a
/// parameter block and evaluate `joint_torque<ceres::Jet>(p, q, q̇, a)`.

#include <array>
#include <string>

#include "model/bezier_curve.hpp"

namespace bodytwin {

enum class ActiveCurveKind { Anderson, Gaussian };
enum class PassiveCurveKind { None, Anderson, Angles };

/// Everything that defines one torque muscle (plain data; JSON in muscle_set.hpp).
struct TorqueMuscleParams {
  std::string name;    ///< unique within a set, e.g. "hip_flexion_r.extensor"
  std::string dof;     ///< model DoF it acts on (empty for a stand-alone muscle)
  std::string source;  ///< where the numbers come from (citation)

  double tau_iso = 1.0;    ///< τiso: maximum isometric torque [N·m], > 0
  double omega_max = 1.0;  ///< ωmax: maximum concentric angular velocity [rad/s], > 0

  double angle_offset = 0.0;  ///< q0 [rad]
  int angle_sign = 1;         ///< sθ = ±1: fiber angle θf = sθ·(q − q0)
  int torque_sign = 1;        ///< sτ = ±1: joint torque = sτ·τf; fiber velocity ωf = sτ·q̇

  ActiveCurveKind active = ActiveCurveKind::Gaussian;
  double theta_peak = 0.0;          ///< fiber angle of peak active torque [rad] (Anderson c3)
  double active_width = 1.0;        ///< Anderson: c2 [1/rad]; Gaussian: σ [rad]; > 0
  double active_angle_scale = 1.0;  ///< sA > 0: widens (> 1) the active curve about θpeak

  double tv_eccentric = 1.1;  ///< tV(−1): eccentric plateau, > 1
  double tv_half = 0.25;      ///< tV(½): concentric torque at ωmax/2, in (0, 0.5)

  PassiveCurveKind passive = PassiveCurveKind::Angles;
  double passive_b = 0.0;            ///< Anderson: b of b·e^(kθ) [N·m], > 0
  double passive_k = 0.0;            ///< Anderson: k [1/rad], ≠ 0
  double passive_tau_ref = 0.0;      ///< Anderson: τiso the curve is normalized by [N·m]
  double passive_theta_zero = 0.0;   ///< Angles: fiber angle where tP = 0 [rad]
  double passive_theta_one = 1.0;    ///< Angles: fiber angle where tP = 1 [rad]
  double passive_angle_shift = 0.0;  ///< ΔP [rad]: shifts the passive curve along θf

  double damping = 0.1;  ///< β ≥ 0: normalized damping of the passive term
  double active_blend = 0.0, velocity_blend = 0.0, passive_blend = 0.0;  ///< λA, λV, λP ∈ [0, 1]

  /// Empty if usable; otherwise one line naming the muscle and the bad field.
  std::string validate() const;
};

/// Parts of one evaluation (all for the given q, q̇, a).
struct TorqueMuscleEval {
  double joint_torque = 0;        ///< τ = sτ·τf [N·m]
  double fiber_torque = 0;        ///< τf [N·m]
  double ta = 0, tv = 0, tp = 0;  ///< blended normalized curves
  double fiber_angle = 0;         ///< θf [rad]
  double omega_norm = 0;          ///< ωn
  double dtau_dq = 0;             ///< ∂τ/∂q [N·m/rad]
  double dtau_dqdot = 0;          ///< ∂τ/∂q̇ [N·m·s/rad]
  double dtau_da = 0;             ///< ∂τ/∂a [N·m]
};

/// Result of the activation inverse.
struct ActivationForTorque {
  double activation = 0;  ///< a that produces the torque (may lie outside [0, 1])
  bool valid = false;     ///< false when tA·tV ≈ 0: no activation can change the torque
  bool feasible = false;  ///< valid and 0 ≤ a ≤ 1 (within 1e-9)
};

class TorqueMuscle {
 public:
  /// Indices of the adjustable parameters in `Params`.
  enum Param {
    kTauIso = 0,         ///< τiso [N·m]
    kOmegaMax,           ///< ωmax [rad/s]
    kAngleOffset,        ///< q0 [rad]
    kActiveAngleScale,   ///< sA
    kPassiveAngleShift,  ///< ΔP [rad]
    kDamping,            ///< β
    kActiveBlend,        ///< λA
    kVelocityBlend,      ///< λV
    kPassiveBlend,       ///< λP
    kNumParams
  };
  using Params = std::array<double, kNumParams>;

  TorqueMuscle() = default;
  /// Validates `p` and builds its curves; throws ModelError with the validate() message.
  explicit TorqueMuscle(const TorqueMuscleParams& p);

  const TorqueMuscleParams& params() const { return params_; }
  const std::string& name() const { return params_.name; }
  /// The adjustable parameters (see `Param`).
  Params param_array() const;
  /// Sets them (validated like the constructor; the curves do not change).
  void set_param_array(const Params& p);

  const SegmentedQuinticBezier& active_curve() const { return active_; }
  const SegmentedQuinticBezier& velocity_curve() const { return velocity_; }
  /// Empty when the muscle has no passive curve (PassiveCurveKind::None).
  const SegmentedQuinticBezier& passive_curve() const { return passive_; }

  /// Joint torque [N·m] for adjustable parameters `p` (kNumParams values; for
  /// Ceres: a parameter block), angle q [rad], velocity q̇ [rad/s], activation a.
  /// T = double or ceres::Jet.
  template <typename T>
  T joint_torque(const T* p, const T& q, const T& qdot, const T& a) const;
  /// The same with the muscle's own parameters.
  template <typename T>
  T joint_torque(const T& q, const T& qdot, const T& a) const;

  /// Torque, curve values and analytic partial derivatives.
  TorqueMuscleEval evaluate(double q, double qdot, double a) const;
  /// The activation for which the muscle produces joint torque `tau` [N·m].
  ActivationForTorque activation_for_torque(double tau, double q, double qdot) const;

 private:
  TorqueMuscleParams params_;
  SegmentedQuinticBezier active_, velocity_, passive_;
  double tv_at_minus_one_ = 1;  ///< V(−1), the velocity blend's target
};

// ----------------------------------------------------------------------------
template <typename T>
T TorqueMuscle::joint_torque(const T* p, const T& q, const T& qdot, const T& a) const {
  const double s_theta = params_.angle_sign, s_tau = params_.torque_sign;
  const T theta_f = T(s_theta) * (q - p[kAngleOffset]);
  const T omega_n = T(s_tau) * qdot / p[kOmegaMax];
  const T theta_a = (theta_f - T(params_.theta_peak)) / p[kActiveAngleScale] + T(params_.theta_peak);
  const T one(1.0);
  const T ta = (one - p[kActiveBlend]) * active_.value(theta_a) + p[kActiveBlend];
  const T tv = (one - p[kVelocityBlend]) * velocity_.value(omega_n) + p[kVelocityBlend] * T(tv_at_minus_one_);
  T tp(0.0);
  if (!passive_.empty()) tp = (one - p[kPassiveBlend]) * passive_.value(theta_f - p[kPassiveAngleShift]);
  const T fiber = p[kTauIso] * (a * ta * tv + tp * (one - p[kDamping] * omega_n));
  return T(s_tau) * fiber;
}

template <typename T>
T TorqueMuscle::joint_torque(const T& q, const T& qdot, const T& a) const {
  const Params pd = param_array();
  std::array<T, kNumParams> p;
  for (int i = 0; i < kNumParams; ++i) p[i] = T(pd[i]);
  return joint_torque(p.data(), q, qdot, a);
}

}  // namespace bodytwin
