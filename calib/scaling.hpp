#pragma once
/// \file
/// Subject-specific scaling of the 39-DoF body: joint centres and landmarks of
/// a static trial -> segment lengths -> De Leva 1996 mass, centre of mass and
/// inertia for those lengths (total mass exact) -> the person's model, with
/// every marker of the static trial placed in its segment's frame.
///
/// Joint centres, in order of preference (the report names the one used):
/// - functional (from a functional trial, passed in by the caller);
/// - a virtual joint-centre marker in the static trial (landmark
///   `<joint>_center_<side>`, e.g. walking5.c3d's LHJC);
/// - hip: the Harrington et al. 2007 regression (J Biomech 40:595-602,
///   single-variable form): in the pelvis frame at mid-ASIS (x anterior,
///   y lateral, z superior), x = -0.24 PD - 9.9 mm, z = -0.30 PW - 10.9 mm,
///   lateral = 0.33 PW + 7.3 mm, PW = inter-ASIS, PD = mid-ASIS to mid-PSIS;
/// - knee / ankle / elbow: mid-point of the lateral and medial epicondyle
///   (malleolus) markers, or the lateral marker moved medially by
///   (joint width + marker diameter) / 2 along the segment's medio-lateral
///   axis (the Plug-in-Gait convention); joint widths from the subject file or
///   the stature-proportional defaults below;
/// - wrist: mid-point of the radial and ulnar styloid markers;
/// - shoulder: below the acromion marker by 17 % of the bi-acromial distance
///   along the trunk axis (Rab, Petuskey & Bagley 2002, Gait Posture 15:113-119).
/// Lengths missing landmarks fall back to De Leva's mean length scaled by
/// stature (or the template's stature proportions), and the report lists
/// those segments.
///
/// Segment frames in the static trial (so markers are expressed in the model's
/// body frames): z along the segment from the distal to the proximal joint
/// centre (trunk: from the mid-hip point towards the C7/suprasternale
/// mid-point), y the pelvis's right-to-left ASIS axis made orthogonal to z,
/// x = y × z (anterior); the foot has x from heel to toe. Origins at the
/// proximal joint centre (pelvis: mid-hip point).
///
/// Units: metres, kilograms; static positions in the lab frame of the trial.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "calib/subject.hpp"
#include "model/fullbody_template.hpp"
#include "model/model.hpp"

namespace bodytwin::calib {

/// Mean positions of the static trial's markers [m, lab frame], by marker name.
/// A marker never visible in the static frames has NaN coordinates.
using StaticMarkers = std::map<std::string, Eigen::Vector3d>;

/// A joint centre found by other means (functional calibration), lab frame of
/// the static trial [m], with a one-line description of how.
struct KnownJointCentre {
  Eigen::Vector3d lab = Eigen::Vector3d::Zero();
  std::string source;  ///< e.g. "functional SCoRE, FunctionalLHip.c3d, RMS 2.1 mm"
};

struct ScalingOptions {
  /// Warn when a left/right length pair differs by more than this fraction of their mean.
  double max_asymmetry = 0.10;
  /// Warn when the body-mass index [kg/m²] is outside [bmi_min, bmi_max].
  double bmi_min = 12.0, bmi_max = 60.0;
  /// Default joint widths as fractions of stature, used when the subject file
  /// gives none: knee (femoral bi-epicondylar) 0.057 H ≈ 10.0 cm, ankle
  /// (bi-malleolar) 0.039 H ≈ 6.8 cm, elbow (humeral bi-epicondylar)
  /// 0.039 H ≈ 6.8 cm for a 1.75 m adult.
  double knee_width_ratio = 0.057, ankle_width_ratio = 0.039, elbow_width_ratio = 0.039;
  /// Empty if valid, else the reason.
  std::string validate() const;
};

/// One length of the model and where it came from.
struct LengthReport {
  std::string name;            ///< e.g. "thigh_l", "hip_half_width"
  double value = 0;            ///< [m]
  double reference = 0;        ///< De Leva mean (or template proportion) for the reference subject [m]
  double stature_default = 0;  ///< the stature-proportional default for this person [m]
  bool measured = false;       ///< false: the default was used
  std::string source;
};

/// One segment of the scaled model.
struct SegmentReport {
  std::string segment;  ///< model segment name, e.g. "thigh_l"
  double length = 0;    ///< [m]
  std::string length_source;
  bool length_measured = false;
  std::string deleva_row;    ///< e.g. "thigh HJC-KJC (male)"
  SegmentInertial inertial;  ///< in the segment frame (see fullbody_template.hpp)
  std::string inertia_source;
};

struct JointCentreReport {
  std::string joint;                              ///< e.g. "hip_l"
  Eigen::Vector3d lab = Eigen::Vector3d::Zero();  ///< [m] static-trial lab frame
  std::string source;
  /// The landmark/regression estimate (e.g. Harrington 2007 for the hips)
  /// even when a functional centre or virtual marker was used instead, so its
  /// distance from `lab` can be reported; false when the landmarks give none.
  bool has_regression = false;
  Eigen::Vector3d regression_lab = Eigen::Vector3d::Zero();  ///< [m] static-trial lab frame
  std::string regression_source;
};

struct PlacedMarker {
  std::string name, segment;
  Eigen::Vector3d local = Eigen::Vector3d::Zero();  ///< [m] segment frame
  Eigen::Vector3d lab = Eigen::Vector3d::Zero();    ///< [m] static-trial mean position
};

struct ScaledSubject {
  FullBodyDimensions dims;
  Model model;
  std::vector<LengthReport> lengths;
  std::vector<SegmentReport> segments;
  std::vector<JointCentreReport> joint_centres;
  std::vector<PlacedMarker> markers;
  std::vector<std::string> default_segments;   ///< segments whose length is a stature default
  double stature_factor = 1, mass_factor = 1;  ///< relative to De Leva's reference subject of that sex
  std::vector<std::string> warnings;           ///< implausible inputs, markers that could not be placed
};

/// Scales the template to `subject` from its static-trial marker means.
/// `known` maps joints ("hip_l", "knee_r", ...) to centres found functionally.
/// Throws InputError naming the subject/marker-set field when a marker of the
/// marker set is not in `markers` or never visible, or when the landmarks the
/// pelvis frame needs (asis_l, asis_r and psis_l+psis_r or sacrum) are missing.
ScaledSubject scale_subject(const SubjectDescription& subject, const StaticMarkers& markers,
                            const std::map<std::string, KnownJointCentre>& known = {},
                            const ScalingOptions& options = {});

}  // namespace bodytwin::calib
