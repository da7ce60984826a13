#include "ocp/model_dynamics.hpp"

#include "core/error.hpp"
#include "model/aba_derivatives.hpp"

namespace bodytwin::ocp {

struct ModelDynamics::JacobianWork {
  explicit JacobianWork(const Model& m) : model(m), aba(model), q(m.nv()), qd(m.nv()), tau(m.nv()) {}
  Model model;
  AbaDerivatives aba;
  Eigen::VectorXd q, qd, tau;
};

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
  jac_work_ = std::make_shared<JacobianWork>(model);
}

NodeFunction ModelDynamics::function() const {
  NodeFunction f(nx(), *this, SecondOrder{});
  f.with_jacobian(jacobian());
  return f;
}

NodeJacobian ModelDynamics::jacobian() const {
  return [w = jac_work_, nv = nv_, actuated = actuated_](double, const double* x, const double* u, const double*,
                                                         int np, double* xdot, double* J) {
    const int nu = static_cast<int>(actuated.size()), nin = 2 * nv + nu + np + 1;
    for (int i = 0; i < nv; ++i) w->q[i] = x[i], w->qd[i] = x[nv + i], w->tau[i] = 0.0;
    for (int j = 0; j < nu; ++j) w->tau[actuated[j]] = u[j];
    forward_dynamics_derivatives(w->model, w->aba, w->q, w->qd, w->tau);
    std::fill(J, J + static_cast<size_t>(2 * nv) * nin, 0.0);
    for (int i = 0; i < nv; ++i) {
      xdot[i] = x[nv + i];
      xdot[nv + i] = w->aba.qdd[i];
      J[static_cast<size_t>(i) * nin + nv + i] = 1.0;  // d q/dt = q̇
      double* row = J + static_cast<size_t>(nv + i) * nin;
      for (int k = 0; k < nv; ++k) row[k] = w->aba.dqdd_dq(i, k), row[nv + k] = w->aba.dqdd_dqd(i, k);
      for (int j = 0; j < nu; ++j) row[2 * nv + j] = w->aba.dqdd_dtau(i, actuated[j]);
    }
  };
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
