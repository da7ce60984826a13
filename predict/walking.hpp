#pragma once
/// \file
/// Walking with and without a passive ankle exoskeleton
/// (after the seed study's walking example, Millard, Sreenivasa & Mombaur
/// 2017, Front. Robot. AI 4:41, Figure 2: excitations, activations and muscle
/// torques at the ankle over a stride with the stage changes marked).
///
/// Model: the subject's 39-DoF model (model/fullbody_template.hpp, from the
/// scaling step's URDF) reduced to the sagittal plane (ocp/reduced_model.hpp)
/// with 9 DoFs: root_tx, root_tz [m] and root_tilt [rad] (pelvis pitch) free,
/// hip_flexion, knee_flexion and ankle_flexion [rad] of both legs free
/// (template signs: hip and knee flexion, ankle dorsiflexion positive);
/// everything else locked at 0 (arms hanging at the sides, spine straight,
/// no hip adduction/rotation). Muscles: the subject's hip/knee/ankle flexion
/// extensor/flexor pairs (`MuscleDrive`, 12 muscles), passive curves off
/// (λP = 1, as the lifting task: the set's passive curves are fits of
/// seated/knee-flexed postures). The ankle muscles have Thelen activation
/// dynamics (model/activation_dynamics.hpp, the set's tca/tcd, smooth
/// switch): their activations are states and their controls are excitations
/// e ∈ [0, 1]; by default all 12 muscles (`all_activation_dynamics`: then
/// the activations are periodic too; without it the hip and knee muscles
/// are driven by activations directly, controls a ∈ [0, 1], which may jump
/// at the periodic boundary).
/// Objective: ∫ Σ u² dt over the step (u = the controls: excitations or
/// activations).
///
/// Stride: one step (half a stride) with left/right symmetry, two stages:
///   0 "single support": right foot flat on the ground (heel contact point
///     held in x and z, toe contact point in z: 3 independent rows, no
///     redundancy), left foot swinging above the ground (heel and toe
///     contact points z ≥ 0); ends with the left foot flat on the ground at
///     the step length d ahead of the right heel (point constraint);
///   transition: left heel strike, a plastic impact (model/impact.hpp) of
///     the double-support constraint set: the left foot's contact points
///     stop (the foot lands flat — a simplification of heel-then-toe
///     contact);
///   1 "double support": both feet flat on the ground; at its end the right
///     foot lifts off (no transition: the release needs no impulse).
/// Periodicity (`link_constraints`): the state at the start of single
/// support equals the left/right mirrored state at the end of double support
/// (hip, knee, ankle and the muscle activations swapped between the sides)
/// moved back by d along x. The second half of the stride is the mirror of
/// the first, so one step describes the whole periodic stride; plots of the
/// right ankle over a full stride take the left ankle's step for its second
/// half. Average speed v (option) and stage durations (fixed) give
/// d = v·(T_single + T_double).
/// Foot contact inside the stage ODE: constrained forward dynamics
/// (model/constrained_dynamics.hpp) with Baumgarte stabilisation (ω = 20/s:
/// shooting-node drift of the held points decays instead of accumulating).
/// Contact forces are `Stage::outputs` (world x, z, force of the ground on
/// the foot [N]); path constraints in each stance: heel and toe normal force
/// ≥ 0 and |Fx| ≤ μ·(Fz_heel + Fz_toe) (one friction cone per foot).
/// Simplifications: feet stay flat while in contact (no heel rise or toe
/// roll: the ankle's plantarflexion moment comes from the centre of pressure
/// moving to the toe), instantaneous flat landing, no arm swing.
///
/// Exoskeleton: any device of the catalogue (devices/catalogue.hpp) whose
/// DoFs the walker has: the clutched ankle springs (each engaged only while
/// its foot is on the ground: the left one in double support, the right one,
/// in stance for the whole step, always), the hip springs. The task passes
/// each stage's feet on the ground to Exoskeleton::engaged; the device's
/// segments add their mass to the bodies they are strapped to; its outputs
/// are the columns of devices/device_outputs.hpp (e.g.
/// `ankle_spring_r_torque_Nm`).

#include <array>
#include <string>
#include <vector>

#include "devices/exoskeleton.hpp"
#include "model/model.hpp"
#include "model/muscle_set.hpp"
#include "ocp/reduced_model.hpp"
#include "ocp/solver.hpp"
#include "predict/muscle_drive.hpp"
#include "predict/names.hpp"

