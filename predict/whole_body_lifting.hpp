#pragma once
/// \file
/// Whole-body stoop lifting of a box, after Millard, Sreenivasa & Mombaur
/// (2017), "Predicting the motions and forces of wearable robotic systems
/// using optimal control", Front. Robot. AI 4:41: the study's 12 sagittal
/// DoFs, feet held flat on the ground, the box held by the hands during the
/// lift, 18 torque muscles, three stages bend / pause / lift (1.65 / 0.72 /
/// 1.17 s on 15 / 12 / 15 shooting intervals), minimum ∫ Σ a² dt.
///
/// Model: the subject's 39-DoF model (model/fullbody_template.hpp, from the
/// scaling step's URDF) reduced to the sagittal plane (ocp/reduced_model.hpp)
/// with the left and right limbs lumped, as the study's model: the left leg
/// and arm are removed and the right ones carry both sides' inertia (2×
/// their own: the scaled body is symmetric) and both sides' muscles (drive
/// gain 2). DoFs, hinges about world y (template signs, flexion positive):
///   root_tx, root_tz [m], root_tilt (pelvis pitch);
///   hip_flexion, knee_flexion, ankle_flexion (the lumped leg);
///   lumbar_flexion, thoracic_flexion, neck_flexion;
///   shoulder_flexion, elbow_flexion, wrist_flexion (the lumped arm).
/// The lumped DoFs are named without the side suffix (devices/catalogue.hpp:
/// a device's left and right parts both act on them). Everything else is
/// locked at 0. Muscles: the set's `<dof>.extensor` / `<dof>.flexor` pair of
/// each of the 9 hinges (right side for the limbs), passive curves off
/// (predict/muscle_drive.hpp); controls are their 18 activations a ∈ [0, 1].
///
/// Feet: flat on the ground for the whole lift, the foot's heel contact
/// point held in x and z and its toe contact point in z (markers
/// RHEEL_CONTACT, RTOE_CONTACT; at their positions in the upright pose
/// q = 0). The feet close the kinematic loop, so the pelvis (root_tx,
/// root_tz, root_tilt) follows from the legs' angles: the task's states are
/// the 9 hinges' angles and rates (model DoFs 3–11 in model order,
/// `Problem::state_names`), and the pelvis pose and rates are computed from
/// them in closed form at every evaluation (coordinate partitioning, Wehage
/// & Haug 1982), so every state has the foot exactly on its points. The
/// accelerations and the ground's forces are those of constrained forward
/// dynamics of the 12-DoF body (model/constrained_dynamics.hpp). Path
/// constraints at every node: heel and toe normal forces ≥ 0 — which is the
/// centre of pressure between heel and toe, inside the foot — and
/// |Fx| ≤ μ·Fz (friction cone).
///
/// Stages: bend (from upright rest, q = 0 and q̇ = 0, until the grip point —
/// the hand's centre of mass — is on the box handle: a point constraint at
/// the pause's first node), pause (the body is still, q̇ = 0 at every node,
/// so the grip stays on the handle: the box rests on the floor), lift
/// (the box's mass and inertia added to the hand at the grip point — the
/// hand–box constraint of a rigidly held box; its centre is put at the grip,
/// as in the spine lifter — until upright rest again: every DoF but the arm's
/// at 0, all velocities 0; the arm holds the box where it ends up). The
/// handle is at `handle` from the heel contact point: by default where the
/// study's subject held it (data/lifting2017/mocap).
///
/// Exoskeleton: any catalogue device whose DoFs the lifter has (hip-motor,
/// hip-spring, back-spring, ankle-spring); its segments add their inertia to the bodies
/// they are strapped to (rigid attachment), motors are controls bounded by
/// ±torque_max with |τ θ̇| ≤ power_max at every node. Compliant cuffs are not
/// modelled in this task (the spine lifter, predict/lifting.hpp, has the
/// back spring's quasi-static strap).
///
/// Outputs per node (`Stage::outputs`, the names of predict/lifting.hpp
/// where they mean the same): net human (muscle) moments [N·m, flexion
/// positive] `<dof>_moment_Nm` of the 9 hinges (lumbar_moment_Nm …),
/// lumbar_extension_moment_Nm, grip_x_m, grip_z_m; the ground's force on
/// the foot: heel_fx_N, heel_fz_N, toe_fz_N, grf_x_N, grf_z_N (world x, z)
/// and the centre of pressure cop_x_m (forward of the heel contact point, on
/// the ground; between 0 and the toe point: inside the foot); the pelvis
/// pose root_tx_m, root_tz_m (from its upright place) and root_tilt_rad
/// (forward pitch positive, as the model's root_tilt); the device
/// outputs (devices/device_outputs.hpp); per exo segment its interaction
/// wrench on the human at its attachment, `<segment>_fx_N`, `_fz_N` (world),
/// `_my_Nm` (world y), and the same force in the body's axes: `_normal_N`
/// (along the body's x, perpendicular to the limb or trunk) and `_shear_N`
/// (along the body's z, along it).

