#pragma once
/// \file
/// The per-subject HTML report: one self-contained file (styles, data, inline
/// SVG plots and the 3D view's JavaScript are all inside; nothing is fetched,
/// so it opens offline). Sections appear for the steps that ran: subject data,
/// joint-centre fits, segment table with the source of each value, torque
/// muscles, exoskeleton results, and the 3D view of the personalised model.
///
/// Every number taken from a step's JSON output is written as
///   <td data-src="STEP/FILE#/json/pointer" data-value="FULL_PRECISION">shown</td>
/// so readers (and the tests) can trace it back to the file it came from.
/// Page status attributes on <html>/<body>: data-js-errors (count of script
/// errors), data-view3d ("rendered" | "unavailable" | "error").

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace bodytwin::pipeline {

/// What the report shows; a missing (null) part hides its section.
struct ReportData {
  std::string subject_id, subject_file, version;
  nlohmann::json subject;                                  ///< {"mass_kg", "stature_m", "sex", ...}
  std::map<std::string, nlohmann::json> outputs;           ///< "STEP/FILE" -> parsed JSON output
  std::map<std::string, std::string> svgs;                 ///< "STEP/FILE.svg" -> SVG text produced by a step
  std::string urdf;                                        ///< final model URDF (3D view); empty hides the view
  std::vector<std::pair<std::string, std::string>> steps;  ///< (step, title) included in this report
};

/// The HTML document.
std::string render_report(const ReportData& data);

/// The embedded 3D-view libraries (three.js + urdf-loader + OrbitControls,
/// minified, see apps/report_assets/) and the viewer script.
const std::string& three_bundle_js();
const std::string& viewer_js();

}  // namespace bodytwin::pipeline
