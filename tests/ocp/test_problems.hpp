#pragma once
// Small problems shared by the ocp tests.
#include "ocp/solver.hpp"

namespace bodytwin::ocp::testing {

/// ẍ = u: states (position, velocity), control acceleration, one stage "move".
inline Problem double_integrator(int intervals, double duration) {
  Problem pb;
  pb.state_names = {"position", "velocity"};
  pb.control_names = {"acceleration"};
  Stage st;
  st.name = "move";
  st.dynamics = NodeFunction(2, [](const auto&, const auto* x, const auto* u, const auto*, auto* xd) {
    xd[0] = x[1];
    xd[1] = u[0];
  });
  st.intervals = intervals;
  st.duration = duration;
  pb.stages.push_back(st);
  return pb;
}

/// Lagrange integrand weight·u².
inline NodeFunction energy(double weight) {
  return NodeFunction(1, [weight](const auto&, const auto*, const auto* u, const auto*, auto* o) {
    o[0] = weight * u[0] * u[0];
  });
}

inline SolverOptions quiet() {
  SolverOptions o;
  o.progress = false;
  return o;
}

}  // namespace bodytwin::ocp::testing
