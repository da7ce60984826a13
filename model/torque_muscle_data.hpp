#pragma once
/// \file
/// Published torque-muscle parameter sets, as data:
///
/// - "anderson2007": Anderson, Madigan & Nussbaum (2007), "Maximum voluntary
///   joint torque as a function of joint angle and angular velocity: model
///   development and application to the lower limb", J Biomech 40:3105–3113,
///   Table 3, young males. Scaled by the subject: τiso = c1·m·h·9.81,
///   ωmax = |2·c4·c5/(c5 − 3·c4)|, θpeak = c3, tV(½) = min(TV(ωmax/2), 0.45)
///   with Anderson's TV, tV(−1) = 1.1 + 0.2·c6, Anderson active curve with
///   c2, c3 and the passive exponential term with b > 0 (none if neither is).
/// - "gymnast": the whole-body "Gymnast" set of RBDL's torque-muscle addon
///   (Gaussian active curves, angle-defined passive curves; not scaled by the
///   subject), plus lumbar τiso; the lumbar curve shapes are the unit ones and
///   the lumbar ωmax comes from "lifting2017".
/// - "lifting2017": τiso and ωmax of the trunk, neck and arm muscles used by
///   Millard, Sreenivasa & Mombaur (2017), Front Robot AI 4:41
///   (data/muscles/lifting2017_muscleProperties.csv, MIT), with unit curve shapes.
/// - "unit": a unit extensor and flexor (τiso 1 N·m, ωmax 1 rad/s, θpeak 0,
///   σ 1 rad, tV(−1) 1.1, tV(½) 0.25, passive 0 at 0 and 1 at +1 (extensor)
///   or −1 (flexor) rad) for joints without data; scale τiso/ωmax as needed.
///
/// Angle conventions of all sets (Anderson's): hip 0 = standing, flexion
/// positive; knee 0 = full extension, flexion positive; ankle 0 = foot
/// perpendicular to the shank, dorsiflexion positive; trunk, neck and arm
/// flexion positive. Velocities are positive when concentric. The returned
/// muscles have sθ = +1, q0 = 0 and the torque sign of their action in that
/// convention (extensors −1, flexors +1); the full-body set maps them onto the
/// template's DoFs (muscle_set.hpp).

#include <string>
#include <vector>

#include "model/torque_muscle.hpp"

namespace bodytwin {

/// One row of Anderson et al. (2007) Table 3 (angles in rad, velocities in rad/s).
struct Anderson2007Row {
  const char* muscle;  ///< hip_extension, hip_flexion, knee_extension, ...
  double c1, c2, c3, c4, c5, c6, b1, k1, b2, k2;
};

/// Table 3, young males (6 rows).
const std::vector<Anderson2007Row>& anderson2007_young_males();

/// τiso = c1·m·h·9.81 [N·m] for subject mass [kg] and height [m].
double anderson2007_tau_iso(const Anderson2007Row& r, double mass_kg, double height_m);
/// ωmax = |2·c4·c5/(c5 − 3·c4)| [rad/s].
double anderson2007_omega_max(const Anderson2007Row& r);
/// Anderson's concentric torque–velocity TV(ω) = (2c4c5 + ω(c5 − 3c4))/(2c4c5 + ω(2c5 − 4c4)).
double anderson2007_tv(const Anderson2007Row& r, double omega);
/// A muscle from one row for a subject (see the file comment). Throws InputError on bad mass/height.
TorqueMuscleParams anderson2007_muscle(const Anderson2007Row& r, double mass_kg, double height_m);

/// Names of the data sets: anderson2007, gymnast, lifting2017, unit.
std::vector<std::string> muscle_data_sets();
/// Muscle names of one set (e.g. hip_extension; unit: extensor, flexor).
/// Throws InputError for an unknown set.
std::vector<std::string> muscle_data_set_muscles(const std::string& set);
/// One muscle of a set for a subject (mass/height only used by anderson2007).
/// Throws InputError naming the set or muscle and the valid choices.
TorqueMuscleParams muscle_from_data_set(const std::string& set, const std::string& muscle, double mass_kg,
                                        double height_m);

}  // namespace bodytwin