#include <array>
#include <map>
#include <string>
#include <vector>

#include "devices/exoskeleton.hpp"
#include "model/model.hpp"
#include "model/muscle_set.hpp"
#include "ocp/reduced_model.hpp"
#include "ocp/solver.hpp"
#include "predict/lifting.hpp"
#include "predict/muscle_drive.hpp"
#include "predict/names.hpp"

namespace bodytwin::predict {

struct WholeBodyLifter {
  ReducedModel reduced;
  MuscleSet muscles;                ///< passive curves off
  std::vector<MuscleDrive> drives;  ///< one per control: per hinge (hinges() order) extensor then flexor
  int root_x = -1, root_z = -1, root_pitch = -1;
  /// The 9 actuated hinges: hip, knee, ankle, lumbar, thoracic, neck, shoulder, elbow, wrist.
  std::array<int, 9> hinge{};
  int foot_body = -1, hand_body = -1;
  Eigen::Vector3d heel = Eigen::Vector3d::Zero(), toe = Eigen::Vector3d::Zero();  ///< [m] in the foot body
  Eigen::Vector3d grip = Eigen::Vector3d::Zero();  ///< [m] hand's centre of mass in the hand body
  int lumbar() const { return hinge[3]; }
  int thoracic() const { return hinge[4]; }
};

/// Names of the lifter's hinges in `WholeBodyLifter::hinge` order.
const std::array<const char*, 9>& whole_body_hinges();

/// The lifter's DoF names (root_tx, root_tz, root_tilt, then the hinges; the
/// lumped ones without side suffix): a device fits if it spans only these
/// (devices::devices_fitting).
const std::vector<std::string>& whole_body_lifting_dofs();

/// Reduces `subject` (a 39-DoF template model) and picks the muscles of
/// `set`. Throws ModelError naming a missing DoF, body, contact marker or muscle.
WholeBodyLifter make_whole_body_lifter(const Model& subject, const MuscleSet& set);

struct WholeBodyLiftingOptions {
  /// Box, grid and stage durations (LiftingOptions::validate checks them;
  /// its grasp_pose is the spine lifter's and unused here). Defaults: the
  /// study's durations 1.65 / 0.72 / 1.17 s.
  LiftingOptions lifting = study_lifting_options();
  /// [m] box handle (where the grip point is while the hands hold the box)
  /// from the heel contact point: forward (x) and above the ground (z). The
  /// study's stoop 1 during the pause (data/lifting2017/mocap, frames 100–109):
  /// the mean of the RWRA, RWRB and RFIN markers is 0.42 m ahead of the heel
  /// marker RHEE and 0.31 m above the ground (the hands hold the box by
  /// handles near its top: its centre is 0.118 m high, its top 0.243 m).
  std::array<double, 2> handle{0.42, 0.31};
  double friction = 0.8;  ///< μ of the foot's friction cone

  static LiftingOptions study_lifting_options() {
    LiftingOptions o;
    o.durations = {1.65, 0.72, 1.17};
    return o;
  }
  /// "" if usable, else one line naming the bad option (names as LiftingOptions::validate's, plus "handle",
  /// "friction").
  std::string validate(const std::map<std::string, std::string>& names = {}) const;
};

/// Builds the 3-stage problem (see the file comment) with `exo`
/// (devices::build_exoskeleton on body.reduced.model; empty: none). Throws
/// InputError for bad options or a device with a compliant cuff.
LiftingTask whole_body_lifting_task(const WholeBodyLifter& body, const WholeBodyLiftingOptions& options,
                                    const Exoskeleton& exo = {});

/// `base` with the settings the whole-body task is solved with: the block
/// SR1 Hessian (HessianApproximation::BlockSr1: one quasi-Newton block per
/// shooting interval and constraint) and 2 SDIRK2 sub-steps per interval.
/// Why: IPOPT's L-BFGS reaches the same objective (to 1e-4) but not the
/// tolerance 1e-6 in 2500 iterations; block SR1 converges from the task's
/// guess (bench/results/ocp_solves.md).
SolverOptions whole_body_solver_options(SolverOptions base);

/// Per-node figures of a solved whole-body task beyond LiftingReport's.
struct WholeBodyLiftingReport {
  LiftingReport common;             ///< lumbar peaks, interaction peaks, device peaks (lifting_report)
  double min_normal_force = 0;      ///< smallest heel or toe normal force [N] (≥ 0: COP inside the foot)
  double cop_min = 0, cop_max = 0;  ///< [m] range of the centre of pressure from the heel contact point
  double peak_grf_z = 0;            ///< [N]
  /// Peak |normal|, |shear| [N] and |moment| [N·m] of each exo segment: {segment, {normal, shear, moment}}.
  std::vector<std::pair<std::string, std::array<double, 3>>> cuff_peaks;
};
WholeBodyLiftingReport whole_body_lifting_report(const LiftingTask& task, const Solution& solution);

}  // namespace bodytwin::predict
