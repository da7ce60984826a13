#include "ocp/examples.hpp"

#include <cmath>

namespace bodytwin::ocp::examples {

Problem cart_pole_swing_up(int intervals, double duration, double distance, double max_force, double max_travel,
                           const CartPole& cp) {
  Problem pb;
  pb.state_names = {"cart_position", "pole_angle", "cart_velocity", "pole_angular_velocity"};
  pb.control_names = {"force"};
  Stage st;
  st.name = "swing_up";
  st.dynamics = NodeFunction(4, cp);
  st.intervals = intervals;
  st.duration = duration;
  st.lagrange = NodeFunction(1, [](const auto&, const auto*, const auto* u, const auto*, auto* out) {
    out[0] = u[0] * u[0];
  });
  st.x_lower = {-max_travel, -kInf, -kInf, -kInf};
  st.x_upper = {max_travel, kInf, kInf, kInf};
  st.u_lower = {-max_force};
  st.u_upper = {max_force};
  pb.stages.push_back(std::move(st));
  pb.fix_state(0, 0, {0, 0, 0, 0});
  pb.fix_state(0, -1, {distance, M_PI, 0, 0});
  // ∫u² is O(100) here; states and forces are O(1..20) and need no scaling.
  pb.objective_scale = 100;
  return pb;
}

}  // namespace bodytwin::ocp::examples
