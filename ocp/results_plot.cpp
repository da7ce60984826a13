#include "ocp/results_plot.hpp"

#include "core/atomic_file.hpp"
#include "core/svg_plot.hpp"

namespace bodytwin::ocp {
namespace {

/// Component `i` of `rows` over all stages; a stage boundary appears twice
/// (before and after the transition), so a jump stays visible.
void add_component(SvgPlot& plot, const Solution& sol, bool states, int i, const std::string& label) {
  std::vector<double> t, y;
  for (const StageResult& r : sol.stages) {
    const auto& rows = states ? r.states : r.controls;
    for (size_t k = 0; k < r.time.size() && k < rows.size(); ++k) {
      t.push_back(r.time[k]);
      y.push_back(rows[k][i]);
    }
  }
  plot.add_line(t, y, label);
}

}  // namespace

std::string results_svg(const Problem& pb, const Solution& sol, const std::string& title) {
  SvgPlot states("States", "time [s]", "state (SI units)");
  SvgPlot controls("Controls", "time [s]", "control (SI units)");
  for (int i = 0; i < pb.nx(); ++i) add_component(states, sol, true, i, pb.state_names[i]);
  for (int i = 0; i < pb.nu(); ++i) add_component(controls, sol, false, i, pb.control_names[i]);
  for (size_t s = 1; s < sol.stages.size(); ++s) {
    states.add_vertical(sol.stages[s].start_time, sol.stages[s].name);
    controls.add_vertical(sol.stages[s].start_time, sol.stages[s].name);
  }
  const std::string full = title + " — " + sol.summary.brief();
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + svg_figure(full, {states, controls}, 2) + "\n";
}

void write_results_svg(const Problem& pb, const Solution& sol, const std::string& title, const std::string& path) {
  write_file_atomic(path, results_svg(pb, sol, title));
}

}  // namespace bodytwin::ocp
