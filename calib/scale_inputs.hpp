#pragma once
/// \file
/// From a subject file to a scaled model: reads the static trial (mean marker
/// positions over static_trial.frames), runs each functional trial
/// (calib/functional_joint.hpp) with segment frames defined by the static
/// trial so that the fitted centre lands in the static trial's lab frame,
/// and scales (calib/scaling.hpp).
///
/// Functional trials: the parent and child marker geometries come from the
/// static trial, their poses are fitted in every frame of the functional
/// trial, and the centre (or, for a hinge, the point of the fitted axis
/// closest to the landmark-based centre) is reported with its method, RMS
/// residual, range of motion and warnings.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "calib/functional_joint.hpp"
#include "calib/recording.hpp"
#include "calib/scaling.hpp"
#include "calib/subject.hpp"
#include "core/progress.hpp"

namespace bodytwin::calib {

/// Mean lab position [m] of every marker of `rec` over `frames` (NaN if it is
/// never visible there; samples at exactly (0, 0, 0) count as missing, the
/// way some exporters write gaps). `field` names the frame range in messages. Throws
/// InputError if the range lies outside the recording.
StaticMarkers static_marker_means(const Recording& rec, const FrameRange& frames, const std::string& field);

/// Throws InputError if the static markers cannot be a person of the subject's
/// stature in metres: the widest distance between two of them is over 3
/// statures (a file in mm labelled as metres gives ~1000) or under 2 % of
/// it (metres labelled as mm). The message names the static trial and the
/// unit to fix; it comes before any segment falls back to defaults.
void check_static_extent(const SubjectDescription& subject, const StaticMarkers& means);

/// One functional trial's fit: the estimator's full result (per-frame
/// residuals, diagnostics; frames as in functional_joint.hpp, parent frame =
/// lab axes at the static trial, origin at the static centroid of the parent
/// markers) and the centre it gives in the static trial's lab frame [m].
struct FunctionalTrialFit {
  std::string joint;  ///< e.g. "hip_l"
  std::string file;   ///< the trial (resolved path)
  FunctionalJointSummary result;
  KnownJointCentre center;
};

/// Fits every functional trial of `subject` (in order), as below.
std::vector<FunctionalTrialFit> fit_functional_trials(const SubjectDescription& subject, const Recording& static_rec,
                                                      const StaticMarkers& static_means, const Progress& progress = {});

/// Functional joint centres of every functional trial of `subject`, in the lab
/// frame of the static trial `static_rec`. `progress` (may be empty) receives
/// one line per trial. Throws InputError naming the trial's field for markers
/// missing from a trial; NumericalError if a trial has too little motion.
std::map<std::string, KnownJointCentre> functional_joint_centres(const SubjectDescription& subject,
                                                                 const Recording& static_rec,
                                                                 const StaticMarkers& static_means,
                                                                 const Progress& progress = {});

/// Reads every input of `subject` and scales. `progress` as above.
ScaledSubject scale_subject_files(const SubjectDescription& subject, const ScalingOptions& options = {},
                                  const Progress& progress = {});

}  // namespace bodytwin::calib
