// The report's motion section: per motion trial the inverse-kinematics fit
// (marker errors), the plates and the feet they went to, the root residuals,
// and the angle, moment and marker-error plots, from motion/motion.json and
// the step's SVGs. The 3D view plays the first trial (report.cpp).
#include <cstdio>
#include <sstream>

#include "apps/pipeline/report_sections.hpp"
#include "core/svg_plot.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

/// A length in m shown in mm (one decimal).
std::string mm_cell(const json& v) {
  if (!v.is_number()) return "<td class=\"num\">&ndash;</td>";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 1e3 * v.get<double>());
  return std::string("<td class=\"num\">") + buf + "</td>";
}

std::string ik_table(const ReportData& d, const std::string& file, const std::string& p, const json& ik) {
  std::ostringstream h;
  h << "<table><tr><th>frames solved</th><th>of</th><th>markers fitted</th><th>median marker RMS [mm]</th>"
       "<th>worst frame RMS [mm]</th></tr><tr>"
    << num_cell(d, file, p + "/ik/solved", 0) << num_cell(d, file, p + "/ik/frames", 0) << "<td class=\"num\">"
    << ik.value("markers", json::array()).size() << "</td>" << mm_cell(ik.value("median_rms_m", json()))
    << mm_cell(ik.value("worst_rms_m", json())) << "</tr></table>\n";
  return h.str();
}

std::string id_tables(const ReportData& d, const std::string& file, const std::string& p, const json& id) {
  std::ostringstream h;
  h << "<table><tr><th>force plate</th><th>applied to</th><th>loaded samples</th><th>left out (no foot near the "
       "centre of pressure)</th></tr>\n";
  const json plates = id.value("plates", json::array());
  for (size_t k = 0; k < plates.size(); ++k) {
    const std::string q = p + "/id/plates/" + std::to_string(k);
    h << "<tr>" << num_cell(d, file, q + "/plate", 0) << "<td>" << xml_escape(plates[k].value("body", "")) << "</td>"
      << num_cell(d, file, q + "/samples", 0) << num_cell(d, file, q + "/unassigned", 0) << "</tr>\n";
  }
  h << "</table>\n<p>Root residuals (the force and moment the model's root would need beyond the measured "
       "ground reactions, as OpenSim reports pelvis residuals; a few percent of body weight is typical of a good "
       "model and trial):</p>\n<table><tr><th>frames</th><th>samples</th><th>force RMS [N]</th>"
       "<th>force RMS [% body weight]</th><th>moment RMS [N&middot;m]</th></tr>\n<tr><td>all</td>"
    << num_cell(d, file, p + "/id/samples", 0) << num_cell(d, file, p + "/id/residual_force_rms_N", 1)
    << num_cell(d, file, p + "/id/residual_force_rms_percent_body_weight", 1)
    << num_cell(d, file, p + "/id/residual_moment_rms_Nm", 1)
    << "</tr>\n<tr><td>every foot on a plate or in the air</td>" << num_cell(d, file, p + "/id/supported_samples", 0)
    << num_cell(d, file, p + "/id/supported_residual_force_rms_N", 1)
    << num_cell(d, file, p + "/id/supported_residual_force_rms_percent_body_weight", 1)
    << num_cell(d, file, p + "/id/supported_residual_moment_rms_Nm", 1) << "</tr></table>\n";
  h << "<table><tr><th>model mass [kg]</th><th>mass the plates imply [kg]</th><th>from samples</th></tr>\n<tr>"
    << num_cell(d, file, p + "/id/model_mass_kg", 2) << num_cell(d, file, p + "/id/plate_mass_kg", 2)
    << num_cell(d, file, p + "/id/plate_mass_samples", 0)
    << "</tr></table>\n<p class=\"note\">The plates' mass is Newton's law for the whole body, vertical force = "
       "m (g + centre-of-mass acceleration), over the samples in which the plates measure every foot on the "
       "ground; a model mass far from it shows in the residual.</p>\n";
  return h.str();
}

std::string warnings_list(const json& ik, const json& id) {
  std::string out;
  for (const json* part : {&ik, &id})
    for (const auto& w : part->value("warnings", json::array()))
      out += "<li>" + xml_escape(w.get<std::string>()) + "</li>";
  return out.empty() ? out : "<ul class=\"note\">" + out + "</ul>\n";
}

}  // namespace

std::string motion_section(const ReportData& d) {
  const std::string file = "motion/motion.json";
  const auto it = d.outputs.find(file);
  if (it == d.outputs.end() || !it->second.is_object()) return "";
  const json trials = it->second.value("trials", json::array());
  std::ostringstream h;
  h << "<p>Inverse kinematics (markers fitted frame by frame on " << xml_escape(it->second.value("model", ""))
    << ") and, where the trial has force plates, inverse dynamics of each motion trial. The 3D view below plays "
       "the first trial.</p>\n";
  for (size_t i = 0; i < trials.size(); ++i) {
    const json& t = trials[i];
    const std::string p = "/trials/" + std::to_string(i);
    const json ik = t.value("ik", json::object()), id = t.value("id", json::object());
    h << "<h3>" << xml_escape(t.value("file", "")) << "</h3>\n" << ik_table(d, file, p, ik);
    if (t.contains("id"))
      h << id_tables(d, file, p, id);
    else
      h << "<p class=\"note\">No force plates in this trial: no inverse dynamics.</p>\n";
    h << warnings_list(ik, id) << inline_plots(d, "motion", t.value("files_prefix", ""));
  }
  return h.str();
}

}  // namespace bodytwin::pipeline
