#pragma once
/// \file
/// The stoop-lifting study of predict/whole_body_lifting.hpp (or the spine
/// lifter of predict/lifting.hpp) as people run it: the lifting
/// task solved without and with the back-support exoskeleton, and the files
/// they look at. One code path for `bodytwin optimize-exo` and the
/// `exoskeleton` step of `bodytwin run`.
///
/// Files written into `dir` (atomically):
///   trajectories_{no_exo,exo}.csv  stage, time, states [rad, rad/s],
///                                  activations, outputs (moments [N·m],
///                                  interaction and strap forces [N], moments
///                                  [N·m], strap deflections [m, rad]) per node
///   solver_{no_exo,exo}.json       IPOPT status, iterations, diagnosis
///   design.json                    exo design values (optimised or fixed,
///                                  bounds), the attachment ("rigid" /
///                                  "compliant" and the strap's values:
///                                  model "quasi-static", stiffnesses, the
///                                  series stiffness k·k_r/(k + k_r)),
///                                  "status"/"converged" and the report of both
///                                  solves (peak/cumulative lumbar moments,
///                                  peak interaction and strap loads, wall time)
///   lumbar_moment.svg, interaction.svg (the exo's force and moment on the
///   trunk: the strap's with a compliant cuff), activations_{no_exo,exo}.svg
/// With the whole-body lifter the reports add the ground reaction, the
/// centre of pressure and every exo segment's (cuff's) normal, shear and
/// moment peaks, and ground_reaction.svg shows the ground's force and the
/// centre of pressure of both solves.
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
#include "predict/lifting.hpp"
#include "predict/names.hpp"
#include "predict/whole_body_lifting.hpp"

namespace bodytwin::predict {

/// Which lifter the study solves: the whole body of predict/whole_body_lifting.hpp
/// (the study's 12 DoFs, feet on the ground) or the 2-DoF spine of
/// predict/lifting.hpp (pelvis locked, no legs: fast, for the back spring).
enum class LiftingDetail { WholeBody, Spine };
const char* to_string(LiftingDetail d);                                  ///< "whole-body" / "spine"
bool parse_lifting_detail(const std::string& name, LiftingDetail& out);  ///< false for another name

struct LiftingStudyOptions {
  LiftingDetail detail = LiftingDetail::Spine;
  LiftingOptions lifting;              ///< the spine lifter's
  WholeBodyLiftingOptions whole_body;  ///< the whole-body lifter's
  /// Box mass [kg] and shooting intervals for both lifters.
  void set_box_and_grid(double box_mass, const std::array<int, 3>& intervals) {
    lifting.box_mass = whole_body.lifting.box_mass = box_mass;
    lifting.intervals = whole_body.lifting.intervals = intervals;
  }
  SolverOptions solver;  ///< per solve
  /// The device of the second solve (any catalogue device whose DoFs the
  /// lifter has); its type names it in files and plots.
  devices::DeviceDescription device = devices::describe("back-spring");
};

struct LiftingStudySummary {
  nlohmann::json design;   ///< the content of design.json
  bool converged = false;  ///< IPOPT reported success for both solves
  std::string failure;     ///< the first solve that did not converge (its summary), else empty
};

/// Solves both cases (progress lines and IPOPT's reports go to `log`, one
/// line per call) and writes the
/// files above into `dir` (which must exist). Throws ModelError/InputError
/// for a subject model or muscle set the task cannot use; a solve that does
/// not converge is reported in the result (its files are still written).
LiftingStudySummary run_lifting_study(const Model& subject, const MuscleSet& muscles,
                                      const LiftingStudyOptions& options, const std::string& dir, const Progress& log);

}  // namespace bodytwin::predict
