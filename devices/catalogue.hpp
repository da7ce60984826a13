#pragma once
/// \file
/// The exoskeleton catalogue: each device is built from a description (a
/// subject file's `exoskeleton` section, CLI flags) into the parts of
/// devices/exoskeleton.hpp, on the model of whatever task it is used in. A
/// device names the DoFs it spans; it fits any task whose model has them
/// (the lifting model has a spine but no legs, the walking model has legs
/// but a locked spine), and a task that takes an `Exoskeleton` needs no
/// change for a new device.
///
/// Devices (SI; angles are sums of the spanned DoFs, flexion/dorsiflexion
/// positive, template signs of model/fullbody_template.hpp):
/// - `back-spring`: one torsional spring from the pelvis (thigh cuffs) to a
///   2 kg trunk frame behind the mid-back, across lumbar_flexion and
///   thoracic_flexion (a passive back support such as the Laevo); the frame
///   rigidly welded to the trunk, or on a compliant strap (`attachment`).
/// - `ankle-spring`: a spring across each ankle_flexion, pushing on a foot
///   plate (massless by default), resisting dorsiflexion beyond the rest
///   angle; with `clutch` each engages only while its foot is on the ground
///   (an ideal clutch: no engagement dynamics), as in passive ankle
///   exoskeletons (Collins, Wiggin & Sawicki 2015, Nature 522:212).
/// - `hip-spring`: a spring across each hip, between a trunk cuff and a thigh
///   cuff 0.2 m below the hip (massless by default), resisting flexion of
///   trunk against thigh beyond the rest angle (a passive hip exoskeleton).
///   It spans hip_flexion plus the spine DoFs the model moves (lumbar and
///   thoracic flexion in the whole-body lifter: the trunk–thigh angle is
///   their sum); with the spine locked (walking) it acts pelvis to thigh.
/// - `hip-motor`: a motor across each hip between the trunk and thigh cuffs
///   (the SPEXOR design of the lifting study, Millard et al. 2017: peak
///   torque 66.7 N·m per motor), each an OCP control with |τ| ≤ torque_max
///   and |τ·θ̇| ≤ power_max; segments: thigh bars + cuffs and a trunk bar +
///   cuff of `mass` each and a pelvis module of 2·mass carrying the drives.
///   With a stiffness (optimised or > 0) a parallel spring per side as
///   `hip-spring`'s. Needs the spine (the whole-body lifter).
/// A model that lumps the left and right limbs into one (the whole-body
/// lifter: both legs move together) names the lumped DoF without the side
/// suffix ("hip_flexion"); a device's `<dof>_l` and `<dof>_r` parts both act
/// on it, so the lumped limb feels both sides' torques.
/// Springs of a two-sided device share one stiffness and rest angle (the
/// tasks are symmetric); each is fixed or optimised within bounds.

#include <map>
#include <string>
#include <vector>

#include "devices/exoskeleton.hpp"
#include "model/model.hpp"

namespace bodytwin::devices {

/// How a device's frame sits on the body it is strapped to.
enum class Attachment { Rigid, Compliant };
const char* to_string(Attachment a);  ///< "rigid" / "compliant"
/// Parses "rigid" / "compliant"; false for another name.
bool parse_attachment(const std::string& name, Attachment& out);

/// What a user asks for: a catalogue device and its values. Start from
/// `describe(type)` (the device's defaults) and change what the user gave.
struct DeviceDescription {
  std::string type;        ///< a catalogue name, e.g. "back-spring"
  DesignValue stiffness;   ///< [N·m/rad] of each spring, >= 0
  DesignValue rest_angle;  ///< [rad] of the spanned DoFs at zero spring torque
  double mass = 0;         ///< [kg] of each segment (frame, plate, cuff) the device straps on
  bool clutch = false;     ///< springs engaged only while their foot is on the ground (ankle-spring)
  /// back-spring: the trunk frame welded to the trunk, or on a quasi-static
  /// strap (a spring in series with the back spring; predict/lifting.hpp).
  Attachment attachment = Attachment::Rigid;
  /// Strap of a compliant attachment, along the trunk's x and z [N/m]: the
  /// middle of the linear interface stiffnesses Schiebl et al. (2025,
  /// Sensors 25:4605) measured on an upper-arm exoskeleton cuff on 21
  /// subjects, medians 2.1–4.5 N/mm by direction. Quasi-static: sets only
  /// the reported slides.
  double cuff_stiffness = 3000;
  /// [N·m/rad] about y, in series with the back spring: the frame passes the
  /// spring's moment on as a couple of its two pads d = 0.4 m apart (the
  /// frame's height), each as stiff as the strap: k·d²/2. (The same rule gives
  /// Schiebl's ≈ 0.2 N·m/° ≈ 11 N·m/rad about the cuff's transverse axes for
  /// pads ≈ 9 cm apart, a cuff's width.)
  double cuff_rotational_stiffness = 240;
  /// hip-motor: peak torque of each motor [N·m] (the study's SPEXOR limit) and
  /// its mechanical power limit [W]. The study gives no power limit; 150 W is
  /// an assumed rating of a compact hip drive (about what a 66.7 N·m motor
  /// delivers at 2.2 rad/s, the hip's speed in a brisk stoop): set the device's.
  double torque_max = 66.7;
  double power_max = 150;

  /// "" if the description can be built, else one line naming the bad value
  /// and what to do. `names` maps field names ("type", "stiffness",
  /// "rest_angle", "mass", "attachment", "cuff_stiffness",
  /// "cuff_rotational_stiffness") to what the user typed them as (a CLI flag,
  /// a subject-file key); a field not in the map is named as such.
  std::string validate(const std::map<std::string, std::string>& names = {}) const;
};

/// One entry of the catalogue.
struct DeviceType {
  std::string name;                ///< e.g. "hip-spring"
  std::string summary;             ///< one line, for --help
  std::vector<std::string> spans;  ///< DoF names a model must have
  DeviceDescription defaults;
  /// Adds the device's parts for `d` to `exo` on `model` (which has `spans`).
  void (*build)(const DeviceDescription& d, const Model& model, Exoskeleton& exo);
};

/// `dof` without a side suffix "_l"/"_r" (the lumped DoF's name); `dof` itself if it has none.
std::string lumped_name(const std::string& dof);

/// Every device, in the order --help lists them.
const std::vector<DeviceType>& device_catalogue();
/// "back-spring, ankle-spring, hip-spring": the names, for messages and help.
std::string device_names();
/// The entry named `type`; nullptr if there is none.
const DeviceType* find_device(const std::string& type);
/// The defaults of `type`; throws InputError naming the catalogue for an unknown type.
DeviceDescription describe(const std::string& type);
/// The names of the devices that span only DoFs among `dofs` (a task's
/// model's DoF names; a lumped DoF stands for both sides), in catalogue order.
std::vector<std::string> devices_fitting(const std::vector<std::string>& dofs);
/// The DoFs of `type` that `model` lacks, ", "-joined; "" if the device fits.
std::string missing_dofs(const DeviceType& type, const Model& model);

/// Builds the devices on `model` (the task's model; `task` names it in
/// messages) into one exoskeleton, validated against the model. Throws
/// InputError for a description validate() rejects, and ModelError naming
/// the device and the DoFs the task's model lacks.
Exoskeleton build_exoskeleton(const std::vector<DeviceDescription>& devices, const Model& model,
                              const std::string& task);

}  // namespace bodytwin::devices
