#pragma once
/// \file
/// The ODE of a rigid-body model for optimal control: states x = [q; q̇]
/// (2·nv: joint coordinates [rad | m] then velocities [rad/s | m/s]),
/// controls u = torques [N·m | N] of the actuated DoFs, and
///
///     ẋ = [ q̇ ; ABA(q, q̇, τ) ],   τ_i = u_j for actuated DoF i = actuated[j], else 0
///
/// with the articulated-body algorithm of model/aba.hpp (forward dynamics,
/// gravity from model.gravity). It keeps one Model/Data copy per scalar type
/// (double and ocp::Jet) so the solver differentiates the dynamics exactly,
/// and gives its function the analytic Jacobian of the ABA
/// (model/aba_derivatives.hpp: ∂q̈/∂q = −M⁻¹ ∂ID/∂q, ∂q̈/∂q̇ = −M⁻¹ ∂ID/∂q̇,
/// ∂q̈/∂τ = M⁻¹; Carpentier & Mansard 2018), which the fixed-step integrators
/// use for the sensitivities instead of Jet passes.
///
///     ocp::ModelDynamics body(model);            // every DoF actuated
///     stage.dynamics = body.function();
///     problem.state_names = body.state_names();  // "<dof>" then "<dof>_dot"
///     problem.control_names = body.control_names();  // "<dof>_torque"
///
/// A problem needing more (muscles, exoskeleton springs with parameters p,
/// contact forces) writes its own functor the same way: one workspace per
/// scalar (PerScalar) and the templated algorithms of model/.

#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "model/aba.hpp"
#include "model/data.hpp"
#include "model/model.hpp"
#include "ocp/function.hpp"

namespace bodytwin::ocp {

class ModelDynamics {
 public:
  /// `actuated`: indices of the DoFs driven by the controls, in control order;
  /// empty = all DoFs in model order. Throws InputError for a bad index.
  explicit ModelDynamics(const Model& model, std::vector<int> actuated = {});

  int nx() const { return 2 * nv_; }
  int nu() const { return static_cast<int>(actuated_.size()); }
  const std::vector<int>& actuated() const { return actuated_; }
  std::vector<std::string> state_names() const;
  std::vector<std::string> control_names() const;
  /// Second order (usable with HessianApproximation::Exact), with the
  /// analytic Jacobian attached (NodeFunction::with_jacobian).
  NodeFunction function() const;
  /// The analytic Jacobian alone: out = ẋ, J = [∂ẋ/∂x | ∂ẋ/∂u | ∂ẋ/∂p | ∂ẋ/∂t]
  /// (2nv × (2nv + nu + np + 1), row-major; p and t do not enter: 0).
  NodeJacobian jacobian() const;

  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T*, T* xdot) const {
    Work<T>* wp;
    if constexpr (std::is_same_v<T, Jet2>) {
      if (!work2_->model) work2_->model = std::make_unique<Work<Jet2>>(work2_->source.cast<Jet2>());
      wp = work2_->model.get();
    } else {
      wp = &work_->template get<T>();
    }
    Work<T>& w = *wp;
    for (int i = 0; i < nv_; ++i) {
      w.q[i] = x[i];
      w.qd[i] = x[nv_ + i];
      w.tau[i] = T(0);
    }
    for (size_t j = 0; j < actuated_.size(); ++j) w.tau[actuated_[j]] = u[j];
    const VecX<T>& qdd = aba(w.model, w.data, w.q, w.qd, w.tau);
    for (int i = 0; i < nv_; ++i) {
      xdot[i] = x[nv_ + i];
      xdot[nv_ + i] = qdd[i];
    }
  }

 private:
  template <typename T>
  struct Work {
    explicit Work(const ModelTpl<T>& m) : model(m), data(model), q(m.nv()), qd(m.nv()), tau(m.nv()) {}
    ModelTpl<T> model;
    DataTpl<T> data;
    VecX<T> q, qd, tau;
  };
  int nv_;
  std::vector<int> actuated_;
  std::vector<std::string> dof_names_;
  /// Shared by the copies NodeFunction makes; mutable scratch space only.
  std::shared_ptr<PerScalar<Work>> work_;
  /// The Jet2 workspace, made on first use (only exact Hessians need it).
  struct Lazy2 {
    Model source;
    std::unique_ptr<Work<Jet2>> model;
  };
  std::shared_ptr<Lazy2> work2_;
  struct JacobianWork;
  std::shared_ptr<JacobianWork> jac_work_;
};

}  // namespace bodytwin::ocp