namespace bodytwin::predict {

struct SagittalWalker {
  ReducedModel reduced;
  MuscleSet muscles;  ///< passive curves off
  std::vector<MuscleDrive>
      drives;  ///< one per control, in control order (left then right; hip, knee, ankle; extensor, flexor)
  int root_x = -1, root_z = -1, root_pitch = -1;                ///< reduced DoFs
  std::array<int, 2> hip{-1, -1}, knee{-1, -1}, ankle{-1, -1};  ///< reduced DoFs, index 0 = left, 1 = right
  std::array<int, 2> shank_body{-1, -1}, foot_body{-1, -1};     ///< reduced bodies
  /// [m] heel and toe contact points (markers *HEEL_CONTACT / *TOE_CONTACT, on the sole) in the foot body.
  std::array<Eigen::Vector3d, 2> heel, toe;
};

/// The DoFs the walker keeps free (root_tx, root_tz, root_tilt, hip, knee and
/// ankle flexion of both legs): a device fits the task if it spans only these
/// (devices::devices_fitting).
const std::vector<std::string>& walking_dofs();

/// Reduces `subject` (a 39-DoF template model, e.g. the scaling step's URDF)
/// and picks the muscles of `set`. Throws ModelError naming a missing DoF,
/// body, contact marker or muscle.
SagittalWalker make_sagittal_walker(const Model& subject, const MuscleSet& set);

struct WalkingOptions {
  double speed = 1.2;                           ///< [m/s] average forward speed
  std::array<int, 2> intervals{20, 6};          ///< single, double support
  std::array<double, 2> durations{0.42, 0.12};  ///< [s] single, double support (step 0.54 s)
  double friction = 0.8;                        ///< μ of the friction cone
  double swing_height = 0.05;                   ///< [m] foot lift of the initial guess at mid-swing
  /// Hip and knee muscles with activation dynamics too (controls = 12 excitations,
  /// activations periodic); false: only the ankle muscles, hip and knee driven by activations.
  bool all_activation_dynamics = true;
};

/// `counts` as the walking task's shooting intervals (single, double
/// support; a CLI list, a YAML sequence; NaN for an entry that is not a
/// number): "" with `intervals` set, or what is wrong, for the caller to
/// prefix with the option's name and follow with an example in its syntax.
std::string walking_intervals(const std::vector<double>& counts, std::array<int, 2>& intervals);

struct WalkingTask {
  Problem problem;
  InitialGuess guess;
  Exoskeleton exo;  ///< the device, with parameter indices assigned (empty without one)
  std::vector<std::string> output_names;
  double step_length = 0;  ///< [m] d = v·(T_single + T_double)
  /// State index of each drive's activation, −1 if the control is the activation.
  std::vector<int> activation_state;
};

/// Builds the two-stage problem (see the file comment) with the exoskeleton
/// `exo` (devices::build_exoskeleton on body.reduced.model; empty: none).
/// Throws InputError for bad options (non-positive intervals, durations or
/// speed, negative friction) and for a device with a compliant cuff or a
/// motor (not modelled in walking yet).
WalkingTask walking_task(const SagittalWalker& body, const WalkingOptions& options, const Exoskeleton& exo = {});

/// Figures of one solved walking task.
struct WalkingReport {
  double objective = 0;                  ///< ∫ Σ u² dt over the step [s]
  double peak_ankle_plantarflexion = 0;  ///< max human (muscle) plantarflexion moment of either ankle [N·m]
  double peak_spring_torque = 0;         ///< max |torque| of any device spring [N·m] (0 without exo)
  double min_normal_force = 0;           ///< smallest heel or toe normal force in contact [N]
  double stiffness = 0, rest_angle = 0;  ///< design of the first spring [N·m/rad], [rad] (0 without exo)
  /// Every device output's peak |value| under its own name (devices/device_outputs.hpp).
  std::vector<std::pair<std::string, double>> device_peaks;
  double step_length = 0;  ///< [m]
};
WalkingReport walking_report(const WalkingTask& task, const Solution& solution);

/// A warm start for the exo task from a solution of the no-exo task of the
/// same body and options (same states, controls, constraints): its variables
/// and multipliers with the given parameters appended (e.g. the spring at
/// k = 0, where the exo task has the no-exo motion and objective). Pass it as
/// solve()'s `warm_start`.
Solution with_parameters(const Solution& no_exo, const std::vector<double>& parameters);

}  // namespace bodytwin::predict
