#pragma once
/// \file
/// The subject description file (YAML): who the person is and which
/// measurements describe them. Documented example:
/// data/sample_subject/subject.yaml. Layout (all lengths in metres, mass in kg,
/// frame numbers 0-based and inclusive; relative paths are relative to the
/// subject file):
///
///     subject:
///       id: sample01
///       mass_kg: 60.0
///       stature_m: 1.68
///       sex: female                       # De Leva table: male | female
///     measurements:                       # optional anthropometry
///       marker_diameter_m: 0.014          # default 0.014
///       knee_width_m: 0.099               # or knee_width_l_m / knee_width_r_m
///       ankle_width_m: 0.065              # likewise; elbow_width_m too
///     marker_set: ../marker_sets/plug_in_gait.yaml   # a marker-set file, or the map inline
///     static_trial:
///       file: static.c3d
///       frames: [0, 99]                   # optional; default every frame
///     functional_trials:                  # optional
///       - file: hip_left.c3d
///         joint: hip_l                    # hip_l|r, knee_l|r, ankle_l|r, shoulder_l|r, elbow_l|r
///         method: score                   # score | sphere | sara
///         parent_markers: [LASI, RASI, LPSI, RPSI]   # optional: the parent segment's cluster
///         child_markers: [LF01, LF02, LF03, LF04, LF05]  # optional: the child segment's cluster
///     mri:                                # optional
///       labels: seg.nii.gz
///       label_map: labels.yaml
///     dynamometer:                        # optional
///       - file: knee.c3d
///         joint: knee_r
///         angle_channel: Angle
///         torque_channel: Torque
///     muscle_identification: {...}        # optional: read by `bodytwin run` (apps/pipeline/step_identify.cpp)
///
/// Every error names the file and the field: "subject.yaml: subject.mass_kg:
/// -3 is not a physical mass (kg, between 1 and 500)". Unknown keys are
/// errors too (they are usually typos), and so is a key given twice in one
/// map anywhere in the file or in its marker-set file.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "calib/marker_set.hpp"
#include "model/deleva1996.hpp"

namespace bodytwin::calib {

/// Frames of a trial to use, 0-based inclusive; last = -1 means "to the end".
struct FrameRange {
  long first = 0;
  long last = -1;
};

struct StaticTrialSpec {
  std::string file;  ///< resolved path
  FrameRange frames;
};

struct FunctionalTrialSpec {
  std::string file;                                        ///< resolved path
  std::string joint;                                       ///< e.g. "hip_l"
  std::string method;                                      ///< "score", "sphere" or "sara"
  std::vector<std::string> parent_markers, child_markers;  ///< explicit or the marker set's clusters
  FrameRange frames;
  std::string field;  ///< "subject.yaml: functional_trials[0]" for messages
};

struct MriSpec {
  std::string labels;     ///< resolved path of the label volume (NIfTI)
  std::string label_map;  ///< resolved path of the label-map YAML
  bool clean = true;      ///< slice-wise clean-up of the labels (mri-inertia's --no-clean turns it off)
  /// "keep" (default): the segments the scan does not cover are rescaled so
  /// the model keeps the measured mass; "scan": the total is what the scan
  /// gives (calib/mri/model_merge.hpp).
  std::string total_mass = "keep";
};

struct DynamometerSpec {
  std::string file;  ///< resolved path
  std::string joint;
  std::string angle_channel, torque_channel;
};

/// Optional anthropometric measurements [m]; index 0 left, 1 right. Unset
/// widths get stature-proportional defaults in the scaler (reported).
struct Measurements {
  double marker_diameter = 0.014;
  std::array<std::optional<double>, 2> knee_width, ankle_width, elbow_width;
};

struct SubjectDescription {
  std::string source;    ///< the subject file's path (for messages)
  std::string base_dir;  ///< directory relative paths were resolved against
  std::string id;
  double mass_kg = 0, stature_m = 0;
  Sex sex = Sex::Male;
  Measurements measurements;
  MarkerSet marker_set;
  StaticTrialSpec static_trial;
  std::vector<FunctionalTrialSpec> functional_trials;
  std::optional<MriSpec> mri;
  std::vector<DynamometerSpec> dynamometer;

  /// "<source>: <path>" — how messages name a field of this file.
  std::string field(const std::string& path) const { return source + ": " + path; }
  /// Every file the description refers to (inputs that outputs must not overwrite).
  std::vector<std::string> input_files() const;
};

/// Joints a functional trial may calibrate, with their parent and child segments.
struct CalibratedJoint {
  std::string joint, parent, child;
};
const std::vector<CalibratedJoint>& calibratable_joints();

/// Parses subject-file text. `source` names the file in messages; relative
/// paths are resolved against `base_dir`. Throws InputError / ParseError
/// naming the field.
SubjectDescription parse_subject(const std::string& yaml_text, const std::string& source, const std::string& base_dir);

/// Reads and parses a subject file (paths relative to its directory).
SubjectDescription load_subject(const std::string& path);

}  // namespace bodytwin::calib
