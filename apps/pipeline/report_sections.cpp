#include "apps/pipeline/report_sections.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/svg_plot.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

const json* output(const ReportData& d, const std::string& file) {
  const auto it = d.outputs.find(file);
  return it == d.outputs.end() || it->second.is_null() ? nullptr : &it->second;
}

}  // namespace

std::string section_title(const std::string& anchor) {
  if (anchor == "subject") return "Subject";
  if (anchor == "joint-centres") return "Functional joint centres";
  if (anchor == "segments") return "Segments";
  if (anchor == "mri") return "Segment inertia from MRI";
  if (anchor == "muscles") return "Torque muscles";
  if (anchor == "identification") return "Identified torque muscles";
  if (anchor == "motion") return "Motion trials";
  if (anchor == "exoskeleton") return "Exoskeleton";
  if (anchor == "view") return "3D model";
  return anchor;
}

std::string num_cell(const ReportData& d, const std::string& file, const std::string& pointer, int decimals,
                     double scale) {
  const json* j = output(d, file);
  if (!j) return "<td class=\"num\">&ndash;</td>";
  const json::json_pointer p(pointer);
  if (!j->contains(p) || !j->at(p).is_number()) return "<td class=\"num\">&ndash;</td>";
  const double v = j->at(p).get<double>();
  char full[64], factor[64];
  std::snprintf(full, sizeof full, "%.17g", v);
  std::snprintf(factor, sizeof factor, "%.17g", scale);
  return std::string("<td class=\"num\"") + (scale != 1 ? std::string(" data-scale=\"") + factor + "\"" : "") +
         " data-src=\"" + xml_escape(file + "#" + pointer) + "\" data-value=\"" + full + "\">" +
         fixed(v * scale, decimals) + "</td>";
}

std::string inline_plots(const ReportData& d, const std::string& step, const std::string& prefix) {
  std::string out;
  const std::string key = step + "/" + prefix;
  for (auto it = d.svgs.lower_bound(key); it != d.svgs.end() && it->first.compare(0, key.size(), key) == 0; ++it) {
    std::string svg = it->second;
    if (svg.rfind("<?xml", 0) == 0) svg.erase(0, svg.find("<svg"));
    out += "<figure data-src=\"" + xml_escape(it->first) + "\">" + svg + "</figure>\n";
  }
  return out.empty() ? out : "<div class=\"plots\">\n" + out + "</div>\n";
}

namespace {

constexpr const char* kScalingFile = "scaling/scaling.json";

/// JSON pointer of `joint`'s entry in the scaling step's joint_centres, or
/// "/none" (an absent cell) when the scaling did not run or has no such joint.
std::string scaling_centre_pointer(const ReportData& d, const std::string& joint) {
  const json* s = output(d, kScalingFile);
  if (!s || !s->contains("joint_centres")) return "/none";
  const json& c = (*s)["joint_centres"];
  for (size_t k = 0; k < c.size(); ++k)
    if (c[k].value("joint", "") == joint) return "/joint_centres/" + std::to_string(k);
  return "/none";
}

}  // namespace

