#include "ocp/design_value.hpp"

#include <algorithm>
#include <cmath>

namespace bodytwin::ocp {

bool add_design_parameter(Problem& problem, const std::string& name, DesignValue& v) {
  if (!v.optimise) {
    v.index = -1;
    return false;
  }
  const auto& names = problem.parameter_names;
  if (const auto it = std::find(names.begin(), names.end(), name); it != names.end()) {
    v.index = static_cast<int>(it - names.begin());
    return false;
  }
  if (problem.p_lower.size() != names.size()) {
    problem.p_lower.resize(names.size(), -kInf);
    problem.p_upper.resize(names.size(), kInf);
  }
  problem.parameter_scale.resize(names.size(), 1.0);
  const double range = v.upper - v.lower;
  problem.parameter_scale.push_back(std::isfinite(range) && range > 0 ? range / 4 : std::max(1.0, std::abs(v.value)));
  v.index = problem.np();
  problem.parameter_names.push_back(name);
  problem.p_lower.push_back(v.lower);
  problem.p_upper.push_back(v.upper);
  return true;
}

}  // namespace bodytwin::ocp
