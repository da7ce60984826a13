#pragma once
/// \file
/// Inverse dynamics of a measured motion: the generalized forces that make
/// the model follow the motion (from inverse kinematics) under gravity and
/// the measured ground reactions, τ = RNEA(q, q̇, q̈, f_ext) (RBDA §5.3),
/// with each force plate's wrench applied to the foot it touches.
///
/// - The motion is filtered (zero-lag Butterworth, Winter 2009 §3.4.4) and
///   differentiated by central differences (one-sided at the ends).
/// - The plates are filtered at the same cut-off: filtering the kinematics
///   but not the forces puts spurious peaks into the joint moments at heel
///   strike (Kristianslund, Krosshaug & van den Bogert 2012, J Biomech
///   45:666).
/// - A plate sample is a contact when its force on the subject exceeds
///   `contact_force` along the plate's upward normal (ForcePlate::normal); it
///   goes to the model body whose contact markers (`*HEEL_CONTACT`,
///   `*TOE_CONTACT`, else the body origin) are nearest to its centre of
///   pressure, if within `max_cop_distance`; otherwise it is left out and
///   counted.
/// - What the root's six DoFs need beyond the measured loads is the residual
///   force and moment (OpenSim's pelvis residuals): ideally zero, large when
///   the model's mass, the markers or the plates disagree.
/// - Carried objects (calib/carried_load.hpp: a box from its trajectory) are
///   external loads on the bodies that hold them, m (g − a) through the
///   object's centre, shared equally.
/// Units: SI in and out (rad, m, N, N·m, s).

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "calib/carried_load.hpp"
#include "calib/recording.hpp"
#include "model/model.hpp"

namespace bodytwin::calib {

struct IdOptions {
  double filter_hz = 6.0;  ///< cut-off of motion and plates [Hz]; 0 = no filtering
  int filter_order = 4;
  double contact_force = 20.0;     ///< [N] force along the plate's normal above which it is in contact
  double max_cop_distance = 0.25;  ///< [m] COP to the nearest contact point of the body it is applied to
  std::string validate() const;
};

/// Which body a plate was applied to, and for how many motion samples.
struct PlateContact {
  int plate = 0;       ///< 1-based, as in the C3D
  std::string body;    ///< "" if never applied
  int samples = 0;     ///< samples applied to `body`
  int unassigned = 0;  ///< loaded samples with no body near the centre of pressure
};

/// A carried object as applied.
struct LoadReport {
  std::string name;
  std::vector<std::string> bodies;
  int samples = 0;              ///< motion samples it was carried
  double from = NAN, to = NAN;  ///< [s] first and last carried sample
  double peak_force = 0;        ///< [N] largest |F| on the bodies together
};

struct IdSummary {
  std::vector<std::string> dofs;
  std::vector<double> time;         ///< [s]
  Eigen::MatrixXd q, qd, qdd, tau;  ///< samples × nv; SI
  std::vector<PlateContact> contacts;
  std::vector<LoadReport> loads;
  double residual_force_rms = 0;   ///< [N] RMS of |root translational residual| over samples
  double residual_moment_rms = 0;  ///< [N·m] RMS of |root rotational residual|
  /// The same over the samples in which the plates measure every contact
  /// with the ground: each foot (each body with contact points) is on a plate
  /// applied to it or has all its contact points more than 2 cm above the
  /// plates' surface, and one is on a plate. Elsewhere a foot on the floor
  /// beside the plates is missing from the loads and the residual is its
  /// reaction.
  double supported_force_rms = 0, supported_moment_rms = 0;
  int supported_samples = 0;
  /// [kg] The mass the plates imply over those samples: the vertical external
  /// force against g plus the model's centre-of-mass acceleration, least
  /// squares (F = m (g + a)); NaN without such samples. A warning says so
  /// when it differs from the model's mass by more than 5 %, a wrong mass
  /// being the commonest cause of a large residual.
  double plate_mass = NAN;
  int plate_mass_samples = 0;
  double body_weight = 0;  ///< [N] model mass × g, to read the residual against
  double model_mass = 0;   ///< [kg] the model's total mass
  std::vector<std::string> warnings;
};

/// `time` [s] and `q` (rows = samples, uniformly spaced, finite; columns =
/// model DoFs) from inverse kinematics; `forces` the recording with the
/// force plates (may have none: then only gravity and inertia); `loads`
/// the carried objects. Throws InputError for fewer than 5 samples,
/// non-uniform or non-increasing time, NaN, a q whose columns are not the
/// model's, or a load held by a body the model does not have.
IdSummary inverse_dynamics(const Model& model, const std::vector<double>& time, const Eigen::MatrixXd& q,
                           const Recording& forces, const IdOptions& options = {},
                           const std::vector<CarriedLoad>& loads = {});

}  // namespace bodytwin::calib