std::string joint_centre_section(const ReportData& d) {
  const std::string file = "joint_centres/joint_centres.json";
  const json* j = output(d, file);
  if (!j || !j->contains("trials")) return "";
  std::ostringstream h;
  h << "<p>Joint centres fitted to the functional trials (segment frames from the static trial "
    << xml_escape(j->value("static_trial", "")) << "); the scaling step uses them instead of the landmark "
    << "regressions. The parent frame has its origin at the parent markers' centroid and the lab's axes in the "
    << "static trial (as <code>bodytwin joint-centre</code> prints it); the lab centre is the mean over the trial. "
    << "The residual is the distance between the centre as seen from the parent and from the child segment in each "
    << "frame. The last column is how far the centre the scaling used lies from the landmark estimate it replaced "
    << "(hips: the Harrington 2007 regression; knees, ankles, elbows: the epicondyle or malleolus mid-point); "
    << "functional and regression hip centres commonly differ by 10&ndash;20 mm.</p>\n";
  h << "<table><tr><th>joint</th><th>method</th><th>trial</th><th>frames used</th><th>RMS residual [mm]</th>"
       "<th>95 % radius [mm]</th><th>centre in parent x, y, z [mm]</th><th></th><th></th>"
       "<th>centre in lab x, y, z [mm]</th><th></th><th></th><th>range of motion x, y, z [deg]</th><th></th><th></th>"
       "<th>distance from the landmark estimate [mm]</th></tr>\n";
  constexpr double kMm = 1000, kDeg = 180 / M_PI;
  const json& trials = (*j)["trials"];
  for (size_t i = 0; i < trials.size(); ++i) {
    const std::string p = "/trials/" + std::to_string(i);
    h << "<tr><td>" << xml_escape(trials[i].value("joint", "")) << "</td><td>"
      << xml_escape(trials[i].value("method", "")) << "</td><td>" << xml_escape(trials[i].value("file", "")) << "</td>"
      << num_cell(d, file, p + "/frames_used", 0) << num_cell(d, file, p + "/rms_residual_m", 2, kMm)
      << num_cell(d, file, p + "/ci95_radius_m", 2, kMm);
    for (const char* key : {"/centre_parent_m/", "/centre_lab_m/"})
      for (int k = 0; k < 3; ++k) h << num_cell(d, file, p + key + std::to_string(k), 1, kMm);
    for (int k = 0; k < 3; ++k) h << num_cell(d, file, p + "/range_of_motion_rad/" + std::to_string(k), 1, kDeg);
    h << num_cell(d, kScalingFile,
                  scaling_centre_pointer(d, trials[i].value("joint", "")) + "/distance_from_regression_m", 1, kMm);
    h << "</tr>\n";
  }
  h << "</table>\n";
  for (const auto& t : trials)
    for (const auto& w : t.value("warnings", json::array()))
      h << "<p class=\"note\">" << xml_escape(t.value("joint", "")) << ": warning: " << xml_escape(w.get<std::string>())
        << "</p>\n";
  h << inline_plots(d, "joint_centres", "residuals_");
  return h.str();
}

std::string muscle_section(const ReportData& d) {
  const std::string file = "muscles/muscles.json";
  const json* j = output(d, file);
  if (!j || !j->contains("muscles")) return "";
  std::ostringstream h;
  h << "<p>Every rotational degree of freedom is driven by an agonist/antagonist pair of torque muscles ("
    << (*j)["muscles"].size() << " muscles). Muscles with measured parameters are listed; the others are unit "
    << "curves (see the muscle file). &tau;<sub>iso</sub>: maximum isometric torque; &omega;<sub>max</sub>: maximum "
    << "concentric velocity.</p>\n<table><tr><th>muscle</th><th>&tau;<sub>iso</sub> [N&middot;m]</th>"
       "<th>&omega;<sub>max</sub> [rad/s]</th><th>source</th></tr>\n";
  const json& ms = (*j)["muscles"];
  for (size_t i = 0; i < ms.size(); ++i) {
    const std::string source = ms[i].value("source", "");
    if (source.rfind("unit", 0) == 0) continue;
    const std::string p = "/muscles/" + std::to_string(i);
    h << "<tr><td>" << xml_escape(ms[i].value("name", "")) << "</td>" << num_cell(d, file, p + "/tau_iso_Nm", 1)
      << num_cell(d, file, p + "/omega_max_rad_s", 2) << "<td>" << xml_escape(source) << "</td></tr>\n";
  }
  h << "</table>\n" << inline_plots(d, "muscles", "torque_");
  const std::string curves = inline_plots(d, "muscles", "curves_");
  if (!curves.empty())
    h << "<details><summary>Normalized curves of these muscles (active torque-angle, torque-velocity, passive; "
         "dots are the B&eacute;zier knots)</summary>\n"
      << curves << "</details>\n";
  return h.str();
}

std::string provenance_note(const ReportData& d, const std::string& step) {
  const json::json_pointer p("/provenance/" + step);
  if (!d.subject.contains(p) || !d.subject.at(p).is_string()) return "";
  return "<p class=\"bad\">Data: " + xml_escape(d.subject.at(p).get<std::string>()) + "</p>\n";
}

