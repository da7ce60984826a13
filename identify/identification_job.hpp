#pragma once
/// \file
/// One identification of a torque-muscle pair as `bodytwin identify-muscles`
/// and the pipeline's muscle_identification step ask for it: read the
/// sessions (dynamometer) or trials (inverse dynamics), fit the pair of DoF
/// `<joint>_flexion_<r|l>` (the trunk's `lumbar_flexion` has no side; muscles
/// `<dof>.extensor` / `<dof>.flexor`, start values and priors from `set`'s
/// `<joint>_extension` / `<joint>_flexion` scaled to the subject — for the
/// lumbar pair always the Gymnast set, the full-body set's own source
/// (model/muscle_set.hpp), as Anderson 2007 measured no trunk), and produce the subject's muscle-set JSON
/// (identify/muscle_identification.hpp) and SVG plots. Files are returned, not
/// written, so each caller puts them where it keeps outputs.

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calib/subject.hpp"
#include "core/progress.hpp"
#include "identify/dynamometer_fit.hpp"
#include "identify/inverse_dynamics_fit.hpp"

namespace bodytwin::identify {

struct SessionFile {
  std::string path;
  SessionKind kind = SessionKind::Isokinetic;
  DynamometerChannels channels;  ///< channel names, units, signs, offset [rad], filter
};

struct IdentificationJob {
  std::string joint = "knee";                 ///< knee, hip, ankle or lumbar
  std::string side = "right";                 ///< right or left (ignored for lumbar)
  std::string set = "anderson2007";           ///< population start values and priors: anderson2007 or gymnast
  std::vector<SessionFile> sessions;          ///< dynamometer sessions, or
  std::vector<std::string> inverse_dynamics;  ///< motion CSVs (read_inverse_dynamics_csv), not both
  MotionColumns motion;                       ///< signs of the motion CSVs
  std::string gravity = "limb";    ///< limb (the leg below the knee or hip: identify/muscle_identification.hpp
                                   ///< leg_gravity), fit (needs a passive session), none
  double limb_horizontal_deg = 0;  ///< joint angle at which the limb is horizontal [deg]
  int gravity_sign = 1;
  double prior_weight = 1.0;     ///< ≥ 0. Default 1.
  double torque_sd = 3.0;        ///< expected torque noise [N·m]. Default 3.
  std::vector<std::string> fix;  ///< parameter names kept at the population value (dynamometer)
  int max_iterations = 200;

  std::string dof() const {
    return joint == "lumbar" ? "lumbar_flexion" : joint + "_flexion" + (side == "right" ? "_r" : "_l");
  }
  /// The data set the start values and priors come from (see the file comment).
  std::string population_set() const { return joint == "lumbar" ? "gymnast" : set; }
  /// Empty if valid, else a message naming the field.
  std::string validate() const;
};

struct IdentificationOutput {
  std::string method;                        ///< "dynamometer" or "inverse_dynamics"
  std::map<std::string, std::string> files;  ///< muscles.json and the SVG plots (name -> content)
  std::vector<FittedValue> values;
  nlohmann::json summary;          ///< the muscles.json "identification" object
  std::vector<std::string> lines;  ///< human summary: solver status, error / activation range
  std::vector<std::string> warnings;
};

/// Runs the job for `subject` (mass, stature). `progress` gets one line per
/// stage. Throws InputError / NumericalError as the readers and fits do.
IdentificationOutput run_identification(const calib::SubjectDescription& subject, const IdentificationJob& job,
                                        const Progress& progress = {});

}  // namespace bodytwin::identify
