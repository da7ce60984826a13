#pragma once
/// \file
/// Torque muscles driving the DoFs of a reduced model, shared by the sagittal
/// tasks (predict/lifting.hpp, predict/walking.hpp): which muscle acts on which DoF,
/// with what gain and strength scale, and the one loop that sums their
/// generalized forces, so a drive's strength counts the same in every task.

#include <vector>

#include "devices/exoskeleton.hpp"
#include "model/muscle_set.hpp"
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

/// `set` with every muscle's passive curve off (λP = 1). The sagittal tasks
/// use it: the set's trunk and arm passive curves are unit placeholders
/// reaching τiso at 1 rad of flexion, which stoop lifting exceeds, and the
/// leg curves are fits of seated/knee-flexed postures (the hip extensors'
/// Anderson 2007 passive curve, fit with the knee flexed, gives −500 N·m at
/// 1.25 rad of hip flexion).
MuscleSet without_passive_torques(MuscleSet set);

}  // namespace bodytwin::predict