std::string identification_section(const ReportData& d) {
  const std::string file = "muscle_identification/muscles.json";
  const json* j = output(d, file);
  if (!j || !j->contains("identification") || !j->contains("muscles")) return "";
  const json& id = (*j)["identification"];
  const bool motion = id.value("method", "") == "inverse_dynamics";
  std::ostringstream h;
  h << provenance_note(d, "muscle_identification");
  h << "<p>Fitted to " << xml_escape(id.value("data_source", ""))
    << " (Ceres: " << xml_escape(id["ceres"].value("status", "")) << ", " << id["ceres"].value("iterations", 0)
    << " iterations). ";
  if (motion)
    h << "The smallest strength that produces every required torque with activation &le; 1; required activation "
      << "after the fit:</p>\n<table><tr><th>samples</th><th>near capacity</th><th>min activation</th>"
         "<th>max activation</th></tr><tr>"
      << num_cell(d, file, "/identification/samples", 0) << num_cell(d, file, "/identification/binding_samples", 0)
      << num_cell(d, file, "/identification/min_activation", 3)
      << num_cell(d, file, "/identification/max_activation", 3) << "</tr></table>\n";
  else
    h << "Error of the fitted torque against the data:</p>\n<table><tr><th>samples</th><th>RMS [N&middot;m]</th>"
         "<th>peak [N&middot;m]</th><th>RMS / peak [%]</th></tr><tr>"
      << num_cell(d, file, "/identification/samples", 0) << num_cell(d, file, "/identification/rms_Nm", 2)
      << num_cell(d, file, "/identification/peak_torque_Nm", 1)
      << num_cell(d, file, "/identification/rms_percent_of_peak", 1) << "</tr></table>\n";
  h << "<table><tr><th>muscle</th><th>parameter</th><th>start</th><th>fitted</th><th>&plusmn; SE</th><th>source</th>"
       "</tr>\n";
  const json& ms = (*j)["muscles"];
  for (size_t i = 0; i < ms.size(); ++i) {
    if (!ms[i].contains("identification")) continue;
    for (const auto& [key, v] : ms[i]["identification"]["values"].items()) {
      if (v.value("source", "") == "fixed") continue;
      const std::string p = "/muscles/" + std::to_string(i) + "/identification/values/" + key;
      const std::string test = v.value("identifiability", "");
      h << "<tr><td>" << xml_escape(ms[i].value("name", "")) << "</td><td>" << xml_escape(key) << "</td>"
        << num_cell(d, file, p + "/start", 3) << num_cell(d, file, p + "/value", 3) << num_cell(d, file, p + "/se", 3)
        << "<td>" << xml_escape(v.value("source", "")) << (test.empty() ? "" : ": " + xml_escape(test))
        << "</td></tr>\n";
    }
  }
  h << "</table>\n";
  if (id.contains("warnings") && !id["warnings"].empty()) {
    h << "<ul class=\"note\">";
    for (const auto& w : id["warnings"]) h << "<li>" << xml_escape(w.get<std::string>()) << "</li>";
    h << "</ul>\n";
  }
  h << inline_plots(d, "muscle_identification", "");
  return h.str();
}

