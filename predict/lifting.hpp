#pragma once
/// \file
/// Stoop lifting of a box with and without a passive
/// back-support exoskeleton, after Millard, Sreenivasa & Mombaur (2017),
/// "Predicting the motions and forces of wearable robotic systems using
/// optimal control", Front. Robot. AI 4:41 (3 stages bend / pause / lift with
/// 15 / 12 / 15 shooting intervals, 15 kg box, minimum squared activations).
///
/// Model: the subject's 39-DoF model (model/fullbody_template.hpp, from the
/// scaling step's URDF) reduced to the sagittal plane (ocp/reduced_model.hpp)
/// with 2 DoFs, hinges about world y (positive = flexion / forward):
///   lumbar_flexion and thoracic_flexion; the pelvis is held upright (root
///   locked, legs removed: the bend happens in the spine only).
/// Both arms are locked reaching forward/down (shoulder and elbow flexion at
/// the angles given, default 1.45 and 0.1 rad: vertical when the trunk is
/// bent to the box), the other DoFs at 0 (thoracic and neck straight); the
/// legs are removed (stoop lifting: feet flat and knees locked, the legs are
/// static and the foot–ground constraint holds by construction). This is a
/// simplification of the study's stoop, which bends mostly at the hip: with
/// the hip free (root_tilt) the light pelvis sits between the strong hip and
/// lumbar muscles, a fast mode that kept IPOPT's L-BFGS from converging on
/// coarse grids (600+ iterations, also with free shoulders and elbows); the
/// lumbar moment only needs the upper body's and the box's levers, which the
/// spine bend reproduces. Controls are the 4 activations a ∈ [0, 1] of the
/// lumbar and thoracic extensor/flexor pairs; the objective is ∫ Σ a² dt
/// over the three stages.
///
/// Stages: bend (no load, from upright rest until the hand's grip point is on
/// the box handle), pause (the grip point stays on the handle and the body is
/// still: the box rests on the floor — without the zero velocities the
/// optimiser swung the trunk between the nodes of the pause to start the lift
/// with momentum, a 35 % too high lumbar peak on the study's grid), lift (the box
/// rigidly held: its mass and inertia added to the hand — the hand–box
/// constraint — until upright rest: lumbar and thoracic at 0, velocities 0).
/// The box handle is where the grip point is in the `grasp_pose`.
///
/// Exoskeleton: any device of the catalogue (devices/catalogue.hpp) whose
/// DoFs the lifter has: the back spring (from the thigh cuffs to a trunk
/// frame, across lumbar_flexion and thoracic_flexion). The legs are not
/// modelled (they are static in a stoop), so the thigh end of the spring
/// pushes on the locked pelvis and only the trunk frame has an attachment
/// to the human:
/// - rigid (default, as the study's loop constraints): the frame is welded
///   to the trunk.
/// - compliant: the frame sits on the trunk through a strap (the device's
///   ExoCuff "trunk_cuff": linear springs along the trunk's x and z,
///   k [N/m], and about y, k_r [N·m/rad]), modelled quasi-statically: the
///   frame moves with the trunk (its 2 kg and inertia ride on the trunk body,
///   as with the rigid attachment) and the strap's deflection is algebraic —
///   at every instant the frame is in equilibrium between the strap's spring
///   law, the back spring's moment and the frame's weight and inertial load
///   (d'Alembert, from the trunk's acceleration):
///     tilt:   k_r δθ = τ − I_yy α,  τ = b − k δθ   (b: the spring's torque at
///             δθ = 0; α: the trunk's angular acceleration, itself linear in τ)
///     slides: k (δx, δz) = m (g − a_A) in trunk axes (a_A: the attachment
///             point's acceleration),
///   a 2×2 linear solve per evaluation (closed form, no extra states). In
///   statics τ = k_r/(k_r + k)·b: the strap's tilt is a spring in series with
///   the back spring (k_eff = k k_r/(k + k_r)); the slides (mm) only move the
///   frame's weight by < 1 % of its lever and are neglected in the dynamics,
///   so k only sets the reported slides. The spring torque output is τ.
///   Why quasi-static is valid: the strap's modes with the trunk held are
///   √(k/m) = √(3000/2) = 39 rad/s (6.2 Hz) in translation and
///   √((k_r + k)/I_yy) ≥ √(240/0.042) = 76 rad/s (12 Hz) in tilt, while the
///   lift's motion (stages of 1.0 / 0.4 / 1.0 s) has its content below
///   ~1–2 Hz: a base-excited oscillator at a frequency ratio r lags its
///   static deflection by a factor 1/(1 − r²), < 3 % for r ≤ 1/6. The
///   dynamic frame (3 states on stiff springs) made a fast mode that IPOPT's
///   L-BFGS on the coarse shooting grid did not converge on (see
///   predict/README.md). Damping of the strap has no effect in this model
///   (no deflection rates), so there is no damping option.
///
/// Results per node (`Stage::outputs`): net human joint moments (muscles) at
/// the lumbar and thoracic joints [N·m, positive = flexion], lumbar extension moment
/// (= −lumbar moment), grip position, the device outputs of
/// devices/device_outputs.hpp (`back_spring_torque_Nm`), and per exo segment
/// its interaction force/moment on the human at its attachment
/// (`<segment>_fx_N`, `_fz_N` world x, z [N], `_my_Nm` world y [N·m];
/// Newton–Euler of the segment); with a compliant cuff also the strap's force
/// and moment on the human from its spring law and the equilibrium
/// deflection, `trunk_cuff_fx_N`, `trunk_cuff_fz_N` (world x, z) and
/// `trunk_cuff_my_Nm` (world y, about the attachment point), and the
/// deflection itself, `trunk_cuff_dx_m`, `trunk_cuff_dz_m` (along the trunk's
/// x, z) and `trunk_cuff_dtheta_rad` — the same wrench as `interaction_*` by
/// a second route (tests/ocp/test_lifting_cuff.cpp checks they agree).

