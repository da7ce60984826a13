#pragma once
/// \file
/// The 39-DoF full-body template: 16 segments, 33 rotational DoFs plus a 6-DoF
/// floating root, with named DoFs, anatomical ranges of motion and markers.
///
/// Neutral pose (q = 0): upright anatomical position (palms forward). World
/// and every segment frame at q = 0 have x anterior, y left, z up. Segment
/// frames sit at the proximal joint centre (trunk segments and the pelvis at
/// their lower end: pelvis at the mid-point of the hip joint centres, MIDH).
///
/// DoFs (positive direction in brackets; l/r mirror each other):
///   root_tx, root_ty, root_tz (world translations), root_tilt (+y, forward
///   lean), root_list (+x', right side down), root_rotation (+z'', turn left);
///   lumbar_/thoracic_/neck_ flexion (+y forward), bending (+x right),
///   rotation (+z left);
///   shoulder_flexion (−y, arm forward), shoulder_adduction (r +x, l −x),
///   shoulder_rotation (internal; r +z, l −z); elbow_flexion (−y);
///   pronation (r +z, l −z); wrist_flexion (−y, palm side);
///   hip_flexion (−y), hip_adduction (r +x, l −x), hip_rotation (internal;
///   r +z, l −z); knee_flexion (+y); ankle_flexion (dorsiflexion, −y),
///   ankle_inversion (r +x, l −x).
/// Multi-DoF joints use intermediate massless bodies named
/// `<segment>__<dof>`; the last DoF of a group moves the segment's body.

#include <array>
#include <map>
#include <optional>
#include <string>

#include "model/deleva1996.hpp"
#include "model/model.hpp"

namespace bodytwin {

/// Inertial parameters of one segment in its frame: mass [kg], centre of mass
/// [m] and inertia about the centre of mass [kg·m²].
struct SegmentInertial {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();
};

/// Every length the template needs [m] and every segment's inertia. Index 0 of
/// the per-side arrays is left, 1 is right.
struct FullBodyDimensions {
  double stature = 1.75;  ///< [m]
  double mass = 75.0;     ///< [kg]
  Sex sex = Sex::Male;

  double lower_trunk = 0, middle_trunk = 0, upper_trunk = 0;  ///< OMPH-MIDH, XYPH-OMPH, SUPR-XYPH
  double neck = 0;                                            ///< SUPR (neck joint) to mid-gonion
  double head = 0;                                            ///< VERT-MIDG
  double hip_half_width = 0;                                  ///< lateral offset of each hip joint centre from MIDH
  double shoulder_half_width = 0;                             ///< lateral offset of each shoulder joint centre
  double shoulder_drop = 0;                                   ///< shoulder joint centre below SUPR
  std::array<double, 2> upper_arm{}, forearm{}, hand{}, thigh{}, shank{};
  std::array<double, 2> ankle_height{};  ///< ankle joint centre above the sole
  std::array<double, 2> foot_length{};   ///< HEEL-TTIP
  std::array<double, 2> heel_offset{};   ///< heel behind the ankle joint centre

  /// Measured joint-centre offsets (index 0 left, 1 right). When set they
  /// replace the symmetric hip_half_width / shoulder_half_width /
  /// shoulder_drop placement: hip centres in the pelvis frame relative to
  /// MIDH, shoulder centres in the upper-trunk frame relative to its origin
  /// (the thoracic joint) [m].
  std::optional<std::array<Eigen::Vector3d, 2>> hip_centres;
  std::optional<std::array<Eigen::Vector3d, 2>> shoulder_centres;

  /// De Leva endpoint definition used per segment type when it is not the
  /// main row (e.g. {"shank", "KJC-AJC"} when the shank is measured between
  /// joint centres). See deleva1996_row.
  std::map<std::string, std::string> deleva_endpoints;

  /// Keyed by segment name (pelvis, middle_trunk, upper_trunk, head,
  /// upper_arm_l, ..., foot_r).
  std::map<std::string, SegmentInertial> inertial;
};

/// The 16 segment names in model order.
const std::array<const char*, 16>& fullbody_segment_names();

/// The body sizes the template is built for (De Leva 1996's proportions are
/// adults'; these bounds keep every segment length and mass positive and
/// plausible): stature [m] and mass [kg]. The subject file and every command
/// that builds a template check against these same bounds.
inline constexpr double kMinStature = 0.5, kMaxStature = 2.6;
inline constexpr double kMinMass = 5, kMaxMass = 400;

/// Generic dimensions for a person: De Leva 1996 mean segment lengths scaled
/// by stature, other widths by stature proportions (documented in the .cpp),
/// and De Leva inertia for those lengths. Throws InputError outside
/// [kMinStature, kMaxStature] or [kMinMass, kMaxMass].
FullBodyDimensions generic_dimensions(double stature_m = 1.75, double mass_kg = 75.0, Sex sex = Sex::Male);

/// Fills `dims.inertial` from De Leva 1996 for the lengths in `dims` (total
/// mass exactly dims.mass: the table percentages are normalised to sum to 100),
/// using the rows named in dims.deleva_endpoints (main rows otherwise).
void apply_deleva_inertia(FullBodyDimensions& dims);

/// Builds the 39-DoF model. Throws ModelError if a length is not positive or
/// a segment's inertia is missing.
Model build_fullbody_model(const FullBodyDimensions& dims);

/// The template for a 1.75 m / 75 kg man.
inline Model fullbody_template() { return build_fullbody_model(generic_dimensions()); }

}  // namespace bodytwin
