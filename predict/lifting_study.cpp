#include "predict/lifting_study.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "core/atomic_file.hpp"
#include "core/svg_plot.hpp"
#include "predict/study_files.hpp"

namespace bodytwin::predict {

using namespace devices;
using namespace ocp;
namespace {

nlohmann::json report_json(const LiftingReport& r) {
  return {{"objective_s", r.objective},
          {"peak_lumbar_extension_Nm", r.peak_lumbar_extension},
          {"cumulative_lumbar_extension_Nms", r.cumulative_lumbar_extension},
          {"peak_thoracic_extension_Nm", r.peak_thoracic_extension},
          {"peak_interaction_force_N", r.peak_interaction_force},
          {"peak_interaction_moment_Nm", r.peak_interaction_moment},
          {"peak_exo_torque_Nm", r.peak_exo_torque},
          {"peak_strap_force_N", r.peak_strap_force},
          {"peak_strap_moment_Nm", r.peak_strap_moment}};
}

/// One column of a stage-concatenated trajectory (outputs or controls).
struct Series {
  std::vector<double> t, y;
};
Series column(const Solution& s, int index, bool control) {
  Series out;
  for (const auto& st : s.stages)
    for (size_t k = 0; k < st.time.size(); ++k) {
      out.t.push_back(st.time[k]);
      out.y.push_back(control ? st.controls[k][index] : st.outputs[k][index]);
    }
  return out;
}

void mark_stages(SvgPlot& plot, const Solution& s) {
  for (size_t k = 1; k < s.stages.size(); ++k) plot.add_vertical(s.stages[k].start_time, s.stages[k].name);
}

void write_activation_plots(const std::vector<LiftingTask>& tasks, const std::vector<Solution>& sols,
                            const std::string& dir) {
  for (size_t k = 0; k < sols.size(); ++k) {
    SvgPlot act(std::string("Muscle activations ") + (k == 0 ? "without exo" : "with exo"), "time [s]",
                "activation [-]");
    for (int m = 0; m < tasks[k].problem.nu(); ++m) {
      const Series s = column(sols[k], m, true);
      act.add_line(s.t, s.y, tasks[k].problem.control_names[m]);
    }
    mark_stages(act, sols[k]);
    write_file_atomic(dir + (k == 0 ? "activations_no_exo.svg" : "activations_exo.svg"), act.to_svg());
  }
}

}  // namespace

const char* to_string(LiftingDetail d) { return d == LiftingDetail::WholeBody ? "whole-body" : "spine"; }

bool parse_lifting_detail(const std::string& name, LiftingDetail& out) {
  for (LiftingDetail d : {LiftingDetail::WholeBody, LiftingDetail::Spine})
    if (name == to_string(d)) {
      out = d;
      return true;
    }
  return false;
}

namespace {

/// The lifter of o.detail: builds a task with or without the device.
struct Lifter {
  std::function<LiftingTask(const Exoskeleton&)> task;
  const Model* model = nullptr;
};

void add_whole_body_json(const LiftingTask& task, const Solution& sol, nlohmann::json& out) {
  const WholeBodyLiftingReport r = whole_body_lifting_report(task, sol);
  out["min_foot_normal_force_N"] = r.min_normal_force;
  out["cop_from_heel_m"] = {r.cop_min, r.cop_max};
  out["peak_ground_reaction_z_N"] = r.peak_grf_z;
  nlohmann::json cuffs = nlohmann::json::object();
  for (const auto& [name, peak] : r.cuff_peaks)
    cuffs[name] = {{"peak_normal_N", peak[0]}, {"peak_shear_N", peak[1]}, {"peak_moment_Nm", peak[2]}};
  out["cuff_peaks"] = cuffs;
}

void write_ground_reaction_plot(const std::vector<LiftingTask>& tasks, const std::vector<Solution>& sols,
                                const std::string& dir) {
  SvgPlot grf("Ground reaction on the feet and centre of pressure", "time [s]", "force [N] / COP [mm from heel]");
  for (size_t k = 0; k < sols.size(); ++k) {
    const auto& names = tasks[k].output_names;
    const int fz = static_cast<int>(std::find(names.begin(), names.end(), "grf_z_N") - names.begin());
    const int cop = static_cast<int>(std::find(names.begin(), names.end(), "cop_x_m") - names.begin());
    const std::string tag = k == 0 ? "without exo" : "with exo";
    const Series f = column(sols[k], fz, false);
    Series c = column(sols[k], cop, false);
    for (double& v : c.y) v *= 1000;
    grf.add_line(f.t, f.y, "Fz " + tag, "", k == 0);
    grf.add_line(c.t, c.y, "COP " + tag, "", k == 0);
  }
  mark_stages(grf, sols[0]);
  write_file_atomic(dir + "ground_reaction.svg", grf.to_svg());
}

}  // namespace

LiftingStudySummary run_lifting_study(const Model& subject, const MuscleSet& muscles, const LiftingStudyOptions& o,
                                      const std::string& dir_in, const Progress& log) {
  const bool whole = o.detail == LiftingDetail::WholeBody;
  std::unique_ptr<SagittalLifter> spine;
  std::unique_ptr<WholeBodyLifter> body;
  Lifter lifter;
  if (whole) {
    body = std::make_unique<WholeBodyLifter>(make_whole_body_lifter(subject, muscles));
    lifter.model = &body->reduced.model;
    lifter.task = [&](const Exoskeleton& e) { return whole_body_lifting_task(*body, o.whole_body, e); };
  } else {
    spine = std::make_unique<SagittalLifter>(make_sagittal_lifter(subject, muscles));
    lifter.model = &spine->reduced.model;
    lifter.task = [&](const Exoskeleton& e) { return lifting_task(*spine, o.lifting, e); };
  }
  const std::string dir = dir_in.empty() || dir_in.back() == '/' ? dir_in : dir_in + "/";
  const LiftingOptions& lo = whole ? o.whole_body.lifting : o.lifting;
  const SolverOptions solver = whole ? whole_body_solver_options(o.solver) : o.solver;
  const std::string exo_name = o.device.type;
  const Exoskeleton device = build_exoskeleton({o.device}, *lifter.model, "lifting");
  nlohmann::json design, summary;
  std::vector<Solution> sols;
  std::vector<LiftingTask> tasks;
  for (bool with_exo : {false, true}) {
    const std::string tag = with_exo ? "exo" : "no_exo";
    report(log, "solving lifting " + (with_exo ? "with the " + exo_name : std::string("without exo")));
    tasks.push_back(lifter.task(with_exo ? device : Exoskeleton{}));
    const LiftingTask& task = tasks.back();
    sols.push_back(solve_case(task.problem, solver, task.guess, nullptr, dir, tag, log));
    const Solution& sol = sols.back();
    const LiftingReport r = lifting_report(task, sol);
    summary[tag] = report_json(r);
    summary[tag]["device_peaks"] = device_peaks_json(r.device_peaks);
    if (whole) add_whole_body_json(task, sol, summary[tag]);
    add_solve_json(sol, summary[tag]);
    if (!with_exo && !sol.summary.converged()) break;  // the comparison needs the no-exo optimum
    if (with_exo) {
      design["values"] = design_values_json(task.exo, sol);
      design["exoskeleton"] = exo_name;
      design["attachment"] = to_string(o.device.attachment);
      if (o.device.attachment == Attachment::Compliant) {
        // The back spring's stiffness in series with the strap's tilt (what the trunk feels in statics).
        const double k = design["values"]["back_spring.stiffness"]["value"], kr = o.device.cuff_rotational_stiffness;
        design["cuff"] = {{"model", "quasi-static"},
                          {"stiffness_N_per_m", o.device.cuff_stiffness},
                          {"rotational_stiffness_Nm_per_rad", kr},
                          {"series_stiffness_Nm_per_rad", k * kr / (k + kr)}};
      }
      design["units"] =
          "SI: stiffness N·m/rad, rest_angle rad (sum of the spanned DoFs), preload N·m, "
          "damping N·m·s/rad, attachment m in the body frame";
    }
  }
  LiftingStudySummary result;
  result.converged = study_status(sols, summary, design, result.failure);
  design["task"] = "lifting";
  design["model_detail"] = to_string(o.detail);
  write_file_atomic(dir + "design.json", design.dump(2) + "\n");

  const int ext = static_cast<int>(
      std::find(tasks[0].output_names.begin(), tasks[0].output_names.end(), "lumbar_extension_moment_Nm") -
      tasks[0].output_names.begin());
  SvgPlot lumbar("Lumbar extension moment (" + std::to_string(static_cast<int>(std::lround(lo.box_mass))) + " kg box)",
                 "time [s]", "moment [N·m]");
  for (size_t k = 0; k < sols.size(); ++k) {
    const Series s = column(sols[k], ext, false);
    lumbar.add_line(s.t, s.y, k == 0 ? "without exo" : "with " + exo_name, "", k == 0);
  }
  mark_stages(lumbar, sols[0]);
  write_file_atomic(dir + "lumbar_moment.svg", lumbar.to_svg());
  write_activation_plots(tasks, sols, dir);
  if (whole) write_ground_reaction_plot(tasks, sols, dir);
  result.design = design;
  if (sols.size() < 2) return result;
  // The exo's load on the trunk; with a compliant attachment the strap's (the
  // same wrench, from its spring–damper law).
  const std::vector<std::string>& out_names = tasks[1].output_names;
  auto out_col = [&](const std::string& name) {
    return static_cast<int>(std::find(out_names.begin(), out_names.end(), name) - out_names.begin());
  };
  const bool strap = !tasks[1].exo.cuffs.empty();
  const std::string prefix = strap ? tasks[1].exo.cuffs[0].name + "_" : tasks[1].exo.segments.at(0).name + "_";
  SvgPlot inter(strap ? "Strap load on the trunk (compliant cuff)" : "Exo–trunk interaction (rigid attachment)",
                "time [s]", "force [N], moment [N·m]");
  for (const auto& [part, label] : {std::pair<const char*, const char*>{"fx_N", "Fx [N] (anterior)"},
                                    {"fz_N", "Fz [N] (up)"},
                                    {"my_Nm", "My [N·m] (about y, at the attachment)"}}) {
    const Series s = column(sols[1], out_col(prefix + part), false);
    inter.add_line(s.t, s.y, label);
  }
  mark_stages(inter, sols[1]);
  write_file_atomic(dir + "interaction.svg", inter.to_svg());
  return result;
}

}  // namespace bodytwin::predict
