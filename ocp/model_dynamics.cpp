#include "ocp/model_dynamics.hpp"

#include "core/error.hpp"

namespace bodytwin::ocp {

ModelDynamics::ModelDynamics(const Model& model, std::vector<int> actuated)
    : nv_(model.nv()), actuated_(std::move(actuated)), dof_names_(model.dof_name) {
  if (nv_ < 1) throw InputError("ocp model dynamics: the model has no degrees of freedom");
  if (actuated_.empty())
    for (int i = 0; i < nv_; ++i) actuated_.push_back(i);
  for (int i : actuated_)
    if (i < 0 || i >= nv_)
      throw InputError("ocp model dynamics: actuated DoF index " + std::to_string(i) + " is not in 0.." +
                       std::to_string(nv_ - 1));
  work_ = std::make_shared<PerScalar<Work>>(PerScalar<Work>{Work<double>(model), Work<Jet>(model.cast<Jet>())});
  work2_ = std::make_shared<Lazy2>(Lazy2{model, nullptr});
}

std::vector<std::string> ModelDynamics::state_names() const {
  std::vector<std::string> names = dof_names_;
  for (const auto& n : dof_names_) names.push_back(n + "_dot");
  return names;
}

std::vector<std::string> ModelDynamics::control_names() const {
  std::vector<std::string> names;
  for (int i : actuated_) names.push_back(dof_names_[i] + "_torque");
  return names;
}

}  // namespace bodytwin::ocp
