// The report's exoskeleton section: the design the lifting study found and
// the with/without comparison, from exoskeleton/design.json, with its plots.
#include "apps/pipeline/report_sections.hpp"

#include <sstream>

#include "core/svg_plot.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

std::string exoskeleton_section(const ReportData& d) {
  const std::string file = "exoskeleton/design.json";
  const auto it = d.outputs.find(file);
  if (it == d.outputs.end() || !it->second.is_object()) return "";
  const json& j = it->second;
  std::ostringstream h;
  h << "<p>Stoop lift of a box predicted by optimal control (minimum squared muscle activations, stages bend / pause "
       "/ lift) on this subject's model, without and with a "
    << xml_escape(j.value("exoskeleton", "")) << " exoskeleton "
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
  h << "<table><tr><th></th><th>status</th><th>iterations</th><th>objective [s]</th><th>peak lumbar extension "
       "[N&middot;m]</th><th>cumulative lumbar extension [N&middot;m&middot;s]</th><th>peak interaction force [N]</th>"
       "<th>peak exo torque [N&middot;m]</th></tr>\n";
  for (const char* tag : {"no_exo", "exo"}) {
    const std::string p = std::string("/report/") + tag;
    const json::json_pointer status(p + "/status");
    h << "<tr><td>" << (std::string(tag) == "exo" ? "with exoskeleton" : "without") << "</td><td>"
      << xml_escape(j.contains(status) ? j.at(status).get<std::string>() : "") << "</td>"
      << num_cell(d, file, p + "/iterations", 0) << num_cell(d, file, p + "/objective_s", 4)
      << num_cell(d, file, p + "/peak_lumbar_extension_Nm", 1)
      << num_cell(d, file, p + "/cumulative_lumbar_extension_Nms", 1)
      << num_cell(d, file, p + "/peak_interaction_force_N", 1) << num_cell(d, file, p + "/peak_exo_torque_Nm", 1)
      << "</tr>\n";
  }
  h << "</table>\n<p class=\"note\">objective: the effort the prediction minimises, the time integral over the "
       "motion of the squared muscle activations summed over the muscles (activations are 0..1, so the unit is "
       "seconds); lower means less muscular effort for the same task.</p>\n"
    << inline_plots(d, "exoskeleton", "");
  return h.str();
}

}  // namespace bodytwin::pipeline
