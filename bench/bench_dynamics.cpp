// Speed of the dynamics algorithms on the 39-DoF full-body template.
#include <benchmark/benchmark.h>

#include <random>

#include "model/aba.hpp"
#include "model/crba.hpp"
#include "model/fullbody_template.hpp"
#include "model/rnea.hpp"

namespace {

using namespace bodytwin;

struct State {
  Model model = fullbody_template();
  Data data{model};
  Eigen::VectorXd q, qd, qdd, tau;
  State() {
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

void BM_Rnea(benchmark::State& st) {
  State s;
  for (auto _ : st) benchmark::DoNotOptimize(rnea(s.model, s.data, s.q, s.qd, s.qdd).data());
}
BENCHMARK(BM_Rnea);

void BM_Crba(benchmark::State& st) {
  State s;
  for (auto _ : st) benchmark::DoNotOptimize(crba(s.model, s.data, s.q).data());
}
BENCHMARK(BM_Crba);

void BM_Aba(benchmark::State& st) {
  State s;
  for (auto _ : st) benchmark::DoNotOptimize(aba(s.model, s.data, s.q, s.qd, s.tau).data());
}
BENCHMARK(BM_Aba);

}  // namespace
