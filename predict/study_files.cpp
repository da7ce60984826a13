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

}  // namespace bodytwin::predict
