// Speed of the dynamics algorithms on two models: the 39-DoF full-body
// template (`/0`) and the peer benchmark model simple_humanoid.urdf (`/1`,
// data/urdf: Pinocchio's test humanoid, 29 revolute joints on a floating base,
// nv = 35), the model the peer Pinocchio and RBDL figures were timed on.
//
// Every benchmark also reports `allocs`, the heap allocations per call counted
// by the replaced global operator new below: the algorithms work in their
// preallocated Data / ConstraintData / derivative workspaces, so it must be 0.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "model/aba.hpp"
#include "model/aba_derivatives.hpp"
#include "model/constrained_dynamics.hpp"
#include "model/crba.hpp"
#include "model/fullbody_template.hpp"
#include "model/rnea.hpp"
#include "model/urdf.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC cannot see that this operator new and these deletes belong together.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace bodytwin;

Model benchmark_model(int which) {
  if (which == 0) return fullbody_template();
  return load_urdf(std::string(BODYTWIN_DATA_DIR) + "/urdf/simple_humanoid.urdf");
}

struct State {
  Model model;
  Data data;
  Eigen::VectorXd q, qd, qdd, tau;
  explicit State(int which) : model(benchmark_model(which)), data(model) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    const int n = model.nv();
    q.resize(n);
    qd.resize(n);
    qdd.resize(n);
    for (int i = 0; i < n; ++i) {
      q[i] = u(rng);
      qd[i] = u(rng);
      qdd[i] = u(rng);
    }
    tau = rnea(model, data, q, qd, qdd);
  }
};

/// Runs `call` in the timing loop and reports the heap allocations per call.
template <typename F>
void timed(benchmark::State& st, F&& call) {
  call();  // warm-up: workspaces that size themselves on first use
  const long before = g_allocations.load();
  for (auto _ : st) call();
  st.counters["allocs"] = benchmark::Counter(double(g_allocations.load() - before) / double(st.iterations()));
}

void BM_Rnea(benchmark::State& st) {
  State s(int(st.range(0)));
  timed(st, [&] { benchmark::DoNotOptimize(rnea(s.model, s.data, s.q, s.qd, s.qdd).data()); });
}
BENCHMARK(BM_Rnea)->DenseRange(0, 1);

void BM_Crba(benchmark::State& st) {
  State s(int(st.range(0)));
  timed(st, [&] { benchmark::DoNotOptimize(crba(s.model, s.data, s.q).data()); });
}
BENCHMARK(BM_Crba)->DenseRange(0, 1);

void BM_Aba(benchmark::State& st) {
  State s(int(st.range(0)));
  timed(st, [&] { benchmark::DoNotOptimize(aba(s.model, s.data, s.q, s.qd, s.tau).data()); });
}
BENCHMARK(BM_Aba)->DenseRange(0, 1);

/// Standing on both feet: heel and toe contact points of each foot held in
/// x, y, z (12 rows, rank 10: the heel–toe distance is held twice per foot).
void BM_ConstrainedForwardDynamics(benchmark::State& st) {
  State s(int(st.range(0)));
  s.q.head(6).setZero();
  forward_kinematics(s.model, s.data, s.q);
  std::vector<Constraint> set;
  const std::vector<Eigen::Vector3d> xyz = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                            Eigen::Vector3d::UnitZ()};
  for (const char* name : {"LHEEL_CONTACT", "LTOE_CONTACT", "RHEEL_CONTACT", "RTOE_CONTACT"}) {
    const auto& mk = s.model.markers[s.model.marker_index(name)];
    set.push_back(
        point_constraint<double>(name, mk.body, mk.position, point_position(s.data, mk.body, mk.position), xyz));
  }
  ConstraintData cd(s.model, set);
  s.qd.setZero();  // consistent with the redundant rows (G q̇ = 0)
  ConstrainedDynamicsSummary summary;
  timed(st, [&] {
    summary = constrained_forward_dynamics(s.model, s.data, cd, set, s.q, s.qd, s.tau);
    benchmark::DoNotOptimize(s.data.qdd.data());
  });
  if (summary.rows != 12 || summary.rank != 10) st.SkipWithError("unexpected constraint rank");
}
BENCHMARK(BM_ConstrainedForwardDynamics)->Arg(0);  // the template's foot contact markers

/// ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ (three 39 × 39 matrices) by Jet AD through the RNEA.
void BM_AbaJacobianJetAD(benchmark::State& st) {
  State s(int(st.range(0)));
  ForwardDynamicsDerivatives w(s.model);
  timed(st, [&] {
    forward_dynamics_derivatives(s.model, w, s.q, s.qd, s.tau);
    benchmark::DoNotOptimize(w.dqdd_dq.data());
  });
}
BENCHMARK(BM_AbaJacobianJetAD)->DenseRange(0, 1);

/// The same three matrices analytically (rnea_derivatives.hpp, then M^{-1}).
void BM_AbaJacobianAnalytical(benchmark::State& st) {
  State s(int(st.range(0)));
  AbaDerivatives w(s.model);
  timed(st, [&] {
    forward_dynamics_derivatives(s.model, w, s.q, s.qd, s.tau);
    benchmark::DoNotOptimize(w.dqdd_dq.data());
  });
}
BENCHMARK(BM_AbaJacobianAnalytical)->DenseRange(0, 1);

/// Its first part alone: ∂τ/∂q, ∂τ/∂q̇ and M (rnea_derivatives.hpp).
void BM_RneaDerivatives(benchmark::State& st) {
  State s(int(st.range(0)));
  RneaDerivatives w(s.model);
  timed(st, [&] {
    rnea_derivatives(s.model, s.data, w, s.q, s.qd, s.qdd);
    benchmark::DoNotOptimize(w.dtau_dq.data());
  });
}
BENCHMARK(BM_RneaDerivatives)->DenseRange(0, 1);

}  // namespace
