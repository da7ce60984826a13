#pragma once
/// \file
/// What both studies (predict/lifting_study.hpp, predict/walking_study.hpp)
/// write about a device and a solve, in one shape: design.json's "values",
/// "devices" and each solve's report fields.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/progress.hpp"
#include "predict/names.hpp"

namespace bodytwin::predict {

/// {"<part>.<value>": {"value", "optimised", "bounds" if optimised}} for every
/// design value of `exo` at the solution (fixed values as given).
nlohmann::json design_values_json(const Exoskeleton& exo, const Solution& solution);

/// The solver's own account of a solve: status, ipopt_status, iterations,
/// wall_time_s, added to `report`.
void add_solve_json(const Solution& solution, nlohmann::json& report);

/// {"<device output>": peak} (devices/device_outputs.hpp).
nlohmann::json device_peaks_json(const std::vector<std::pair<std::string, double>>& peaks);

/// Solves one case of a study (from `warm_start` if given), reports IPOPT's
/// summary and diagnosis to `log` and writes `dir`trajectories_<tag>.csv and
/// solver_<tag>.json.
Solution solve_case(const Problem& problem, const SolverOptions& solver, const InitialGuess& guess,
                    const Solution* warm_start, const std::string& dir, const std::string& tag, const Progress& log);

/// Whether both cases converged (the design is only an optimum if IPOPT
/// reported one for both) and the first that did not (its summary, else "").
/// Sets design["status"] (the device case's), design["converged"] and
/// design["report"] = `report`.
bool study_status(const std::vector<Solution>& cases, const nlohmann::json& report, nlohmann::json& design,
                  std::string& failure);

}  // namespace bodytwin::predict