#include <array>
#include <map>
#include <string>
#include <vector>

#include "devices/catalogue.hpp"
#include "model/model.hpp"
#include "model/muscle_set.hpp"
#include "ocp/reduced_model.hpp"
#include "ocp/solver.hpp"
#include "predict/muscle_drive.hpp"
#include "predict/names.hpp"

namespace bodytwin::predict {

struct SagittalLifter {
  ReducedModel reduced;
  MuscleSet muscles;
  std::vector<MuscleDrive> drives;      ///< one per control, in control order
  int lumbar = -1, thoracic = -1;       ///< reduced DoF indices
  int trunk_body = -1, hand_body = -1;  ///< reduced bodies
  Eigen::Vector3d grip =
      Eigen::Vector3d::Zero();  ///< [m] grip point (right hand's centre of mass) in the body carrying the hand
};

/// The DoFs the lifter keeps free (lumbar_flexion, thoracic_flexion): a
/// device fits the task if it spans only these (devices::devices_fitting).
const std::vector<std::string>& lifting_dofs();

/// Reduces `subject` (a 39-DoF template model, e.g. the scaling step's URDF)
/// and picks the muscles of `set` (names `<dof>.extensor` / `<dof>.flexor`).
/// Throws ModelError naming a missing DoF, body or muscle.
SagittalLifter make_sagittal_lifter(const Model& subject, const MuscleSet& set, double shoulder_flexion = 1.45,
                                    double elbow_flexion = 0.1);

struct LiftingOptions {
  double box_mass = 15.0;                          ///< [kg] (the study's box)
  double box_size = 0.3;                           ///< [m] edge of the cube used for the box's inertia
  std::array<int, 3> intervals{15, 12, 15};        ///< bend, pause, lift (the study's grid)
  std::array<double, 3> durations{1.0, 0.4, 1.0};  ///< [s] fixed stage durations
  /// Pose [rad] (root_tilt, lumbar_flexion) whose grip point defines the box handle.
  std::array<double, 2> grasp_pose{0.9, 0.8};
  /// "" if the options can be used, else one line naming the bad option and
  /// what to do. `names` maps field names ("box_mass", "box_size",
  /// "intervals", "durations") to what the user typed them as (a CLI flag, a
  /// subject-file key); a field not in the map is named as such. (The
  /// device's values are DeviceDescription::validate's.)
  std::string validate(const std::map<std::string, std::string>& names = {}) const;
};

/// Stage interval counts (bend, pause, lift) from numbers as a user gave them
/// (a CLI list, a YAML sequence; NaN for an entry that is not a number): ""
/// with `intervals` set, or what is wrong (for the caller to prefix with the
/// option's name). The ranges are LiftingOptions::validate's.
std::string lifting_intervals(const std::vector<double>& counts, std::array<int, 3>& intervals);

struct LiftingTask {
  Problem problem;
  InitialGuess guess;
  Exoskeleton exo;  ///< the device, with parameter indices assigned (empty without one)
  std::vector<std::string> output_names;
  /// The model of the states: the reduced human (no exo inertia: the task
  /// adds the frame's to the trunk body).
  Model model;
};

/// Builds the 3-stage problem (see the file comment) with the exoskeleton
/// `exo` (devices::build_exoskeleton on body.reduced.model; empty: none).
/// Throws InputError with LiftingOptions::validate's message for bad
/// options, and for a device with a compliant cuff the task cannot model (it
/// models one quasi-static strap under one spring).
LiftingTask lifting_task(const SagittalLifter& body, const LiftingOptions& options, const Exoskeleton& exo = {});

/// Figures of one solved lifting task.
struct LiftingReport {
  double objective = 0;                    ///< ∫ Σ a² dt [s]
  double peak_lumbar_extension = 0;        ///< max extension moment [N·m]
  double cumulative_lumbar_extension = 0;  ///< ∫ max(0, extension moment) dt [N·m·s]
  double peak_thoracic_extension = 0;      ///< [N·m]
  double peak_interaction_force = 0;       ///< max |F| of any exo segment on the human [N] (0 without exo)
  double peak_interaction_moment = 0;      ///< max |M_y| [N·m]
  double peak_exo_torque = 0;              ///< max |torque| of any spring or motor [N·m]
  /// Compliant attachment: max |F| [N] and |M_y| [N·m] of the strap on the
  /// human over all cuffs (0 for a rigid one, whose equivalent is the interaction above).
  double peak_strap_force = 0;
  double peak_strap_moment = 0;
  /// Every device output's peak |value| under its own name (devices/device_outputs.hpp).
  std::vector<std::pair<std::string, double>> device_peaks;
};
LiftingReport lifting_report(const LiftingTask& task, const Solution& solution);

}  // namespace bodytwin::predict
