#pragma once
/// \file
/// Identification through optimal control. A tracking
/// problem follows a measured stoop lift with the dynamics of the lifting task
/// (predict/lifting.hpp) and has torque-muscle strength scales and, optionally,
/// the back-spring's stiffness and rest angle as free global parameters.
///
/// Measured motion: the study's 2-D inverse kinematics (lifting2017
/// `ik/qIK_stoopK_2D.csv`, Millard, Sreenivasa & Mombaur 2017): no header, one
/// row per frame (50 Hz), column 0 time [s], columns 1–18 the generalized
/// coordinates of vuaHuman2d.lua after the box (the layout of `id/q_stoopK.csv`
/// without its 3 box columns): 1–3 pelvis x, z [m] and tilt [rad], 4–6 right
/// hip/knee/ankle, 7–9 left leg, 10 lumbar (MiddleTrunk), 11 thoracic
/// (UpperTrunk), 12 head, 13–18 arms; angles in radians (hinges about +y,
/// positive = forward flexion: the pelvis tilt grows from 0.19 to 1.46 rad as
/// the subject bends).
///
/// Mapping onto the lifter (2 DoFs, pelvis upright, legs removed):
///   lumbar_flexion   = (pelvis tilt + lumbar) − its value in the first frame
///                      (the lower trunk's inclination: the study's subject
///                      bends mostly at the hip, our lifter at the lumbar joint)
///   thoracic_flexion = thoracic − its value in the first frame
/// Limitation: the hip's share of the bend is moved to the lumbar joint, so
/// the lumbar torque of the model carries what was the hip's and the lumbar
/// joint's moment about a pivot ~0.1 m above the hip; the first frame is taken
/// as upright (0, 0), whatever the subject's posture was.
///
/// Stages: the lifting task's bend / pause / lift (the box in the hands during
/// the lift). From the measurement, the pause is where the lower trunk's
/// angle (our lumbar_flexion) stays within `plateau` of its maximum: it starts
/// at the first and ends at the last frame of that plateau (the box leaves the
/// floor when the trunk starts to extend: at 2.24 s in stoop1, where the box of
/// `id/q_stoop1.csv` has risen 14 mm, the lower trunk is 0.05 rad below its
/// peak; the thoracic spine already extends during the pause, so it is left out).
/// `phases` overrides the detection (e.g. for a synthetic motion).
///
/// Objective (Stage::residual only, so HessianApproximation::GaussNewton works):
///   ½ Σ_nodes [ Σ_dof ((q − q_meas(t)) / angle_sd)²  +  effort_weight·w_k·Σ a² ]
/// with q_meas interpolated linearly at the node time, w_k the trapezoid
/// weight of the node [s] (so the effort term approximates effort_weight·∫Σa² dt,
/// the lifting task's objective), and the tracking term counted once at a stage
/// boundary. No other constraint than the dynamics and the bounds: the motion
/// follows the data, not the lifting task's grip or end conditions.
///
/// What the data can determine: the activations are free controls, so any
/// change of muscle torque a parameter makes can be undone by the activations;
/// parameters are determined only through the effort term (the assumption that
/// the subject moves with least effort, as the predictive study does). A
/// strength scale multiplies τiso·a, and a stronger muscle needs a smaller
/// activation for the same torque, so the effort term always prefers the
/// upper bound: strength is NOT identifiable from kinematics (it ends at its
/// bound or, for an unused muscle, has no effect). The spring's stiffness and
/// rest angle with known strength are: a spring moment is not proportional to
/// the activations (see ocp/parameter_uncertainty.hpp for the standard errors
/// and the flags).

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ocp/parameter_uncertainty.hpp"
#include "predict/lifting.hpp"
#include "predict/names.hpp"

namespace bodytwin::predict {

/// A measured lift on the lifter's DoFs.
struct MeasuredLift {
  std::string source;                    ///< file name, for messages and reports
  std::vector<double> time;              ///< [s], strictly increasing, starts at 0
  std::vector<std::array<double, 2>> q;  ///< [rad] (lumbar_flexion, thoracic_flexion) per frame
};

/// Parses the ik CSV text (format and mapping: file comment). `where` names
/// the file in messages. Throws ParseError for a short row (naming the missing
/// column), a non-number or NaN, fewer than 10 frames or a time that does not
/// increase.
MeasuredLift parse_lifting_ik(const std::string& text, const std::string& where);
MeasuredLift read_lifting_ik(const std::string& path);

struct LiftingTrackingOptions {
  /// Box and `intervals` per stage; `durations` and `grasp_pose` are not used.
  LiftingOptions lifting;
  /// The device worn in the recording, its design values free (identified
  /// with the strengths) or fixed (devices::build_exoskeleton on the lifter's
  /// model); empty: none.
  Exoskeleton exo;
  /// Strength scale of each muscle in control order (lumbar extensor, lumbar
  /// flexor, thoracic extensor, thoracic flexor), dimensionless.
  std::array<DesignValue, 4> strength{DesignValue::free(1.0, 0.2, 5.0), DesignValue::free(1.0, 0.2, 5.0),
                                      DesignValue::free(1.0, 0.2, 5.0), DesignValue::free(1.0, 0.2, 5.0)};
  double angle_sd = 0.0175;    ///< [rad] residual unit of the tracking term (1°), > 0
  double effort_weight = 1.0;  ///< [1/s] weight of ∫Σa² dt against the tracking term, >= 0
  /// [s] start of the pause and of the lift (since the first frame); NaN = detect.
  std::array<double, 2> phases{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  double plateau = 0.05;  ///< [rad] pause detection: lower-trunk angle within this of its maximum, > 0
  /// Empty if valid, else a one-line message naming the option.
  std::string validate() const;
};

struct LiftingTrackingTask {
  Problem problem;       ///< tracking + effort
  Problem data_problem;  ///< the same without the effort term (for the uncertainty)
  InitialGuess
      guess;  ///< measured angles, finite-difference velocities, activations reproducing the measured acceleration
  Exoskeleton exo;
  std::array<double, 3> durations{};  ///< [s] bend, pause, lift
  std::array<int, 2> dofs{};          ///< state indices of lumbar_flexion, thoracic_flexion
  int tracking_residuals = 0;         ///< number of angle residuals (nodes × 2)
  /// Per parameter: the size of change that matters (strength 1, stiffness a
  /// quarter of its bound range, angles 0.5 rad); a standard error above it
  /// means "not determined".
  std::vector<double> relevance;
  /// Measured angles at the nodes, per stage (node rows of 2) [rad].
  std::vector<std::vector<std::array<double, 2>>> measured_at_nodes;
};

/// Builds the tracking problem. Throws InputError for bad options or a motion
/// whose phases cannot be located (use `phases`), ModelError as lifting_task.
LiftingTrackingTask lifting_tracking_task(const SagittalLifter& body, const MeasuredLift& motion,
                                          const LiftingTrackingOptions& options);

struct TrackingSummary {
  Solution solution;
  ParameterUncertainty uncertainty;  ///< empty unless IPOPT reported success
  std::array<double, 2> rms{};       ///< [rad] RMS of q − q_meas over the nodes (lumbar, thoracic)
};

/// Solves the task (SolverOptions as given; Gauss–Newton recommended) and, if
/// IPOPT reported success, computes the parameters' standard errors.
TrackingSummary fit_lifting_tracking(const LiftingTrackingTask& task, const SolverOptions& options);

/// RMS of q − q_meas over the nodes of a solution [rad] (lumbar, thoracic).
std::array<double, 2> tracking_rms(const LiftingTrackingTask& task, const Solution& solution);

}  // namespace bodytwin::predict
