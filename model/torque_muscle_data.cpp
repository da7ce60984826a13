#include "model/torque_muscle_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.hpp"

namespace bodytwin {

namespace {

constexpr double kGravity = 9.81;  // [m/s²], as in Anderson's normalization

// Anderson et al. (2007) J Biomech 40:3105, Table 3, young males
// (c1 c2 c3 c4 c5 c6 b1 k1 b2 k2).
const std::vector<Anderson2007Row> kYoungMales = {
    {"hip_extension", 0.161, 0.958, 0.932, 1.578, 3.19, 0.242, -1.21, -6.351, 0.476, 5.91},
    {"hip_flexion", 0.113, 0.738, -0.214, 2.095, 4.267, 0.218, 1.21, -6.351, -0.476, 5.91},
    {"knee_extension", 0.163, 1.258, 1.133, 1.517, 3.952, 0.095, 0, 0, -6.25, -4.521},
    {"knee_flexion", 0.087, 0.869, 0.522, 2.008, 5.233, 0.304, 0, 0, 6.25, -4.521},
    {"ankle_extension", 0.095, 1.391, 0.408, 0.987, 3.558, 0.295, -0.0005781, -5.819, 0.967, 6.09},
    {"ankle_flexion", 0.033, 1.51, -0.187, 0.699, 1.94, 0.828, 0.0005781, -5.819, -0.967, 6.09},
};

// The "Gymnast" set (RBDL torque-muscle addon; reference file): τiso [N·m],
// ωmax [rad/s], θpeak [rad], σ [rad], tV(−1), tV(½), θ(tP = 0), θ(tP = 1) [rad].
struct GymnastRow {
  const char* muscle;
  double tau_iso, omega_max, theta_peak, sigma, tv_ecc, tv_half, theta_p0, theta_p1;
};
const std::vector<GymnastRow> kGymnast = {
    {"hip_extension", 175.746, 9.02335, 1.06465, 1.05941, 1.1, 0.163849, 0.79158, 1.5708},
    {"hip_flexion", 157.293, 9.18043, 0.733038, 1.21999, 1.11905, 0.25, -0.0888019, -0.515207},
    {"knee_extension", 285.619, 19.2161, 0.942478, 0.509636, 1.13292, 0.115304, 2.00713, 2.70526},
    {"knee_flexion", 98.7579, 16.633, 1.02974, 1.11003, 1.12, 0.19746, 0, -0.174533},
    {"ankle_extension", 127.561, 11.7646, 0.408, 0.660752, 1.159, 0.410591, 0.0292126, 0.785398},
    {"ankle_flexion", 44.3106, 17.2746, -0.187, 0.60868, 1.2656, 0.112303, -0.523599, -1.0472},
};

// Millard, Sreenivasa & Mombaur (2017), id/muscleProperties.csv (MIT; copy in
// data/muscles/): τiso and ωmax of extensor (E) and flexor (F). Rows qIdx
// 12–17 of the 2D lifting model, whose bodies after the pelvis and legs are
// MiddleTrunk, UpperTrunk, Head, UpperArm_R, LowerArm_R, Hand_R (vuaHuman2d.lua),
// hence lumbar, thoracic, neck, shoulder, elbow, wrist.
struct StrengthRow {
  const char* joint;
  double tau_e, omega_e, tau_f, omega_f;
};
const std::vector<StrengthRow> kLifting2017 = {
    {"lumbar", 614.41417726307088, 7.98695, 211.65, 19.231},
    {"thoracic", 614.41417726307088, 7.98695, 211.65, 19.231},
    {"neck", 50.0, 9.02335, 50.0, 9.18043},
    {"shoulder", 127.401, 16.249, 91.1388, 19.0764},
    {"elbow", 69.8728, 18.45, 101.384, 18.1},
    {"wrist", 31.4217, 18.02, 23.8345, 21.77},
};
// Gymnast lumbar τiso (reference file); lumbar ωmax from kLifting2017.
constexpr double kGymnastLumbarExtension = 687.864, kGymnastLumbarFlexion = 211.65;

bool is_extensor(const std::string& muscle) { return muscle.find("extension") != std::string::npos; }

/// The unit extensor (sτ = −1) or flexor (sτ = +1).
TorqueMuscleParams unit_muscle(bool extensor) {
  TorqueMuscleParams p;
  p.tau_iso = 1.0;
  p.omega_max = 1.0;
  p.torque_sign = extensor ? -1 : 1;
  p.active = ActiveCurveKind::Gaussian;
  p.theta_peak = 0.0;
  p.active_width = 1.0;
  p.tv_eccentric = 1.1;
  p.tv_half = 0.25;
  p.passive = PassiveCurveKind::Angles;
  p.passive_theta_zero = 0.0;
  // An extensor is stretched by flexion (positive angles), a flexor by extension.
  p.passive_theta_one = extensor ? 1.0 : -1.0;
  p.source = std::string("unit ") + (extensor ? "extensor" : "flexor") +
             " (tau_iso 1, omega_max 1, theta_peak 0, sigma 1, 1.1, 0.25, 0, " + (extensor ? "+1" : "-1") + ")";
  return p;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

const std::vector<Anderson2007Row>& anderson2007_young_males() { return kYoungMales; }

double anderson2007_tau_iso(const Anderson2007Row& r, double mass_kg, double height_m) {
  return r.c1 * mass_kg * height_m * kGravity;
}

double anderson2007_omega_max(const Anderson2007Row& r) { return std::abs(2.0 * r.c4 * r.c5 / (r.c5 - 3.0 * r.c4)); }

double anderson2007_tv(const Anderson2007Row& r, double w) {
  return (2.0 * r.c4 * r.c5 + w * (r.c5 - 3.0 * r.c4)) / (2.0 * r.c4 * r.c5 + w * (2.0 * r.c5 - 4.0 * r.c4));
}

TorqueMuscleParams anderson2007_muscle(const Anderson2007Row& r, double mass_kg, double height_m) {
  if (!(std::isfinite(mass_kg) && mass_kg > 0)) throw InputError("subject mass must be positive [kg]");
  if (!(std::isfinite(height_m) && height_m > 0)) throw InputError("subject height must be positive [m]");
  TorqueMuscleParams p;
  p.name = r.muscle;
  p.source = std::string("Anderson et al. 2007 J Biomech 40:3105, Table 3 young males, ") + r.muscle +
             ", scaled to m = " + std::to_string(mass_kg) + " kg, h = " + std::to_string(height_m) + " m";
  p.tau_iso = anderson2007_tau_iso(r, mass_kg, height_m);
  p.omega_max = anderson2007_omega_max(r);
  p.torque_sign = is_extensor(r.muscle) ? -1 : 1;
  p.active = ActiveCurveKind::Anderson;
  p.theta_peak = r.c3;
  p.active_width = r.c2;
  p.tv_half = std::min(anderson2007_tv(r, 0.5 * p.omega_max), 0.45);
  p.tv_eccentric = 1.1 + 0.2 * r.c6;
  // Keep the exponential term with b > 0 (Anderson's fits add a small term of
  // the opposite sign that belongs to the antagonist).
  if (r.b1 > 0 || r.b2 > 0) {
    p.passive = PassiveCurveKind::Anderson;
    p.passive_b = r.b1 > 0 ? r.b1 : r.b2;
    p.passive_k = r.b1 > 0 ? r.k1 : r.k2;
    p.passive_tau_ref = p.tau_iso;
  } else {
    p.passive = PassiveCurveKind::None;
  }
  return p;
}

std::vector<std::string> muscle_data_sets() { return {"anderson2007", "gymnast", "lifting2017", "unit"}; }

std::vector<std::string> muscle_data_set_muscles(const std::string& set) {
  std::vector<std::string> names;
  if (set == "anderson2007") {
    for (const auto& r : kYoungMales) names.push_back(r.muscle);
  } else if (set == "gymnast") {
    for (const auto& r : kGymnast) names.push_back(r.muscle);
    names.push_back("lumbar_extension");
    names.push_back("lumbar_flexion");
  } else if (set == "lifting2017") {
    for (const auto& r : kLifting2017) {
      names.push_back(std::string(r.joint) + "_extension");
      names.push_back(std::string(r.joint) + "_flexion");
    }
  } else if (set == "unit") {
    names = {"extensor", "flexor"};
  } else {
    throw InputError("--set: unknown muscle data set '" + set + "'; use one of " + join(muscle_data_sets()));
  }
  return names;
}

TorqueMuscleParams muscle_from_data_set(const std::string& set, const std::string& muscle, double mass_kg,
                                        double height_m) {
  const std::vector<std::string> names = muscle_data_set_muscles(set);
  if (std::find(names.begin(), names.end(), muscle) == names.end())
    throw InputError("--muscle: set '" + set + "' has no muscle '" + muscle + "'; it has " + join(names));
  TorqueMuscleParams p;
  if (set == "anderson2007") {
    for (const auto& r : kYoungMales)
      if (muscle == r.muscle) return anderson2007_muscle(r, mass_kg, height_m);
  } else if (set == "gymnast") {
    for (const auto& r : kGymnast) {
      if (muscle != r.muscle) continue;
      p.tau_iso = r.tau_iso;
      p.omega_max = r.omega_max;
      p.torque_sign = is_extensor(muscle) ? -1 : 1;
      p.active = ActiveCurveKind::Gaussian;
      p.theta_peak = r.theta_peak;
      p.active_width = r.sigma;
      p.tv_eccentric = r.tv_ecc;
      p.tv_half = r.tv_half;
      p.passive = PassiveCurveKind::Angles;
      p.passive_theta_zero = r.theta_p0;
      p.passive_theta_one = r.theta_p1;
      p.source = "Gymnast set (RBDL torque-muscle addon), " + muscle;
    }
    if (muscle.rfind("lumbar_", 0) == 0) {
      const bool ext = is_extensor(muscle);
      p = unit_muscle(ext);
      p.tau_iso = ext ? kGymnastLumbarExtension : kGymnastLumbarFlexion;
      p.omega_max = ext ? kLifting2017[0].omega_e : kLifting2017[0].omega_f;
      p.source = "Gymnast set lumbar tau_iso, omega_max from Millard et al. 2017 (lifting2017), unit curve shapes";
    }
  } else if (set == "lifting2017") {
    for (const auto& r : kLifting2017) {
      const std::string j = r.joint;
      if (muscle != j + "_extension" && muscle != j + "_flexion") continue;
      const bool ext = is_extensor(muscle);
      p = unit_muscle(ext);
      p.tau_iso = ext ? r.tau_e : r.tau_f;
      p.omega_max = ext ? r.omega_e : r.omega_f;
      p.source = "Millard et al. 2017 Front Robot AI 4:41 (lifting2017 muscleProperties.csv), " + muscle +
                 " tau_iso and omega_max, unit curve shapes";
    }
  } else {
    p = unit_muscle(muscle == "extensor");
  }
  p.name = muscle;
  return p;
}

}  // namespace bodytwin
