#pragma once
// Random states of a model for the dynamics tests.
#include <random>

#include "model/model.hpp"

namespace bodytwin::test {

/// q inside the joint limits (root translations within ±1 m, unlimited angles
/// within ±1 rad so the root stays away from its list = ±90° singularity).
inline Eigen::VectorXd random_q(const Model& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.nv());
  for (int i = 0; i < m.nv(); ++i) {
    double lo = std::max(m.q_min[i], -1.0), hi = std::min(m.q_max[i], 1.0);
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

inline Eigen::VectorXd random_vector(int n, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> nd(0.0, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = nd(rng);
  return v;
}

inline double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

}  // namespace bodytwin::test
