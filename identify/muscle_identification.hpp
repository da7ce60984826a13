#pragma once
/// \file
/// Putting identified muscles into a person's muscle set and its JSON file
/// (model/muscle_set.hpp, "bodytwin-muscles" v1). Every identified muscle gets
///   "identification": {"data_source": "...",
///       "values": {"tau_iso_Nm": {"value", "start", "se", "data_se", "source"}, ...}}
/// (units as in the key; "se" is the posterior standard error, "data_se" the
/// data-only one or null when the data do not determine it; "source" is
/// "fit", "prior" or "fixed"), and the file gets a top-level
/// "identification" object with the Ceres summary, RMS error and warnings.
/// Readers of the muscle-set format ignore these extra keys.

#include <nlohmann/json.hpp>
#include <string>

#include "calib/subject.hpp"
#include "identify/dynamometer_fit.hpp"
#include "model/muscle_set.hpp"

namespace bodytwin::identify {

/// Replaces the muscles of `set` named like the fitted pair (throws
/// InputError if one is missing) and sets their `source`.
void apply_dynamometer_fit(MuscleSet& set, const DynamometerFitResult& fit, const std::string& data_source);

/// The set's JSON with the identification records described above.
nlohmann::json identified_set_json(const MuscleSet& set, const DynamometerFitResult& fit,
                                   const std::string& data_source);

/// The fit's summary object (also the top-level "identification").
nlohmann::json dynamometer_fit_json(const DynamometerFitResult& fit, const std::string& data_source);

/// Gravity coefficients {A, B} [N·m] of the shank + foot of a subject (De
/// Leva 1996 shank and foot, lengths scaled by stature, the foot's centre of
/// mass taken at the ankle) for a knee whose shank is horizontal at
/// `q_horizontal` [rad], gravity turning it towards `sign`·q.
std::array<double, 2> shank_foot_gravity(const calib::SubjectDescription& subject, double q_horizontal, int sign);

}  // namespace bodytwin::identify
