// `bodytwin optimize-exo`: predict a lifting motion of the subject with and
// without a back-support exoskeleton and optimise the exoskeleton's spring
// (ocp/lifting.hpp), writing trajectories, the design, plots and solver reports.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command_registry.hpp"
#include "model/atomic_file.hpp"
#include "model/error.hpp"
#include "model/muscle_set.hpp"
#include "model/svg_plot.hpp"
#include "model/urdf.hpp"
#include "ocp/lifting.hpp"

#include <filesystem>

namespace bodytwin::app {
namespace {

struct OptimizeExoOptions {
  std::string model, muscles, task = "lifting", exo = "back-spring", out;
  double box_mass = 15.0;
  std::string intervals = "15,12,15";
  double tolerance = 1e-6;
  double max_time = 600;  // [s] per solve
  int max_iterations = 3000;
};

nlohmann::json report_json(const ocp::LiftingReport& r) {
  return {{"objective_s", r.objective},
          {"peak_lumbar_extension_Nm", r.peak_lumbar_extension},
          {"cumulative_lumbar_extension_Nms", r.cumulative_lumbar_extension},
          {"peak_thoracic_extension_Nm", r.peak_thoracic_extension},
          {"peak_interaction_force_N", r.peak_interaction_force},
          {"peak_interaction_moment_Nm", r.peak_interaction_moment},
          {"peak_exo_torque_Nm", r.peak_exo_torque}};
}

/// One column of a stage-concatenated trajectory (outputs or controls).
struct Series {
  std::vector<double> t, y;
};
Series column(const ocp::Solution& s, int index, bool control) {
  Series out;
  for (const auto& st : s.stages)
    for (size_t k = 0; k < st.time.size(); ++k) {
      out.t.push_back(st.time[k]);
      out.y.push_back(control ? st.controls[k][index] : st.outputs[k][index]);
    }
  return out;
}

void mark_stages(SvgPlot& plot, const ocp::Solution& s) {
  for (size_t k = 1; k < s.stages.size(); ++k) plot.add_vertical(s.stages[k].start_time, s.stages[k].name);
}

void run(const OptimizeExoOptions& o) {
  const std::vector<double> iv = parse_number_list(o.intervals, "--intervals");
  if (iv.size() != 3) throw InputError("--intervals: give 3 numbers (bend, pause, lift), e.g. 15,12,15");
  for (double n : iv)
    if (!(n >= 1) || n != std::floor(n))
      throw InputError("--intervals: each count must be a whole number >= 1, got '" + o.intervals + "'");
  if (!(o.box_mass >= 0) || o.box_mass > 100)
    throw InputError("--box-mass: " + std::to_string(o.box_mass) + " kg is outside [0, 100]; give the box's mass in kg");
  std::vector<std::string> warnings;
  const Model subject = load_urdf(o.model, {}, &warnings);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  const MuscleSet set = load_muscle_set(o.muscles);
  const ocp::SagittalLifter body = ocp::make_sagittal_lifter(subject, set);
  std::filesystem::create_directories(o.out);
  const std::string dir = o.out + "/";

  ocp::SolverOptions so;
  so.tolerance = o.tolerance;
  so.constraint_tolerance = o.tolerance;
  so.max_wall_time = o.max_time;
  so.max_iterations = o.max_iterations;
  if (const std::string bad = so.validate(); !bad.empty())
    throw InputError("optimize-exo: " + bad + " (--tolerance, --max-time, --max-iterations)");
  ocp::LiftingOptions lo;
  lo.box_mass = o.box_mass;
  for (int k = 0; k < 3; ++k) lo.intervals[k] = static_cast<int>(std::lround(iv[k]));

  nlohmann::json design, summary;
  std::vector<ocp::Solution> sols;
  std::vector<ocp::LiftingTask> tasks;
  for (bool with_exo : {false, true}) {
    lo.exo = with_exo;
    const std::string tag = with_exo ? "exo" : "no_exo";
    std::cerr << "optimize-exo: solving lifting " << (with_exo ? "with the " + o.exo : std::string("without exo"))
              << "\n";
    tasks.push_back(ocp::lifting_task(body, lo));
    const ocp::LiftingTask& task = tasks.back();
    sols.push_back(ocp::solve(task.problem, so, task.guess));
    const ocp::Solution& sol = sols.back();
    std::cerr << "optimize-exo: " << sol.summary.brief() << "\n" << sol.diagnosis.report();
    ocp::write_results_csv(task.problem, sol, dir + "trajectories_" + tag + ".csv");
    ocp::write_results_json(task.problem, sol, dir + "solver_" + tag + ".json");
    summary[tag] = report_json(ocp::lifting_report(task, sol));
    summary[tag]["status"] = ocp::to_string(sol.summary.status);
    summary[tag]["ipopt_status"] = sol.summary.ipopt_status;
    summary[tag]["iterations"] = sol.summary.iterations;
    summary[tag]["wall_time_s"] = sol.summary.wall_time;
    if (with_exo) {
      int k = 0;
      for (const auto& [name, v] : task.exo.design_values()) {
        const double value = v->optimise ? sol.parameters[k++] : v->value;
        design["values"][name] = {{"value", value}, {"optimised", v->optimise}};
        if (v->optimise) design["values"][name]["bounds"] = {v->lower, v->upper};
      }
      design["exoskeleton"] = o.exo;
      design["units"] = "SI: stiffness N·m/rad, rest_angle rad (lumbar + thoracic flexion), preload N·m, "
                        "damping N·m·s/rad, attachment m in the trunk body frame";
    }
  }
  // The design is only an optimum if IPOPT reported one for both cases.
  design["status"] = summary["exo"]["status"];
  design["converged"] = sols[0].summary.converged() && sols[1].summary.converged();
  design["report"] = summary;
  write_file_atomic(dir + "design.json", design.dump(2) + "\n");

  const int ext = 2, fx = 4, fz = 5;
  SvgPlot lumbar("Lumbar extension moment (" + std::to_string(static_cast<int>(o.box_mass)) + " kg box)", "time [s]",
                 "moment [N·m]");
  for (size_t k = 0; k < sols.size(); ++k) {
    const Series s = column(sols[k], ext, false);
    lumbar.add_line(s.t, s.y, k == 0 ? "without exo" : "with " + o.exo, "", k == 0);
  }
  mark_stages(lumbar, sols[0]);
  write_file_atomic(dir + "lumbar_moment.svg", lumbar.to_svg());
  SvgPlot inter("Exo–trunk interaction force", "time [s]", "force [N]");
  inter.add_line(column(sols[1], fx, false).t, column(sols[1], fx, false).y, "Fx (anterior)");
  inter.add_line(column(sols[1], fz, false).t, column(sols[1], fz, false).y, "Fz (up)");
  mark_stages(inter, sols[1]);
  write_file_atomic(dir + "interaction.svg", inter.to_svg());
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
  std::cout << summary.dump(2) << "\n";
  for (const auto& s : sols)
    if (!s.summary.converged())
      throw NumericalError("optimize-exo: a solve did not converge (" + s.summary.brief() + "); see " + dir +
                           "solver_*.json, try a coarser --intervals or a larger --max-time");
}

void setup(CLI::App& app) {
  auto o = std::make_shared<OptimizeExoOptions>();
  CLI::App* c = app.add_subcommand("optimize-exo",
                                   "Predict lifting with and without a back-support exoskeleton and optimise its spring");
  c->add_option("--model", o->model, "subject URDF (39-DoF template, e.g. OUTDIR/model.urdf)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--muscles", o->muscles, "muscle set JSON (bodytwin-muscles, e.g. OUTDIR/model.muscles.json)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--task", o->task, "task: lifting (stoop lift, 3 stages bend/pause/lift)")
      ->check(CLI::IsMember({"lifting"}))
      ->capture_default_str();
  c->add_option("--exo", o->exo, "device: back-spring (spring from thigh to trunk, stiffness and rest angle optimised)")
      ->check(CLI::IsMember({"back-spring"}))
      ->capture_default_str();
  c->add_option("--box-mass", o->box_mass, "box mass [kg], 0 to 100")->capture_default_str();
  c->add_option("--intervals", o->intervals, "shooting intervals of bend,pause,lift")->capture_default_str();
  c->add_option("--tolerance", o->tolerance, "IPOPT tolerance and constraint tolerance")->capture_default_str();
  c->add_option("--max-time", o->max_time, "wall-time limit per solve [s]")->capture_default_str();
  c->add_option("--max-iterations", o->max_iterations, "IPOPT iteration limit per solve")->capture_default_str();
  c->add_option("-o,--output", o->out, "output folder")->required();
  c->footer(
      "Writes OUT/trajectories_{no_exo,exo}.csv (stage,time,states [rad, rad/s], activations,\n"
      "outputs: moments [N·m], interaction force [N]), OUT/solver_{no_exo,exo}.json (IPOPT status,\n"
      "iterations, diagnosis), OUT/design.json (exo design values, peak/cumulative lumbar moments),\n"
      "OUT/lumbar_moment.svg, interaction.svg, activations_{no_exo,exo}.svg. Exits 1 if a solve fails.\n"
      "Example:\n"
      "  bodytwin optimize-exo --model out/model.urdf --muscles out/model.muscles.json \\\n"
      "      --task lifting --exo back-spring --box-mass 15 -o out/exo");
  c->callback([o] { run(*o); });
}

const bool registered = register_command(&setup, 80);

}  // namespace
}  // namespace bodytwin::app
