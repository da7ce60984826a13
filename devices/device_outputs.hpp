#pragma once
/// \file
/// The per-node outputs every task reports for its exoskeleton, named after
/// the device's own parts, so that a new device needs no task code:
///   "<spring>_torque_Nm"      the spring's torque on each spanned DoF [N·m]
///                             (0 while its clutch is disengaged)
///   "<actuator>_torque_Nm"    the motor's torque [N·m]
///   "<actuator>_power_W"      its mechanical power τ·θ̇ [W]

#include <string>
#include <utility>
#include <vector>

#include "devices/exoskeleton.hpp"
#include "ocp/solver.hpp"

namespace bodytwin::devices {

/// The columns above for the parts of `exo`, springs then actuators.
std::vector<std::string> device_output_names(const Exoskeleton& exo);

/// Fills the columns of device_output_names(all) into `out` at the state
/// (q, q̇ of the task's model), parameters `p` and controls `u`; `engaged`
/// is `all` as it acts now (Exoskeleton::engaged).
void device_outputs(const Exoskeleton& all, const Exoskeleton& engaged, const double* p, const double* u,
                    const VecX<double>& q, const VecX<double>& qd, double* out);

/// The largest |value| of each of `exo`'s device outputs over every node of
/// a solution whose output columns are `output_names`: {column, peak}.
std::vector<std::pair<std::string, double>> device_peaks(const Exoskeleton& exo,
                                                         const std::vector<std::string>& output_names,
                                                         const ocp::Solution& solution);

}  // namespace bodytwin::devices
