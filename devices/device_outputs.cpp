#include "devices/device_outputs.hpp"

#include <algorithm>
#include <cmath>

namespace bodytwin::devices {

std::vector<std::string> device_output_names(const Exoskeleton& exo) {
  std::vector<std::string> out;
  for (const auto& sp : exo.springs) out.push_back(sp.name + "_torque_Nm");
  for (const auto& a : exo.actuators) {
    out.push_back(a.name + "_torque_Nm");
    out.push_back(a.name + "_power_W");
  }
  return out;
}

void device_outputs(const Exoskeleton& all, const Exoskeleton& engaged, const double* p, const double* u,
                    const VecX<double>& q, const VecX<double>& qd, double* out) {
  for (const auto& sp : all.springs) {
    const bool on = std::any_of(engaged.springs.begin(), engaged.springs.end(),
                                [&](const ExoSpring& e) { return e.name == sp.name; });
    *out++ = on ? spring_torque(sp, p, span_sum<double>(sp.dofs, q), span_sum<double>(sp.dofs, qd)) : 0.0;
  }
  for (const auto& a : all.actuators) {
    const double tau = u[a.control];
    *out++ = tau;
    *out++ = tau * span_sum<double>(a.dofs, qd);
  }
}

std::vector<std::pair<std::string, double>> device_peaks(const Exoskeleton& exo,
                                                         const std::vector<std::string>& output_names,
                                                         const ocp::Solution& solution) {
  std::vector<std::pair<std::string, double>> peaks;
  for (const auto& name : device_output_names(exo)) {
    const auto it = std::find(output_names.begin(), output_names.end(), name);
    if (it == output_names.end()) continue;
    const size_t col = static_cast<size_t>(it - output_names.begin());
    double peak = 0;
    for (const auto& st : solution.stages)
      for (const auto& o : st.outputs)
        if (col < o.size()) peak = std::max(peak, std::abs(o[col]));
    peaks.emplace_back(name, peak);
  }
  return peaks;
}

}  // namespace bodytwin::devices
