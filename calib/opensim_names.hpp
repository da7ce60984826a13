#pragma once
/// \file
/// bodytwin's DoFs under the coordinate names and signs of OpenSim's common
/// gait models, so a lab can set bodytwin's IK and ID beside its OpenSim
/// results column by column.
///
/// Frames: bodytwin's lab and segment frames are x forward, y left, z up
/// (model/fullbody_template.hpp); OpenSim's are x forward, y up, z right. A
/// rotation about bodytwin's y (left) is one about OpenSim's z (right) with
/// the opposite sign; x and the vertical axis keep their sign. The mapping
/// follows from the models' joint axes and sign conventions:
///
/// | bodytwin | gait2392 (Delp 1990 legs) | Rajagopal 2015 | sign |
/// |---|---|---|---|
/// | root_tx, root_tz, root_ty | pelvis_tx, pelvis_ty, pelvis_tz | same | +, +, − |
/// | root_tilt (forward lean) | pelvis_tilt (about z right: posterior) | same | − |
/// | root_list, root_rotation | pelvis_list, pelvis_rotation | same | + |
/// | hip_flexion/adduction/rotation_<s> | same names | same | + |
/// | knee_flexion_<s> | knee_angle_<s> (flexion negative) | knee_angle_<s> (flexion positive) | − / + |
/// | ankle_flexion_<s> (dorsiflexion) | ankle_angle_<s> | same | + |
/// | ankle_inversion_<s> | subtalar_angle_<s> (oblique subtalar axis) | same | + |
/// | lumbar_flexion | lumbar_extension | same | − |
/// | lumbar_bending, lumbar_rotation | same names | same | + |
/// | shoulder_flexion/adduction/rotation_<s>, elbow_flexion_<s> | – | arm_flex/arm_add/arm_rot_<s>, elbow_flex_<s> | +
/// |
///
/// What does not match one to one, and so keeps bodytwin's name: the
/// thoracic and neck DoFs (OpenSim's torso is one body above the lumbar
/// joint, so its lumbar_extension compares with bodytwin's lumbar plus
/// thoracic flexion), pronation and wrist_flexion, and OpenSim's mtp_angle
/// and wrist_dev have no bodytwin DoF. Known differences behind the same
/// name: bodytwin's root is the mid-point of the hip centres, OpenSim's
/// pelvis origin lies between the ASIS and sacrum, so pelvis_t* differ by a
/// constant offset in the pelvis frame; root translations compare only when
/// both share one lab frame (the C3D's z-up lab turned to OpenSim's y-up one
/// by `bodytwin convert --rotate x:-90`); Delp's knee translates with flexion
/// and its subtalar axis is oblique, so knee_angle and subtalar_angle match
/// bodytwin's hinge angles only approximately.
///
/// The sign applies to an angle and to its generalised force alike (a
/// column `<dof>_moment` or `<dof>_force` is renamed `<coordinate>_moment`
/// or `<coordinate>_force`).

#include <string>
#include <vector>

#include "calib/opensim_table.hpp"

namespace bodytwin::calib {

enum class OpenSimGaitModel { Gait2392, Rajagopal2015 };

struct OpenSimCoordinate {
  std::string dof;         ///< bodytwin DoF
  std::string coordinate;  ///< the OpenSim model's coordinate
  int sign = 1;            ///< coordinate = sign · dof (and its generalised force likewise)
};

/// "gait2392" or "rajagopal2015"; throws InputError naming `what` (e.g. the
/// flag) and the choices otherwise.
OpenSimGaitModel parse_opensim_gait_model(const std::string& name, const std::string& what);

/// The mapping of the table above for one model.
const std::vector<OpenSimCoordinate>& opensim_coordinates(OpenSimGaitModel model);

/// The table with bodytwin's DoF columns (`<dof>`, `<dof>_moment`,
/// `<dof>_force`) renamed to the model's coordinates and their signs
/// applied; other columns unchanged.
OpenSimTable to_opensim_names(OpenSimTable table, OpenSimGaitModel model);

/// The inverse: the model's coordinate columns back to bodytwin's DoFs.
OpenSimTable from_opensim_names(OpenSimTable table, OpenSimGaitModel model);

}  // namespace bodytwin::calib
