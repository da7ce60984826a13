#pragma once
// Small problems shared by the ocp tests.
#include "ocp/examples.hpp"
#include "ocp/solver.hpp"

namespace bodytwin::ocp::testing {

/// ẍ = u: states (position, velocity), control acceleration, one stage "move".
inline Problem double_integrator(int intervals, double duration) {
  return examples::double_integrator(intervals, duration);
}

/// Lagrange integrand weight·u².
inline NodeFunction energy(double weight) {
  return NodeFunction(
      1, [weight](const auto&, const auto*, const auto* u, const auto*, auto* o) { o[0] = weight * u[0] * u[0]; });
}

inline SolverOptions quiet() {
  SolverOptions o;
  return o;
}

}  // namespace bodytwin::ocp::testing
