// The report's exoskeleton section: the design the lifting or walking study
// found and the with/without comparison, from exoskeleton/design.json, with
// its plots.
#include "apps/pipeline/report_sections.hpp"

#include <cstdio>
#include <sstream>
#include <vector>

#include "core/svg_plot.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {
/// A number of `j` at `key` as text with `decimals`, "?" if absent.
std::string num_text(const json& j, const char* key, int decimals) {
  if (!j.contains(key) || !j[key].is_number()) return "?";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, j[key].get<double>());
  return buf;
}
}  // namespace

std::string exoskeleton_section(const ReportData& d) {
  const std::string file = "exoskeleton/design.json";
  const auto it = d.outputs.find(file);
  if (it == d.outputs.end() || !it->second.is_object()) return "";
  const json& j = it->second;
  const bool walking = j.value("task", "lifting") == "walking";
  std::ostringstream h;
  if (walking)
    h << "<p>Walking at " << num_text(j, "speed_m_per_s", 2)
      << " m/s predicted by optimal control (minimum squared muscle activations; one periodic step, single and "
         "double support, mirrored into the stride) on this subject's sagittal model, without and with a ";
  else
    h << "<p>Stoop lift of a box predicted by optimal control (minimum squared muscle activations, stages bend / "
         "pause / lift) on this subject's model, without and with a ";
  h << xml_escape(j.value("exoskeleton", "")) << " exoskeleton "
    << "whose design values marked optimised were chosen for this person. IPOPT status of the with-exo solve: <b>"
    << xml_escape(j.value("status", "")) << "</b>.</p>\n";
  h << "<table><tr><th>design value</th><th>value</th><th>optimised</th><th>lower bound</th><th>upper "
       "bound</th></tr>\n";
  // A named copy: items() of the temporary value() returns would dangle.
  const json values = j.value("values", json::object());
  for (const auto& [name, v] : values.items()) {
    const std::string p = "/values/" + name;
    const bool opt = v.value("optimised", false);
    h << "<tr><td>" << xml_escape(name) << "</td>" << num_cell(d, file, p + "/value", 3) << "<td>"
      << (opt ? "yes" : "no (fixed)") << "</td>" << num_cell(d, file, p + "/bounds/0", 2)
      << num_cell(d, file, p + "/bounds/1", 2) << "</tr>\n";
  }
  h << "</table>\n<p class=\"note\">" << xml_escape(j.value("units", "")) << "</p>\n";
  // The task's own figures, by design.json's report keys (predict/{lifting,walking}_study.cpp).
  const std::vector<std::pair<const char*, const char*>> columns =
      walking
          ? std::vector<std::pair<const char*, const char*>>{{"peak_ankle_plantarflexion_Nm",
                                                              "peak ankle plantarflexion [N&middot;m]"},
                                                             {"peak_spring_torque_Nm",
                                                              "peak spring torque [N&middot;m]"},
                                                             {"min_normal_force_N", "least ground normal force [N]"},
                                                             {"step_length_m", "step length [m]"}}
          : std::vector<std::pair<const char*, const char*>>{
                {"peak_lumbar_extension_Nm", "peak lumbar extension [N&middot;m]"},
                {"cumulative_lumbar_extension_Nms", "cumulative lumbar extension [N&middot;m&middot;s]"},
                {"peak_interaction_force_N", "peak interaction force [N]"},
                {"peak_exo_torque_Nm", "peak exo torque [N&middot;m]"}};
  h << "<table><tr><th></th><th>status</th><th>iterations</th><th>objective [s]</th>";
  for (const auto& c : columns) h << "<th>" << c.second << "</th>";
  h << "</tr>\n";
  for (const char* tag : {"no_exo", "exo"}) {
    const std::string p = std::string("/report/") + tag;
    const json::json_pointer status(p + "/status");
    h << "<tr><td>" << (std::string(tag) == "exo" ? "with exoskeleton" : "without") << "</td><td>"
      << xml_escape(j.contains(status) ? j.at(status).get<std::string>() : "") << "</td>"
      << num_cell(d, file, p + "/iterations", 0) << num_cell(d, file, p + "/objective_s", 4);
    for (const auto& c : columns) h << num_cell(d, file, p + "/" + c.first, walking ? 2 : 1);
    h << "</tr>\n";
  }
  h << "</table>\n<p class=\"note\">objective: the effort the prediction minimises, the time integral over the "
       "motion of the squared muscle activations summed over the muscles (activations are 0..1, so the unit is "
       "seconds); lower means less muscular effort for the same task.</p>\n"
    << inline_plots(d, "exoskeleton", "");
  return h.str();
}

}  // namespace bodytwin::pipeline
