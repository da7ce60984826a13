#include "identify/inverse_dynamics_plots.hpp"

#include <cmath>
#include <limits>

#include "core/svg_plot.hpp"

namespace bodytwin::identify {

std::string inverse_dynamics_svg(const InverseDynamicsFitSummary& fit, const std::vector<MotionTrial>& trials, int dof,
                                 double a_max) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::array<TorqueMuscle, 2> m = {TorqueMuscle(fit.muscles[0]), TorqueMuscle(fit.muscles[1])};
  std::vector<double> t, required, passive, activation;
  std::array<std::vector<double>, 2> capacity;
  std::vector<double> starts;
  double offset = 0;
  for (const MotionTrial& trial : trials) {
    if (trial.time.size() == 0) continue;
    const double t0 = trial.time[0];
    starts.push_back(offset);
    for (Eigen::Index k = 0; k < trial.time.size(); ++k) {
      const double q = trial.q(k, dof), qd = trial.qdot(k, dof);
      const double rest = m[0].joint_torque(q, qd, 0.0) + m[1].joint_torque(q, qd, 0.0);
      t.push_back(offset + trial.time[k] - t0);
      required.push_back(trial.tau(k, dof));
      passive.push_back(rest);
      for (int i = 0; i < 2; ++i)
        capacity[i].push_back(m[i].joint_torque(q, qd, a_max) + m[1 - i].joint_torque(q, qd, 0.0));
      activation.push_back(required_activation(m, q, qd, trial.tau(k, dof)));
    }
    offset = t.back() + 0.5;  // a visible gap between trials
    for (auto* v : {&t, &required, &passive, &activation, &capacity[0], &capacity[1]}) v->push_back(nan);
  }
  SvgPlot torque("Required vs producible torque", "time [s] (trials in sequence)", "joint torque [N m]");
  torque.add_line(t, required, "required (inverse dynamics)", "#000000");
  torque.add_line(t, capacity[0], fit.muscles[0].name + " at a_max", "#1f77b4", true);
  torque.add_line(t, capacity[1], fit.muscles[1].name + " at a_max", "#d62728", true);
  torque.add_line(t, passive, "passive (a = 0)", "#2ca02c");
  SvgPlot act("Required agonist activation", "time [s] (trials in sequence)", "activation [-]");
  act.add_line(t, activation, "required", "#000000");
  act.add_line({0.0, offset}, {a_max, a_max}, "a_max", "#d62728", true);
  act.y_range(std::min(0.0, fit.min_activation) - 0.05, std::max(a_max, fit.max_activation) + 0.05);
  for (std::size_t i = 1; i < starts.size(); ++i) {
    torque.add_vertical(starts[i] - 0.25, "trial " + std::to_string(i + 1));
    act.add_vertical(starts[i] - 0.25, "trial " + std::to_string(i + 1));
  }
  return svg_figure("Inverse-dynamics fit: " + fit.muscles[0].name + " / " + fit.muscles[1].name, {torque, act}, 1);
}

}  // namespace bodytwin::identify
