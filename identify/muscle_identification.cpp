#include "identify/muscle_identification.hpp"

#include <cmath>

#include "core/error.hpp"
#include "model/deleva1996.hpp"

namespace bodytwin::identify {
namespace {

using json = nlohmann::json;

std::string json_key(const std::string& name) {
  if (name == "tau_iso") return "tau_iso_Nm";
  if (name == "omega_max") return "omega_max_rad_s";
  if (name == "theta_peak" || name == "passive_angle_shift") return name + "_rad";
  return name;
}

json value_json(const FittedValue& v) {
  json j;
  j["value"] = v.value;
  j["start"] = v.start;
  j["se"] = std::isfinite(v.se) ? json(v.se) : json(nullptr);
  j["data_se"] = std::isfinite(v.data_se) ? json(v.data_se) : json(nullptr);
  j["source"] = v.source;
  j["identifiable"] = v.identifiable;
  j["identifiability"] = v.test;
  return j;
}

}  // namespace

void apply_identified_muscles(MuscleSet& set, const std::array<TorqueMuscleParams, 2>& muscles,
                              const std::string& data_source) {
  for (const TorqueMuscleParams& p : muscles) {
    const int i = set.index(p.name);
    if (i < 0) throw InputError("muscle set has no muscle '" + p.name + "' to replace with the identified one");
    TorqueMuscleParams q = p;
    q.source = "identified from " + data_source + " (start and prior: " + set.muscles[i].params().source + ")";
    set.muscles[i] = TorqueMuscle(q);
  }
}

/// Ceres' report without its timing: the same inputs give the same file bytes.
json ceres_json(const FitSummary& s) {
  return {{"status", s.status},         {"message", s.message},           {"converged", s.converged},
          {"iterations", s.iterations}, {"initial_cost", s.initial_cost}, {"final_cost", s.final_cost}};
}

json dynamometer_fit_json(const DynamometerFitSummary& fit, const std::string& data_source) {
  json j;
  j["method"] = "dynamometer";
  j["data_source"] = data_source;
  j["ceres"] = ceres_json(fit.summary);
  j["samples"] = fit.samples;
  j["repetitions"] = fit.repetitions.size();
  j["rms_Nm"] = fit.rms_Nm;
  j["peak_torque_Nm"] = fit.peak_torque_Nm;
  j["rms_percent_of_peak"] = 100.0 * fit.rms_relative();
  for (int m = 0; m < 2; ++m)
    j["muscles"][fit.muscles[m].name] = {
        {"rms_Nm", fit.rms_by_muscle[m]},
        {"peak_torque_Nm", fit.peak_by_muscle[m]},
        {"rms_percent_of_peak",
         fit.peak_by_muscle[m] > 0 ? 100.0 * fit.rms_by_muscle[m] / fit.peak_by_muscle[m] : 0.0}};
  for (const FittedValue& v : fit.values)
    if (v.muscle == "gravity") j["gravity"][v.name + "_Nm"] = value_json(v);
  j["warnings"] = fit.warnings;
  return j;
}

json inverse_dynamics_fit_json(const InverseDynamicsFitSummary& fit, const std::string& data_source) {
  json j;
  j["method"] = "inverse_dynamics";
  j["data_source"] = data_source;
  j["ceres"] = ceres_json(fit.summary);
  j["penalty_rounds"] = fit.rounds;
  j["samples"] = fit.samples;
  j["binding_samples"] = fit.binding_samples;
  j["unreachable_samples"] = fit.unreachable;
  j["max_activation"] = fit.max_activation;
  j["min_activation"] = fit.min_activation;
  j["tau_iso_raised"] = fit.tau_iso_raised;
  j["warnings"] = fit.warnings;
  return j;
}

json identified_set_json(const MuscleSet& set, const std::vector<FittedValue>& values, const json& summary) {
  json j = muscle_set_to_json(set);
  for (json& m : j["muscles"]) {
    const std::string name = m["name"];
    json record;
    for (const FittedValue& v : values)
      if (v.muscle == name) record[json_key(v.name)] = value_json(v);
    if (record.is_null()) continue;
    m["identification"] = {{"data_source", summary.at("data_source")}, {"values", record}};
  }
  j["identification"] = summary;
  return j;
}

std::array<double, 2> leg_gravity(const calib::SubjectDescription& subject, const std::string& joint,
                                  double q_horizontal, int sign) {
  std::vector<const char*> chain;
  if (joint == "hip")
    chain = {"thigh", "shank"};
  else if (joint == "knee")
    chain = {"shank"};
  else
    throw InputError(
        "--gravity limb: the limb model covers the knee (shank + foot) and the hip (whole leg); use "
        "--gravity fit (with a --passive session) or none for the " +
        joint);
  const double scale = subject.stature_m / deleva1996_reference(subject.sex).stature_m;
  double mass = 0, moment = 0, along = 0;  // [kg], [kg·m], [m] from the joint to the current segment's start
  for (const char* name : chain) {
    const DeLevaRow& seg = deleva1996_row(subject.sex, name);
    const double m = seg.mass_pct / 100.0 * subject.mass_kg, length = seg.length_mm * 1e-3 * scale;
    mass += m;
    moment += m * (along + seg.com_pct / 100.0 * length);
    along += length;
  }
  const double foot = deleva1996_row(subject.sex, "foot").mass_pct / 100.0 * subject.mass_kg;
  return limb_gravity(mass + foot, (moment + foot * along) / (mass + foot), q_horizontal, sign);
}

}  // namespace bodytwin::identify