std::string subject_section(const ReportData& d) {
  std::ostringstream h;
  const json& s = d.subject;
  h << "<table>";
  h << "<tr><th>id</th><td>" << xml_escape(d.subject_id) << "</td></tr>";
  if (s.contains("mass_kg")) h << "<tr><th>mass</th><td class=\"num\">" << fixed(s["mass_kg"], 2) << " kg</td></tr>";
  if (s.contains("stature_m"))
    h << "<tr><th>stature</th><td class=\"num\">" << fixed(s["stature_m"], 3) << " m</td></tr>";
  if (s.contains("mass_kg") && s.contains("stature_m")) {
    const double bmi = s["mass_kg"].get<double>() / std::pow(s["stature_m"].get<double>(), 2);
    h << "<tr><th>BMI</th><td class=\"num\">" << fixed(bmi, 1) << " kg/m&sup2;</td></tr>";
  }
  if (s.contains("sex")) h << "<tr><th>sex</th><td>" << xml_escape(s["sex"].get<std::string>()) << "</td></tr>";
  // The model's own total beside the measured mass: other sources (MRI
  // segments) can change it, and a model that no longer weighs what the
  // person weighs changes every joint torque.
  const json* model = output(d, "export/model.json");
  double model_mass = 0;
  if (model && model->contains("total_mass_kg") && (*model)["total_mass_kg"].is_number()) {
    model_mass = (*model)["total_mass_kg"].get<double>();
    h << "<tr><th>model total mass</th>" << num_cell(d, "export/model.json", "/total_mass_kg", 2) << "</tr>";
  }
  h << "</table>\n";
  if (model_mass > 0 && s.contains("mass_kg")) {
    const double measured = s["mass_kg"].get<double>(), off = 100 * (model_mass - measured) / measured;
    if (std::abs(off) > 2.0)
      h << "<p class=\"bad\">warning: the model weighs " << fixed(model_mass, 2) << " kg, " << fixed(off, 1)
        << " % off the measured " << fixed(measured, 2)
        << " kg (see the segment sources below): joint torques computed with it scale with that error.</p>\n";
  }
  h << "<p class=\"note\">Steps in this report: ";
  for (size_t i = 0; i < d.steps.size(); ++i)
    h << (i ? "; " : "") << "<b>" << xml_escape(d.steps[i].first) << "</b> (" << xml_escape(d.steps[i].second) << ")";
  h << ".</p>\n";
  return h.str();
}

std::string segment_section(const ReportData& d) {
  const std::string file = "export/model.json";
  const json* m = output(d, file);
  if (!m || !m->contains("segments")) return "";
  // De Leva values (the scaling step) to show what another source changed.
  const json* base = output(d, "scaling/segments.json");
  std::ostringstream h;
  h << "<p>Total mass ";
  h << "<span class=\"num\" data-src=\"" << file << "#/total_mass_kg\" data-value=\"" <<
      [&] {
        char b[64];
        std::snprintf(b, sizeof b, "%.17g", (*m)["total_mass_kg"].get<double>());
        return std::string(b);
      }()
    << "\">" << fixed((*m)["total_mass_kg"], 3) << "</span> kg over " << (*m)["segments"].size()
    << " segments. Centre of mass (COM) and inertia about the COM are in the segment frame (x anterior, y left, z up "
       "at "
       "the neutral pose; origin at the proximal joint centre).</p>\n";
  h << "<table><tr><th>segment</th><th>length [m]</th><th>mass [kg]</th><th>COM x [m]</th><th>COM y [m]</th><th>COM z "
       "[m]</th>"
       "<th>I<sub>xx</sub> [kg&middot;m&sup2;]</th><th>I<sub>yy</sub></th><th>I<sub>zz</sub></th><th>source</th>"
       "<th>&Delta; mass vs De Leva [kg]</th></tr>\n";
  const json& segs = (*m)["segments"];
  for (size_t i = 0; i < segs.size(); ++i) {
    const std::string p = "/segments/" + std::to_string(i);
    // The length the scaling gave the segment (joint centre to joint centre, or its stated default).
    std::string length = "<td class=\"num\">&ndash;</td>";
    for (size_t k = 0; base && base->contains("segments") && k < (*base)["segments"].size(); ++k)
      if ((*base)["segments"][k].value("segment", "") == segs[i].value("name", ""))
        length = num_cell(d, "scaling/segments.json", "/segments/" + std::to_string(k) + "/length_m/value", 3);
    h << "<tr><td>" << xml_escape(segs[i].value("name", "")) << "</td>" << length
      << num_cell(d, file, p + "/mass_kg", 3);
    for (int k = 0; k < 3; ++k) h << num_cell(d, file, p + "/com_m/" + std::to_string(k), 4);
    for (int k = 0; k < 3; ++k)
      h << num_cell(d, file, p + "/inertia_com_kgm2/" + std::to_string(k) + "/" + std::to_string(k), 5);
    h << "<td>" << xml_escape(segs[i].value("source", "")) << "</td>";
    std::string delta = "<td class=\"num\">&ndash;</td>";
    if (base && base->contains("segments"))
      for (const auto& b : (*base)["segments"])
        if (b.value("segment", "") == segs[i].value("name", "") && b.contains("mass_kg") &&
            b["mass_kg"].contains("value"))
          delta = "<td class=\"num\">" +
                  fixed(segs[i]["mass_kg"].get<double>() - b["mass_kg"]["value"].get<double>(), 3) + "</td>";
    h << delta << "</tr>\n";
  }
  h << "</table>\n" << inline_plots(d, "scaling", "model");
  return h.str();
}

