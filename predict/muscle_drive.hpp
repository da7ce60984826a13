#pragma once
/// \file
/// Torque muscles driving the DoFs of a reduced model, shared by the sagittal
/// tasks (predict/lifting.hpp, predict/walking.hpp): which muscle acts on which DoF,
/// with what gain and strength scale, and the one loop that sums their
/// generalized forces, so a drive's strength counts the same in every task.

#include <cmath>
#include <vector>

#include "devices/exoskeleton.hpp"
#include "model/muscle_set.hpp"
#include "model/scalar.hpp"
#include "model/spatial.hpp"
#include "predict/names.hpp"

namespace bodytwin::predict {

/// One muscle driving one reduced DoF with a gain (2 = both body sides).
struct MuscleDrive {
  int muscle = -1;  ///< index into the MuscleSet
  int dof = -1;     ///< reduced-model DoF
  double gain = 1;
  /// Strength scale multiplying the muscle's torque (its τiso: passive torques
  /// are off in the sagittal tasks, so the torque is τiso·a·tA·tV). Fixed at 1 unless
  /// a caller makes it a global parameter (predict/lifting_tracking.hpp sets
  /// `index` and adds the parameter to the problem).
  DesignValue strength = DesignValue::fixed(1.0);
};

/// Generalized force [N·m] of drive `d` at its DoF's angle q [rad] and rate
/// q̇ [rad/s] with activation a ∈ [0, 1]: strength · gain · τ_muscle(q, q̇, a).
/// `p` = the problem's parameters (may be null when the strength is fixed).
template <typename T>
T drive_torque(const MuscleDrive& d, const MuscleSet& muscles, const T* p, const T& q, const T& qd, const T& a) {
  return d.strength.get(p) * T(d.gain) * muscles.muscles[d.muscle].joint_torque(q, qd, a);
}

/// τ[d.dof] += drive_torque(d, …) for every drive; `activation(m)` gives
/// drive m's activation (a control, or a state under activation dynamics).
template <typename T, typename ActivationOf>
void add_drive_torques(const std::vector<MuscleDrive>& drives, const MuscleSet& muscles, const T* p,
                       ActivationOf&& activation, const VecX<T>& q, const VecX<T>& qd, VecX<T>& tau) {
  for (size_t m = 0; m < drives.size(); ++m) {
    const MuscleDrive& d = drives[m];
    tau[d.dof] += drive_torque<T>(d, muscles, p, q[d.dof], qd[d.dof], activation(m));
  }
}

/// Loads a task's state x = [q; q̇] (n DoFs each) into q and qd and sets tau
/// to the drives' generalized forces with activations u (one per drive, the
/// first controls). False, with nothing evaluated, if a state or one of these
/// controls is not finite (IPOPT trial points can diverge; the muscle curves
/// must not see NaN — the caller reports the evaluation as failed).
template <typename T>
bool load_driven_state(const std::vector<MuscleDrive>& drives, const MuscleSet& muscles, int n, const T* x, const T* u,
                       const T* p, VecX<T>& q, VecX<T>& qd, VecX<T>& tau) {
  for (int i = 0; i < 2 * n; ++i)
    if (!std::isfinite(scalar_value(x[i]))) return false;
  for (size_t m = 0; m < drives.size(); ++m)
    if (!std::isfinite(scalar_value(u[m]))) return false;
  for (int i = 0; i < n; ++i) {
    q[i] = x[i];
    qd[i] = x[n + i];
    tau[i] = T(0);
  }
  add_drive_torques(
      drives, muscles, p, [u](size_t m) { return u[m]; }, q, qd, tau);
  return true;
}

/// `set` with every muscle's passive curve off (λP = 1). The sagittal tasks
/// use it: the set's trunk and arm passive curves are unit placeholders
/// reaching τiso at 1 rad of flexion, which stoop lifting exceeds, and the
/// leg curves are fits of seated/knee-flexed postures (the hip extensors'
/// Anderson 2007 passive curve, fit with the knee flexed, gives −500 N·m at
/// 1.25 rad of hip flexion).
MuscleSet without_passive_torques(MuscleSet set);

}  // namespace bodytwin::predict
