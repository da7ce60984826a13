#pragma once
/// \file
/// Internal: a Gaussian prior on selected entries of a torque-muscle parameter
/// block, r_i = w_i·(p_i − mean_i) (w_i = 0: no prior on entry i), for the
/// Ceres problems of identify/.

#include <ceres/ceres.h>

#include "model/torque_muscle.hpp"

namespace bodytwin::identify::detail {

class PriorCost : public ceres::SizedCostFunction<TorqueMuscle::kNumParams, TorqueMuscle::kNumParams> {
 public:
  static constexpr int kN = TorqueMuscle::kNumParams;
  PriorCost(const TorqueMuscle::Params& mean, const std::array<double, kN>& w) : mean_(mean), w_(w) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    for (int i = 0; i < kN; ++i) r[i] = w_[i] * (x[0][i] - mean_[i]);
    if (J && J[0]) {
      for (int i = 0; i < kN * kN; ++i) J[0][i] = 0;
      for (int i = 0; i < kN; ++i) J[0][i * kN + i] = w_[i];
    }
    return true;
  }

 private:
  TorqueMuscle::Params mean_;
  std::array<double, kN> w_;
};

}  // namespace bodytwin::identify::detail
