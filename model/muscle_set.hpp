#pragma once
/// \file
/// A set of torque muscles for a model, its JSON file and the muscles'
/// contribution to the generalized forces.
///
/// The full-body set (fullbody_muscle_set) gives each of the 33 rotational
/// DoFs of the 39-DoF template (fullbody_template.hpp) an agonist/antagonist
/// pair: 66 muscles named `<dof>.<role>`, the role saying which way it turns
/// the DoF. The muscle with torque_sign −1 drives the DoF negative, the one
/// with +1 positive. Roles (template sign conventions):
///   *_flexion (lumbar, thoracic, neck, shoulder, elbow, wrist, hip, knee,
///   ankle = dorsiflexion): extensor (−), flexor (+);
///   *_bending (+ = bend right): left (−), right (+);
///   lumbar/thoracic/neck_rotation (+ = turn left): right (−), left (+);
///   shoulder/hip_adduction: abductor (−), adductor (+);
///   shoulder/hip_rotation (+ = internal): external (−), internal (+);
///   pronation: supinator (−), pronator (+); ankle_inversion: evertor (−), invertor (+).
/// Every template flexion DoF is flexion-positive with 0 at the anatomical
/// position, as Anderson's angles are (knee 0 = straight, ankle positive =
/// dorsiflexion), so all muscles use sθ = +1 and q0 = 0.
/// Sources: hip/knee/ankle flexion from `leg_set` (Anderson 2007 young males
/// scaled to the subject, or Gymnast); lumbar flexion from the Gymnast set;
/// thoracic, neck, shoulder, elbow and wrist flexion from lifting2017; all
/// other DoFs unit extensor/flexor curves (τiso = unit_tau_iso,
/// ωmax = unit_omega_max). Each muscle's `source` says which.
///
/// JSON file ("bodytwin-muscles", version 1; stored next to the URDF as
/// `<name>.muscles.json`, see muscle_set_path_for_urdf): SI units, suffixes
/// in the keys (`tau_iso_Nm`, `omega_max_rad_s`, angles `_rad`):
/// { "format": "bodytwin-muscles", "version": 1,
///   "subject": {"mass_kg", "height_m"},
///   "activation": {"tca_s", "tcd_s", "smooth_width"},
///   "muscles": [ { "name", "dof", "source", "tau_iso_Nm", "omega_max_rad_s",
///       "angle_offset_rad", "angle_sign", "torque_sign",
///       "active": {"type": "anderson", "c2_per_rad", "theta_peak_rad"} or
///                 {"type": "gaussian", "sigma_rad", "theta_peak_rad"},
///       "active_angle_scale",
///       "velocity": {"tv_eccentric", "tv_half"},
///       "passive": {"type": "none"} or
///                  {"type": "anderson", "b_Nm", "k_per_rad", "tau_ref_Nm"} or
///                  {"type": "angles", "theta_zero_rad", "theta_one_rad"},
///       "passive_angle_shift_rad", "damping",
///       "blend": {"active", "velocity", "passive"} } ] }

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/activation_dynamics.hpp"
#include "model/spatial.hpp"
#include "model/torque_muscle.hpp"

namespace bodytwin {

struct MuscleSet {
  std::vector<TorqueMuscle> muscles;
  ActivationDynamicsOptions activation;
  double subject_mass = 0;    ///< [kg] the set was made for (0 = unknown)
  double subject_height = 0;  ///< [m]

  int size() const { return static_cast<int>(muscles.size()); }
  /// Index of the muscle called `name`, −1 if absent.
  int index(const std::string& name) const;
  /// Throws ModelError if names repeat or a muscle has no DoF.
  void validate() const;
};

struct FullBodyMuscleOptions {
  double mass_kg = 75.0;   ///< subject mass [kg] (scales anderson2007)
  double height_m = 1.75;  ///< subject height [m]
  /// Data set of the hip, knee and ankle flexion pairs: "anderson2007" or "gymnast".
  std::string leg_set = "anderson2007";
  double unit_tau_iso = 1.0;    ///< τiso of the unit muscles [N·m]
  double unit_omega_max = 1.0;  ///< ωmax of the unit muscles [rad/s]
  ActivationDynamicsOptions activation;
  std::string validate() const;
};

/// The 66-muscle set for the 39-DoF template (see the file comment).
/// Throws InputError for invalid options.
MuscleSet fullbody_muscle_set(const FullBodyMuscleOptions& options = {});

nlohmann::json muscle_set_to_json(const MuscleSet& set);
/// Parses the JSON above; `where` names the file in errors (ParseError).
MuscleSet muscle_set_from_json(const nlohmann::json& j, const std::string& where);
/// Writes the set atomically; refuses to overwrite any of `inputs`.
void save_muscle_set(const MuscleSet& set, const std::string& path, const std::vector<std::string>& inputs = {});
MuscleSet load_muscle_set(const std::string& path);
/// "dir/model.urdf" → "dir/model.muscles.json".
std::string muscle_set_path_for_urdf(const std::string& urdf_path);

/// DoF index (into `dof_names`, i.e. model.dof_name) of every muscle; throws
/// ModelError naming a muscle whose DoF the model lacks.
std::vector<int> muscle_dofs(const MuscleSet& set, const std::vector<std::string>& dof_names);

/// Adds every muscle's joint torque to `tau` (size nv, by DoF index from
/// muscle_dofs): τ[dof_m] += τ_m(q[dof_m], q̇[dof_m], a[m]). q, q̇ have size
/// nv, `activation` size set.size(). T = double or ceres::Jet. Throws
/// InputError on size mismatch.
template <typename T>
void add_muscle_torques(const MuscleSet& set, const std::vector<int>& dofs, const VecX<T>& q, const VecX<T>& qdot,
                        const VecX<T>& activation, VecX<T>& tau);

/// Torques and analytic derivatives of a whole set, for the double case.
struct MuscleSetEval {
  VecX<double> tau;         ///< Σ muscle torques per DoF [N·m], size nv
  VecX<double> dtau_dq;     ///< ∂τ_i/∂q_i (the Jacobian is diagonal) [N·m/rad], size nv
  VecX<double> dtau_dqdot;  ///< ∂τ_i/∂q̇_i [N·m·s/rad], size nv
  VecX<double> dtau_da;     ///< ∂τ_dof(m)/∂a_m [N·m], size set.size()
};
/// Fills `out` (resized to nv and set.size() as needed; no allocation once sized).
void evaluate_muscle_set(const MuscleSet& set, const std::vector<int>& dofs, const VecX<double>& q,
                         const VecX<double>& qdot, const VecX<double>& activation, MuscleSetEval& out);

// ----------------------------------------------------------------------------
void check_muscle_sizes(const MuscleSet& set, const std::vector<int>& dofs, long nq, long nqd, long na, long ntau);

template <typename T>
void add_muscle_torques(const MuscleSet& set, const std::vector<int>& dofs, const VecX<T>& q, const VecX<T>& qdot,
                        const VecX<T>& activation, VecX<T>& tau) {
  check_muscle_sizes(set, dofs, q.size(), qdot.size(), activation.size(), tau.size());
  for (int m = 0; m < set.size(); ++m) {
    const int i = dofs[m];
    tau[i] += set.muscles[m].joint_torque(q[i], qdot[i], activation[m]);
  }
}

}  // namespace bodytwin
