#include "predict/walking_study.hpp"

#include <algorithm>
#include <cmath>

#include "core/atomic_file.hpp"
#include "core/svg_plot.hpp"
#include "predict/study_files.hpp"

namespace bodytwin::predict {

using namespace devices;
using namespace ocp;
namespace {

nlohmann::json report_json(const WalkingReport& r) {
  return {{"objective_s", r.objective},
          {"peak_ankle_plantarflexion_Nm", r.peak_ankle_plantarflexion},
          {"peak_spring_torque_Nm", r.peak_spring_torque},
          {"min_normal_force_N", r.min_normal_force},
          {"stiffness_Nm_per_rad", r.stiffness},
          {"rest_angle_rad", r.rest_angle},
          {"step_length_m", r.step_length}};
}

/// Where a right-ankle quantity lives in a solution row: a state, control or
/// output column, and its left-side twin (used for the stride's second step).
struct Column {
  enum Kind { State, Control, Output } kind;
  int right = -1, left = -1;
  double sign = 1;
};

int find(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

/// The right ankle's series over the full stride: the step as solved (right
/// foot in stance first), then the step again with the left side's values
/// (the mirrored second step), shifted by the step time.
void stride_series(const Solution& s, const Column& c, std::vector<double>& t, std::vector<double>& y) {
  const double T = s.stages.back().start_time + s.stages.back().duration;
  for (int half = 0; half < 2; ++half)
    for (const auto& st : s.stages)
      for (size_t k = 0; k < st.time.size(); ++k) {
        const int i = half == 0 ? c.right : c.left;
        const std::vector<double>& row = c.kind == Column::State     ? st.states[k]
                                         : c.kind == Column::Control ? st.controls[k]
                                                                     : st.outputs[k];
        t.push_back(st.time[k] + half * T);
        y.push_back(c.sign * row[i]);
      }
}

void add_series(SvgPlot& plot, const Solution& s, const Column& c, const std::string& label, bool dashed = false) {
  std::vector<double> t, y;
  stride_series(s, c, t, y);
  plot.add_line(t, y, label, "", dashed);
}

/// Heel strikes and toe-offs of the stride (right foot in stance first).
void mark_events(SvgPlot& plot, const Solution& s) {
  const double T0 = s.stages[0].duration, T = s.stages.back().start_time + s.stages.back().duration;
  plot.add_vertical(T0, "heel strike L");
  plot.add_vertical(T, "toe off R");
  plot.add_vertical(T + T0, "heel strike R");
}

std::string figure2(const WalkingTask& task, const Solution& s, const std::string& title) {
  const Problem& pb = task.problem;
  std::vector<SvgPlot> panels;
  SvgPlot e("Excitations", "time [s]", "excitation [-]");
  SvgPlot a("Activations", "time [s]", "activation [-]");
  // Plantarflexion positive, as in ankle_moment.svg and the clinical (Plug-in-Gait) convention.
  SvgPlot m("Muscle torques at the ankle", "time [s]", "torque [N·m] (+ plantarflexion)");
  for (const char* role : {"extensor", "flexor"}) {
    const std::string r = std::string("ankle_flexion_r.") + role, l = std::string("ankle_flexion_l.") + role;
    const std::string label = std::string(role) == "extensor" ? "plantarflexors (extensor)" : "dorsiflexors (flexor)";
    add_series(
        e, s,
        Column{Column::Control, find(pb.control_names, r + ".excitation"), find(pb.control_names, l + ".excitation")},
        label);
    add_series(a, s,
               Column{Column::State, find(pb.state_names, r + ".activation"), find(pb.state_names, l + ".activation")},
               label);
    add_series(m, s,
               Column{Column::Output, find(task.output_names, std::string("ankle_") + role + "_torque_r_Nm"),
                      find(task.output_names, std::string("ankle_") + role + "_torque_l_Nm"), -1.0},
               label);
  }
  add_series(m, s,
             Column{Column::Output, find(task.output_names, "ankle_moment_r_Nm"),
                    find(task.output_names, "ankle_moment_l_Nm"), -1.0},
             "net muscle moment", true);
  if (const int r = find(task.output_names, "ankle_spring_r_torque_Nm"); r >= 0)
    add_series(m, s, Column{Column::Output, r, find(task.output_names, "ankle_spring_l_torque_Nm"), -1.0}, "exo spring",
               true);
  e.y_range(0, 1);
  a.y_range(0, 1);
  for (SvgPlot* p : {&e, &a, &m}) {
    mark_events(*p, s);
    p->size(480, 360);
    panels.push_back(*p);
  }
  return svg_figure(title, panels, 3);
}

}  // namespace

WalkingStudySummary run_walking_study(const Model& subject, const MuscleSet& muscles, const WalkingStudyOptions& o,
                                      const std::string& dir_in, const Progress& log) {
  const SagittalWalker body = make_sagittal_walker(subject, muscles);
  const std::string dir = dir_in.empty() || dir_in.back() == '/' ? dir_in : dir_in + "/";
  const WalkingOptions& wo = o.walking;
  const std::string exo_name = o.device.type;
  const Exoskeleton device = build_exoskeleton({o.device}, body.reduced.model, "walking");
  nlohmann::json design, summary;
  std::vector<Solution> sols;
  std::vector<WalkingTask> tasks;
  for (bool with_exo : {false, true}) {
    const std::string tag = with_exo ? "exo" : "no_exo";
    report(log, "solving walking " + (with_exo ? "with the " + exo_name : std::string("without exo")));
    tasks.push_back(walking_task(body, wo, with_exo ? device : Exoskeleton{}));
    const WalkingTask& task = tasks.back();
    if (with_exo && sols[0].summary.usable()) {
      std::vector<double> p = task.guess.parameters;
      // From the no-exo motion with the springs at their softest (at k = 0 the motions agree).
      for (const auto& sp : task.exo.springs)
        if (sp.stiffness.optimise) p[sp.stiffness.index] = std::max(0.0, sp.stiffness.lower);
      const Solution start = with_parameters(sols[0], p);
      sols.push_back(solve_case(task.problem, o.solver, task.guess, &start, dir, tag, log));
    } else {
      sols.push_back(solve_case(task.problem, o.solver, task.guess, nullptr, dir, tag, log));
    }
    const Solution& sol = sols.back();
    const WalkingReport r = walking_report(task, sol);
    summary[tag] = report_json(r);
    summary[tag]["device_peaks"] = device_peaks_json(r.device_peaks);
    add_solve_json(sol, summary[tag]);
    if (!with_exo && !sol.summary.converged()) break;  // the comparison needs the no-exo optimum
    if (with_exo) {
      design["values"] = design_values_json(task.exo, sol);
      design["exoskeleton"] = exo_name;
      design["units"] =
          "SI: stiffness N·m/rad, rest_angle rad of the spanned joint's flexion (ankle: dorsiflexion); one "
          "spring per side, both with these values";
    }
  }
  WalkingStudySummary result;
  result.converged = study_status(sols, summary, design, result.failure);
  design["task"] = "walking";
  design["speed_m_per_s"] = wo.speed;
  write_file_atomic(dir + "design.json", design.dump(2) + "\n");

  for (size_t k = 0; k < sols.size(); ++k)
    write_file_atomic(
        dir + (k == 0 ? "ankle_figure2_no_exo.svg" : "ankle_figure2_exo.svg"),
        figure2(tasks[k], sols[k],
                "Right ankle over one stride " + (k == 0 ? std::string("without exo") : "with the " + exo_name)));
  result.design = design;
  if (sols.size() < 2) return result;
  SvgPlot moment("Ankle plantarflexion moment over one stride", "time [s]", "moment [N·m] (+ plantarflexion)");
  const auto& names = tasks[1].output_names;
  const Column human{Column::Output, find(names, "ankle_moment_r_Nm"), find(names, "ankle_moment_l_Nm"), -1.0};
  add_series(moment, sols[0], human, "human, without exo");
  add_series(moment, sols[1], human, "human, with " + exo_name);
  if (const int r = find(names, "ankle_spring_r_torque_Nm"); r >= 0)
    add_series(moment, sols[1], Column{Column::Output, r, find(names, "ankle_spring_l_torque_Nm"), -1.0}, "spring",
               true);
  mark_events(moment, sols[0]);
  write_file_atomic(dir + "ankle_moment.svg", moment.to_svg());
  return result;
}

}  // namespace bodytwin::predict
