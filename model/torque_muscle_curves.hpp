#pragma once
/// \file
/// The characteristic curves of a torque muscle, built as C2 quintic Bézier
/// chains (bezier_curve.hpp) from the published parameters. All curves are
/// normalized: torque / τiso against angle [rad] or normalized velocity
/// ωn = ω/ωmax (positive = concentric). Facts and constructions:
/// Millard et al. 2013 (J Biomech Eng 135:021005): Millard's formulation of the
/// Anderson et al. 2007 data, as in RBDL's Millard2016TorqueMuscle.

#include <string>

#include "model/bezier_curve.hpp"

namespace bodytwin {

/// Anderson-style active torque–angle curve, close to cos(c2·(θ − c3)):
/// 4 sections, curviness 0.5, knots at c3 + {−1.05, −0.95, 0, 0.95, 1.05}·π/(2·c2)
/// with the cosine's values and slopes (zero at the ends and the peak).
/// tA(c3) = 1. `c2` [1/rad] > 0, `c3` = peak angle [rad].
SegmentedQuinticBezier anderson_active_curve(double c2, double c3, const std::string& name = "active curve");

/// Gaussian-style active curve, close to exp(−(θ − θp)²/(2σ²)): knots θp ± w,
/// θp ± σ, θp with w = σ·√(−2 ln 0.001), values {0, e^−½, 1, e^−½, 0} and the
/// Gaussian's slopes (zero at the ends), curviness 0.5. σ [rad] > 0.
SegmentedQuinticBezier gaussian_active_curve(double theta_peak, double sigma, const std::string& name = "active curve");

/// Torque–velocity curve in ωn: a flat eccentric plateau tV = tv_eccentric
/// for ωn ≤ −0.9, then through (0, 1) and (0.9, h(0.9)) to (1, 0) with zero
/// slope, following the Hill hyperbola h(ω) = a(1 − ω)/(a + ω),
/// a = 0.5·tV½/(0.5 − tV½), so that h(0.5) = tv_half. The eccentric sections
/// use c = 0.7; the concentric sections' c is fitted to h by the bracketing
/// search of the reference file. Requires 0 < tv_half < 0.5 and
/// 1 < tv_eccentric < 1 + 0.9·(1 + a)/a (else the eccentric corner is invalid).
SegmentedQuinticBezier torque_velocity_curve(double tv_eccentric, double tv_half,
                                             const std::string& name = "velocity curve");

/// The concentric c found by the search (exposed for tests and documentation).
double torque_velocity_concentric_c(double tv_half);

/// Anderson passive curve for one exponential term b·e^(kθ) [N·m] (b > 0,
/// k ≠ 0), normalized by `tau_ref` [N·m] (the τiso the curve is built for):
/// knots where the exponential equals τref (tP = 1), 0.01·τref and their
/// geometric middle (x2 = (x1 + x3)/2), and a foot x0 = x1 − 2/k with
/// value and slope 0; 3 sections, c = 0.7. Rising for k > 0, falling for k < 0.
SegmentedQuinticBezier anderson_passive_curve(double b, double k, double tau_ref,
                                              const std::string& name = "passive curve");

/// Passive curve from two angles (the Gymnast form): tP(θ0) = 0 with zero
/// slope, tP(θ1) = 1 with stiffness k = 4.6/(θ1 − θ0) (an exponential rising
/// from 1 % to 1 over θ1 − θ0 has this slope), and in between a knot where
/// tP = 0.01 with 1 % of that stiffness, placed 2/k from θ0 (as the foot of
/// the Anderson curve). 2 sections, curviness 0.5. θ1 > θ0 rises, θ1 < θ0 falls.
/// The placement of the middle knot is bodytwin's choice (the reference fixes
/// only the end values and stiffnesses).
SegmentedQuinticBezier angle_passive_curve(double theta_zero, double theta_one,
                                           const std::string& name = "passive curve");

}  // namespace bodytwin
