// Evaluating the 66 torque muscles of the full-body set with their
// derivatives (∂τ/∂q, ∂τ/∂q̇, ∂τ/∂a), as the optimal-control code does at
// every shooting node. Goal: <= 5 µs per evaluation of the set.
#include <benchmark/benchmark.h>

#include "model/activation_dynamics.hpp"
#include "model/fullbody_template.hpp"
#include "model/muscle_set.hpp"

namespace {

struct Fixture {
  bodytwin::Model model = bodytwin::fullbody_template();
  bodytwin::MuscleSet set = bodytwin::fullbody_muscle_set();
  std::vector<int> dofs = bodytwin::muscle_dofs(set, model.dof_name);
  bodytwin::VecX<double> q, qd, a;
  Fixture() {
    q = bodytwin::VecX<double>::LinSpaced(model.nv(), -0.6, 1.2);
    qd = bodytwin::VecX<double>::LinSpaced(model.nv(), -3.0, 4.0);
    a = bodytwin::VecX<double>::LinSpaced(set.size(), 0.05, 0.95);
  }
};

void BM_AllMusclesWithDerivatives(benchmark::State& state) {
  Fixture f;
  bodytwin::MuscleSetEval out;
  for (auto _ : state) {
    bodytwin::evaluate_muscle_set(f.set, f.dofs, f.q, f.qd, f.a, out);
    benchmark::DoNotOptimize(out.tau.data());
    f.q[7] += 1e-9;  // a new state every time
  }
}
BENCHMARK(BM_AllMusclesWithDerivatives);

void BM_AllMusclesTorqueOnly(benchmark::State& state) {
  Fixture f;
  bodytwin::VecX<double> tau = bodytwin::VecX<double>::Zero(f.model.nv());
  for (auto _ : state) {
    tau.setZero();
    bodytwin::add_muscle_torques(f.set, f.dofs, f.q, f.qd, f.a, tau);
    benchmark::DoNotOptimize(tau.data());
    f.q[7] += 1e-9;
  }
}
BENCHMARK(BM_AllMusclesTorqueOnly);

void BM_ActivationRates66(benchmark::State& state) {
  const bodytwin::ActivationDynamicsOptions o;
  bodytwin::VecX<double> e = bodytwin::VecX<double>::LinSpaced(66, 0.0, 1.0), a = e.reverse(), adot(66);
  for (auto _ : state) {
    for (int m = 0; m < 66; ++m) adot[m] = bodytwin::activation_rate_smooth(e[m], a[m], o);
    benchmark::DoNotOptimize(adot.data());
  }
}
BENCHMARK(BM_ActivationRates66);

}  // namespace
