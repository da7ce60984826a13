#include "predict/study_files.hpp"

namespace bodytwin::predict {

nlohmann::json design_values_json(const Exoskeleton& exo, const Solution& sol) {
  nlohmann::json values = nlohmann::json::object();
  for (const auto& [name, v] : exo.design_values()) {
    const double value = v->index >= 0 ? sol.parameters.at(v->index) : v->value;
    values[name] = {{"value", value}, {"optimised", v->optimise}};
    if (v->optimise) values[name]["bounds"] = {v->lower, v->upper};
  }
  return values;
}

void add_solve_json(const Solution& sol, nlohmann::json& report) {
  report["status"] = to_string(sol.summary.status);
  report["ipopt_status"] = sol.summary.ipopt_status;
  report["iterations"] = sol.summary.iterations;
  report["wall_time_s"] = sol.summary.wall_time;
}

nlohmann::json device_peaks_json(const std::vector<std::pair<std::string, double>>& peaks) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, peak] : peaks) out[name] = peak;
  return out;
}

Solution solve_case(const Problem& problem, const SolverOptions& solver, const InitialGuess& guess,
                    const Solution* warm_start, const std::string& dir, const std::string& tag, const Progress& log) {
  Solution sol = ocp::solve(problem, solver, guess, warm_start);
  report_lines(log, sol.summary.brief() + "\n" + sol.diagnosis.report());
  ocp::write_results_csv(problem, sol, dir + "trajectories_" + tag + ".csv");
  ocp::write_results_json(problem, sol, dir + "solver_" + tag + ".json");
  return sol;
}

bool study_status(const std::vector<Solution>& cases, const nlohmann::json& report, nlohmann::json& design,
                  std::string& failure) {
  bool converged = true;
  failure.clear();
  for (const auto& s : cases) {
    converged = converged && s.summary.converged();
    if (!s.summary.converged() && failure.empty()) failure = s.summary.brief();
  }
  // Without the with-exo case the no-exo solve failed and the study stopped there.
  design["status"] = report.contains("exo") ? report["exo"]["status"] : report["no_exo"]["status"];
  if (!report.contains("exo")) {
    design["stopped"] = "the solve without exo did not converge, so the one with exo was not attempted";
    failure = "without exo: " + failure;
  }
  design["converged"] = converged && report.contains("exo");
  design["report"] = report;
  return converged && report.contains("exo");
}

}  // namespace bodytwin::predict
