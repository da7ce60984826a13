#pragma once
/// \file
/// Putting identified muscles into a person's muscle set and its JSON file
/// (model/muscle_set.hpp, "bodytwin-muscles" v1). Every identified muscle gets
///   "identification": {"data_source": "...",
///       "values": {"tau_iso_Nm": {"value", "start", "se", "data_se", "source", "identifiable",
///                                 "identifiability"}, ...}}
/// (units as in the key; "se" is the posterior standard error (data + prior),
/// null only when no covariance exists; "data_se" the data-only one or null
/// when the data do not determine it; "source" is "fit", "prior" or "fixed";
/// "identifiable" false when the data leave it undetermined — rank
/// deficiency — so the prior and the parameters it trades off with set it;
/// "identifiability" the test that decided "source", with its numbers, e.g.
/// "prior-dominated: data SE 0.81 > prior SD 0.35"), and the file gets a top-level
/// "identification" object with the Ceres summary, RMS error and warnings.
/// Readers of the muscle-set format ignore these extra keys.

#include <nlohmann/json.hpp>
#include <string>

#include "calib/subject.hpp"
#include "identify/dynamometer_fit.hpp"
#include "identify/inverse_dynamics_fit.hpp"
#include "model/muscle_set.hpp"

namespace bodytwin::identify {

/// Replaces the muscles of `set` named like the fitted pair (throws
/// InputError if one is missing) and sets their `source`.
void apply_identified_muscles(MuscleSet& set, const std::array<TorqueMuscleParams, 2>& muscles,
                              const std::string& data_source);

/// The set's JSON with the identification records described above; `summary`
/// (dynamometer_fit_json or inverse_dynamics_fit_json) becomes the top-level
/// "identification" and must have "data_source".
nlohmann::json identified_set_json(const MuscleSet& set, const std::vector<FittedValue>& values,
                                   const nlohmann::json& summary);

/// A dynamometer fit's summary: method, Ceres report, RMS error vs peak, gravity, warnings.
nlohmann::json dynamometer_fit_json(const DynamometerFitSummary& fit, const std::string& data_source);

/// An inverse-dynamics fit's summary: method, Ceres report, samples (binding =
/// within the capacity band), activation range after the fit, warnings.
nlohmann::json inverse_dynamics_fit_json(const InverseDynamicsFitSummary& fit, const std::string& data_source);

/// Gravity coefficients {A, B} [N·m] (identify/dynamometer_fit.hpp
/// limb_gravity) of the leg distal to `joint` of a subject: "knee" = shank +
/// foot, "hip" = thigh + shank + foot, as a straight chain of De Leva 1996
/// segments (lengths scaled by stature, the foot's centre of mass taken at the
/// ankle: it sits ≈ 5 cm in front of it, a ≲ 4 % change of the lever),
/// horizontal at joint angle `q_horizontal` [rad], gravity turning it towards
/// `sign`·q. Throws InputError for another joint (the foot alone — ankle —
/// weighs ≈ 1 kg at ≈ 5 cm, ≈ 0.5 N·m: use "none" or a passive session's fit).
std::array<double, 2> leg_gravity(const calib::SubjectDescription& subject, const std::string& joint,
                                  double q_horizontal, int sign);

}  // namespace bodytwin::identify
