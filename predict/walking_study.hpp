#pragma once
/// \file
/// The walking study of predict/walking.hpp as people run it: one periodic step
/// solved without and with the ankle springs, and the files they look at
/// (`bodytwin optimize-exo --task walking --exo ankle-spring`).
///
/// The exo solve starts at the no-exo optimum with the spring at its lowest
/// stiffness (k = 0 by default: the same motion and objective), so the
/// optimised spring can only lower the objective; if the no-exo solve failed
/// it starts from the task's default guess.
///
/// Files written into `dir` (atomically):
///   trajectories_{no_exo,exo}.csv  stage, time [s], states (root_tx, root_tz [m],
///                                  angles [rad], velocities [m/s, rad/s],
///                                  ankle activations), controls (excitations /
///                                  activations), outputs (contact forces [N],
///                                  ankle moments and torques [N·m], foot heights [m])
///                                  per node of the step
///   solver_{no_exo,exo}.json       IPOPT status, iterations, diagnosis
///   design.json                    spring stiffness [N·m/rad] and rest angle [rad]
///                                  (value, optimised, bounds), "status"/"converged"
///                                  and the report of both solves
///   ankle_figure2_{no_exo,exo}.svg the seed's Figure 2: right-ankle excitations,
///                                  activations and muscle torques over the stride
///                                  (second step = the left ankle's, by symmetry),
///                                  heel strikes and toe-offs marked
///   ankle_moment.svg               human ankle plantarflexion moment with/without
///                                  the device and the spring torque over the stride
/// When the solve without exo does not converge the study stops there: only
/// the no-exo files and design.json (with "stopped" saying why) are written,
/// since the with-exo result would have nothing to be compared with.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "core/progress.hpp"
#include "devices/catalogue.hpp"
#include "model/model.hpp"
#include "model/muscle_set.hpp"
#include "ocp/solver.hpp"
#include "predict/names.hpp"
#include "predict/walking.hpp"

namespace bodytwin::predict {

struct WalkingStudyOptions {
  WalkingOptions walking;
  SolverOptions solver;  ///< per solve
  /// The device of the second solve (any catalogue device whose DoFs the
  /// walker has); its type names it in files and plots.
  devices::DeviceDescription device = devices::describe("ankle-spring");
};

struct WalkingStudySummary {
  nlohmann::json design;   ///< the content of design.json
  bool converged = false;  ///< IPOPT reported success for both solves
  std::string failure;     ///< the first solve that did not converge (its summary), else empty
};

/// Solves both cases (progress and IPOPT's reports go to `log`, one line per call)
/// and writes the files above into `dir` (which must exist). Throws
/// ModelError/InputError for a subject model or muscle set the task cannot
/// use; a solve that does not converge is reported in the result (its files
/// are still written).
WalkingStudySummary run_walking_study(const Model& subject, const MuscleSet& muscles,
                                      const WalkingStudyOptions& options, const std::string& dir, const Progress& log);

}  // namespace bodytwin::predict