std::string mri_section(const ReportData& d) {
  const std::string file = "mri_inertia/merge.json", seg_file = "mri_inertia/segments.json";
  const json* merge = output(d, file);
  const json* segs = output(d, seg_file);
  if (!merge || !segs) return "";
  std::ostringstream h;
  h << provenance_note(d, "mri_inertia");
  h << "<p>Segments measured in the scan (" << xml_escape((*segs).value("volume", "")) << ", label map "
    << xml_escape((*segs).value("label_map", "")) << ") replace the De Leva values of the model segment of the same "
    << "name when their landmarks registered them into the segment frame.</p>\n";
  if ((*merge).contains("total_after_kg")) {
    const bool keep = (*merge).value("total_mass", "") == "keep";
    h << "<p>"
      << (keep ? "Total mass kept (mri.total_mass: keep): the segments the scan does not cover are scaled by "
                 "one factor so the model weighs what it weighed before, the measured mass."
               : "Total mass as scanned (mri.total_mass: scan): the model weighs what the scanned and the "
                 "other segments add up to.")
      << "</p>\n<table><tr><th>total before [kg]</th><th>total after [kg]</th><th>factor on the other "
         "segments</th></tr><tr>"
      << num_cell(d, file, "/total_before_kg", 2) << num_cell(d, file, "/total_after_kg", 2)
      << num_cell(d, file, "/rescale_factor", 4) << "</tr></table>\n";
  }
  for (const auto& w : (*merge).value("warnings", json::array()))
    h << "<p class=\"bad\">warning: " << xml_escape(w.get<std::string>()) << "</p>\n";
  h << "<table><tr><th>scanned segment</th><th>voxels</th><th>volume [m&sup3;]</th><th>mass [kg]</th>"
       "<th>registration RMS [m]</th></tr>\n";
  for (size_t i = 0; i < (*segs)["segments"].size(); ++i) {
    const std::string p = "/segments/" + std::to_string(i);
    h << "<tr><td>" << xml_escape((*segs)["segments"][i].value("name", "")) << "</td>"
      << num_cell(d, seg_file, p + "/voxels", 0) << num_cell(d, seg_file, p + "/volume_m3", 6)
      << num_cell(d, seg_file, p + "/mass_kg", 3) << num_cell(d, seg_file, p + "/registration/rms_m", 4) << "</tr>\n";
  }
  h << "</table>\n<table><tr><th>model segment</th><th>source</th><th>mass before [kg]</th><th>mass after [kg]</th>"
       "<th>COM shift [m]</th><th>inertia change (relative)</th><th>note</th></tr>\n";
  for (size_t i = 0; i < (*merge)["segments"].size(); ++i) {
    const json& r = (*merge)["segments"][i];
    if (r.value("source", "") != "mri") continue;
    const std::string p = "/segments/" + std::to_string(i);
    h << "<tr><td>" << xml_escape(r.value("segment", "")) << "</td><td>MRI</td>"
      << num_cell(d, file, p + "/mass_before_kg", 3) << num_cell(d, file, p + "/mass_after_kg", 3)
      << num_cell(d, file, p + "/com_shift_m", 4) << num_cell(d, file, p + "/inertia_change_rel", 3) << "<td>"
      << xml_escape(r.value("note", "")) << "</td></tr>\n";
  }
  h << "</table>\n";
  for (const auto& w : (*segs).value("warnings", json::array()))
    h << "<p class=\"note\">warning: " << xml_escape(w.get<std::string>()) << "</p>\n";
  return h.str();
}

std::string view_section(const ReportData& d) {
  return "<p class=\"note\">The personalised model at the neutral pose: bones between joint centres, a ball per "
         "segment "
         "at its centre of mass (size grows with mass), joint centres and markers. Check marker and joint-centre "
         "placement by eye.</p>\n<div id=\"view3d\"></div>\n<p id=\"view3d-status\" class=\"note\">Loading the 3D "
         "view&hellip;</p>\n";
}

}  // namespace bodytwin::pipeline
