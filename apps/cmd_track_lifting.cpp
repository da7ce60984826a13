// `bodytwin track-lifting`: identification through optimal control: track a
// measured stoop lift with the lifting task's dynamics and
// identify strength scales and back-spring parameters (predict/lifting_tracking.hpp).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command_registry.hpp"
#include "apps/task_flags.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/svg_plot.hpp"
#include "devices/catalogue.hpp"
#include "model/muscle_set.hpp"
#include "model/urdf.hpp"
#include "predict/lifting_tracking.hpp"

namespace bodytwin::app {
namespace {

constexpr double kDeg = 180.0 / M_PI;

struct TrackLiftingOptions {
  std::string model, muscles, motion, exo = "none", strength = "free", out;
  std::string intervals = "15,12,15", phases;
  double box_mass = 15.0, angle_sd_deg = 1.0, effort_weight = 1.0;
  SolverFlags solver{1e-8, 600, 1000};
};

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json identified_json(const predict::LiftingTrackingTask& task, const predict::TrackingSummary& fit,
                               const TrackLiftingOptions& o) {
  const ocp::Solution& s = fit.solution;
  const ocp::Summary& sum = s.summary;
  nlohmann::json j;
  j["motion"] = o.motion;
  j["status"] = ocp::to_string(sum.status);
  j["ipopt_status"] = sum.ipopt_status;
  j["converged"] = sum.converged();
  j["message"] = sum.message;
  j["iterations"] = sum.iterations;
  j["objective"] = number_or_null(sum.objective);
  j["wall_time_s"] = sum.wall_time;
  j["stage_durations_s"] = {{"bend", task.durations[0]}, {"pause", task.durations[1]}, {"lift", task.durations[2]}};
  const char* dofs[2] = {"lumbar_flexion", "thoracic_flexion"};
  for (int i = 0; i < 2; ++i) j["tracking_rms"][dofs[i]] = {{"rad", fit.rms[i]}, {"deg", fit.rms[i] * kDeg}};
  j["parameters"] = nlohmann::json::object();
  const ocp::ParameterUncertainty& u = fit.uncertainty;
  j["residual_variance"] = sum.converged() ? number_or_null(u.residual_variance) : nlohmann::json(nullptr);
  for (int c = 0; c < task.problem.np(); ++c) {
    nlohmann::json p;
    p["value"] = c < static_cast<int>(s.parameters.size()) ? number_or_null(s.parameters[c]) : nlohmann::json(nullptr);
    p["bounds"] = {task.problem.p_lower[c], task.problem.p_upper[c]};
    const bool have = c < static_cast<int>(u.se.size());
    p["standard_error"] = have ? number_or_null(u.se[c]) : nlohmann::json(nullptr);
    p["determined"] = have && u.determined[c];
    p["reason"] = have ? u.reason[c] : std::string("not computed: IPOPT did not report success");
    j["parameters"][task.problem.parameter_names[c]] = p;
  }
  j["settings"] = {{"angle_sd_deg", o.angle_sd_deg},
                   {"effort_weight_per_s", o.effort_weight},
                   {"box_mass_kg", o.box_mass},
                   {"exo", o.exo},
                   {"strength", o.strength}};
  j["units"] =
      "strength scales dimensionless (× τiso); back_spring.stiffness N·m/rad; back_spring.rest_angle rad "
      "(lumbar + thoracic flexion); standard_error in the parameter's unit, null when not determined";
  return j;
}

void write_plot(const predict::LiftingTrackingTask& task, const predict::MeasuredLift& m, const ocp::Solution& s,
                const std::string& path) {
  SvgPlot plot("Measured vs tracked trunk angles (" + std::filesystem::path(m.source).filename().string() + ")",
               "time [s]", "angle [deg]");
  const char* names[2] = {"lumbar", "thoracic"};
  const char* colors[2] = {"#1f77b4", "#d62728"};
  for (int i = 0; i < 2; ++i) {
    std::vector<double> t, y, tt, yt;
    for (size_t k = 0; k < m.time.size(); ++k) {
      t.push_back(m.time[k]);
      y.push_back(m.q[k][i] * kDeg);
    }
    for (const auto& st : s.stages)
      for (size_t k = 0; k < st.time.size(); ++k) {
        tt.push_back(st.time[k]);
        yt.push_back(st.states[k][task.dofs[i]] * kDeg);
      }
    plot.add_points(t, y, std::string(names[i]) + " measured", colors[i]);
    plot.add_line(tt, yt, std::string(names[i]) + " tracked", colors[i]);
  }
  for (size_t k = 1; k < s.stages.size(); ++k) plot.add_vertical(s.stages[k].start_time, s.stages[k].name);
  write_file_atomic(path, plot.to_svg());
}

void run(const TrackLiftingOptions& o) {
  check_output_folder(o.out);  // -o FILE is refused before the work, not after it
  predict::LiftingTrackingOptions to;
  if (const std::string bad =
          predict::lifting_intervals(parse_number_list(o.intervals, "--intervals"), to.lifting.intervals);
      !bad.empty())
    throw InputError("--intervals: " + bad);
  if (!o.phases.empty()) {
    const std::vector<double> ph = parse_number_list(o.phases, "--phases");
    if (ph.size() != 2 || !(ph[0] > 0 && ph[1] > ph[0]))
      throw InputError("--phases: give the pause start and the lift start [s], increasing, e.g. 1.4,2.2");
    to.phases = {ph[0], ph[1]};
  }
  to.lifting.box_mass = o.box_mass;
  if (const std::string bad = to.lifting.validate({{"box_mass", "--box-mass"}, {"intervals", "--intervals"}});
      !bad.empty())
    throw InputError(bad);
  if (o.strength == "fixed")
    for (auto& s : to.strength) s = ocp::DesignValue::fixed(1.0);
  to.angle_sd = o.angle_sd_deg / kDeg;
  to.effort_weight = o.effort_weight;
  if (const std::string bad = to.validate(); !bad.empty()) throw InputError("track-lifting: " + bad);
  ocp::SolverOptions so;
  so.hessian = ocp::HessianApproximation::GaussNewton;
  apply_solver_flags(o.solver, "track-lifting", so);

  const predict::MeasuredLift motion = predict::read_lifting_ik(o.motion);
  std::vector<std::string> warnings;
  const Model subject = load_urdf(o.model, {}, &warnings);
  for (const auto& w : warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  const predict::SagittalLifter body = predict::make_sagittal_lifter(subject, load_muscle_set(o.muscles));
  if (o.exo != "none") to.exo = devices::build_exoskeleton({devices::describe(o.exo)}, body.reduced.model, "lifting");
  const predict::LiftingTrackingTask task = predict::lifting_tracking_task(body, motion, to);
  std::cerr << "track-lifting: " << motion.time.size() << " frames, stages bend/pause/lift " << task.durations[0]
            << " / " << task.durations[1] << " / " << task.durations[2] << " s, " << task.problem.np()
            << " parameters\n";
  const predict::TrackingSummary fit = predict::fit_lifting_tracking(task, so);
  std::cerr << "track-lifting: " << fit.solution.summary.brief() << "\n" << fit.solution.diagnosis.report();
  ensure_directory(o.out);
  const nlohmann::json j = identified_json(task, fit, o);
  write_file_atomic(o.out + "/identified.json", j.dump(2) + "\n");
  ocp::write_results_csv(task.problem, fit.solution, o.out + "/tracked.csv");
  write_plot(task, motion, fit.solution, o.out + "/tracking.svg");
  // No parameters or tracking error on stdout for a solve IPOPT did not finish:
  // they would read as a fit.
  if (!fit.solution.summary.converged())
    throw NumericalError(
        "track-lifting: IPOPT did not report success (" + fit.solution.summary.brief() + "); " + o.out +
        " holds its last iterate, not a fit: try the default --intervals 15,12,15, --strength fixed or a "
        "larger --max-iterations");
  std::cout << "status: " << j["status"].get<std::string>() << " (IPOPT " << fit.solution.summary.ipopt_status << ", "
            << fit.solution.summary.iterations << " iterations)\n";
  for (const auto& [name, p] : j["parameters"].items())
    std::cout << name << " = " << p["value"].dump() << " ± " << p["standard_error"].dump()
              << (p["determined"].get<bool>() ? "" : " (not determined: " + p["reason"].get<std::string>() + ")")
              << "\n";
  std::cout << "tracking RMS: lumbar " << fit.rms[0] * kDeg << " deg, thoracic " << fit.rms[1] * kDeg << " deg\n";
}

void setup(CLI::App& app) {
  auto o = std::make_shared<TrackLiftingOptions>();
  CLI::App* c = app.add_subcommand(
      "track-lifting", "Track a measured stoop lift and identify strength scales and back-spring parameters");
  add_subject_flags(*c, o->model, o->muscles);
  c->add_option("--motion", o->motion, "measured lift: the lifting2017 ik CSV (time [s], 18 coordinates [m, rad])")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--exo", o->exo, "none, or back-spring: identify its stiffness and rest angle too")
      ->check(CLI::IsMember({"none", "back-spring"}))
      ->capture_default_str();
  c->add_option("--strength", o->strength, "free: identify the 4 trunk strength scales in [0.2, 5]; fixed: all 1")
      ->check(CLI::IsMember({"free", "fixed"}))
      ->capture_default_str();
  c->add_option("--intervals", o->intervals, "shooting intervals of bend,pause,lift")->capture_default_str();
  c->add_option("--phases", o->phases, "pause start,lift start [s] (default: detected from the trunk angle)");
  c->add_option("--box-mass", o->box_mass, "box mass [kg], 0 to 100")->capture_default_str();
  c->add_option("--angle-sd", o->angle_sd_deg, "tracking residual unit [deg]")->capture_default_str();
  c->add_option("--effort-weight", o->effort_weight, "weight of the effort term ∫Σa² dt [1/s]")->capture_default_str();
  add_solver_flags(*c, o->solver);
  c->add_option("-o,--output", o->out, "output folder")->required();
  c->footer(
      "Writes OUT/identified.json (parameter values, standard errors or null, determined flags and\n"
      "reasons, IPOPT status/iterations/objective, tracking RMS per DoF in rad and deg),\n"
      "OUT/tracked.csv (stage,time,states [rad, rad/s],activations,outputs [N·m, N]) and\n"
      "OUT/tracking.svg (measured vs tracked angles). Exits 1 unless IPOPT reports success.\n"
      "Strength is not identifiable from kinematics (see ocp/README.md): expect it flagged.\n"
      "Example:\n"
      "  bodytwin track-lifting --model out/stoop1.urdf --muscles out/stoop1.muscles.json \\\n"
      "      --motion data/lifting2017/ik/qIK_stoop1_2D.csv --exo back-spring -o out/stoop1/track");
  c->callback([o] { run(*o); });
}

const bool registered = register_command("track-lifting", &setup);

}  // namespace
}  // namespace bodytwin::app
