#include "apps/pipeline/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "apps/pipeline/report_sections.hpp"
#include "core/svg_plot.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

const char* kStyle = R"css(
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",sans-serif;margin:0;color:#1d2733;background:#fff}
header{background:#24415f;color:#fff;padding:18px 28px}header h1{margin:0 0 4px;font-size:24px}
header p{margin:0;opacity:.85}nav{padding:8px 28px;background:#eef2f6;border-bottom:1px solid #d5dde6}
nav a{margin-right:16px;color:#24415f}main{padding:0 28px 40px;max-width:1200px}
section{margin-top:26px}h2{border-bottom:2px solid #24415f;padding-bottom:4px;font-size:19px}
table{border-collapse:collapse;margin:8px 0;font-size:13.5px}th,td{border:1px solid #d5dde6;padding:3px 8px}
th{background:#eef2f6;text-align:left}td.num{text-align:right;font-variant-numeric:tabular-nums}
.note{color:#55616e;font-size:13px}.plots{display:flex;flex-wrap:wrap;gap:12px}
.plots svg{border:1px solid #e2e7ee;max-width:100%;height:auto}
#view3d{border:1px solid #d5dde6;min-height:200px;width:100%}
#js-errors{color:#b00020;white-space:pre-wrap}.bad{color:#b00020}.ok{color:#1b7f3b}
)css";

// Runs first: counts script errors into <html data-js-errors> and lists them.
const char* kErrorCapture = R"js(
(function(){var d=document.documentElement;d.dataset.jsErrors='0';
function note(m){d.dataset.jsErrors=String(+d.dataset.jsErrors+1);
var e=document.getElementById('js-errors');if(e)e.textContent+=m+'\n';else(window.__btPending=window.__btPending||[]).push(m);}
window.addEventListener('error',function(e){note('script error: '+e.message+' ('+(e.filename||'inline')+':'+e.lineno+')');});
window.addEventListener('unhandledrejection',function(e){note('unhandled promise rejection: '+e.reason);});})();
)js";

/// Script text safe inside <script>: no "</script" can end the element early.
std::string script_safe(const std::string& js) {
  std::string out;
  out.reserve(js.size());
  for (size_t i = 0; i < js.size(); ++i) {
    if (js[i] == '<' && i + 1 < js.size() && js[i + 1] == '/') {
      out += "<\\/";
      ++i;
    } else {
      out += js[i];
    }
  }
  return out;
}

/// JSON text safe inside <script type="application/json">.
std::string json_safe(const json& j) {
  const std::string s = j.dump();
  std::string out;
  out.reserve(s.size());
  for (char c : s) out += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return out;
}

/// The IK playback of the first motion trial (motion/<prefix>playback.json), or null.
json first_playback(const ReportData& d) {
  const std::string key = "motion/";
  for (auto it = d.outputs.lower_bound(key); it != d.outputs.end() && it->first.compare(0, key.size(), key) == 0; ++it)
    if (it->first.size() > 14 && it->first.compare(it->first.size() - 14, 14, ".playback.json") == 0) return it->second;
  return nullptr;
}

}  // namespace

std::string render_report(const ReportData& d) {
  std::ostringstream h;
  const std::string id = xml_escape(d.subject_id);
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<title>bodytwin report: " << id << "</title>\n<script>" << kErrorCapture << "</script>\n<style>" << kStyle
    << "</style></head>\n<body data-view3d=\"" << (d.urdf.empty() ? "unavailable" : "pending") << "\">\n";
  h << "<header><h1>Subject " << id << "</h1><p>Personalised model report, bodytwin " << xml_escape(d.version)
    << " &middot; subject file " << xml_escape(d.subject_file) << "</p></header>\n";

  std::vector<std::pair<std::string, std::string>> sections;  // (anchor, html)
  sections.push_back({"subject", subject_section(d)});
  if (auto s = joint_centre_section(d); !s.empty()) sections.push_back({"joint-centres", s});
  if (auto s = segment_section(d); !s.empty()) sections.push_back({"segments", s});
  if (auto s = mri_section(d); !s.empty()) sections.push_back({"mri", s});
  if (auto s = muscle_section(d); !s.empty()) sections.push_back({"muscles", s});
  if (auto s = motion_section(d); !s.empty()) sections.push_back({"motion", s});
  if (auto s = identification_section(d); !s.empty()) sections.push_back({"identification", s});
  if (auto s = exoskeleton_section(d); !s.empty()) sections.push_back({"exoskeleton", s});
  if (!d.urdf.empty()) sections.push_back({"view", view_section(d)});

  h << "<nav>";
  for (const auto& [anchor, html] : sections) h << "<a href=\"#" << anchor << "\">" << section_title(anchor) << "</a>";
  h << "</nav>\n<main>\n";
  for (const auto& [anchor, html] : sections)
    h << "<section id=\"" << anchor << "\"><h2>" << section_title(anchor) << "</h2>\n" << html << "</section>\n";
  h << "<div id=\"js-errors\"></div>\n</main>\n";

  if (!d.urdf.empty()) {
    json blob = {{"urdf", d.urdf},
                 {"model", d.outputs.count("export/model.json") ? d.outputs.at("export/model.json") : json()},
                 {"motion", first_playback(d)}};
    h << "<script type=\"application/json\" id=\"bodytwin-data\">" << json_safe(blob) << "</script>\n";
    h << "<script>/* three.js and its OrbitControls (MIT, notice at the end of this script); urdf-loader "
         "(Apache-2.0, Copyright 2020 California Institute of Technology); bundled by apps/report_assets/regenerate "
         "*/\n"
      << script_safe(three_bundle_js()) << "</script>\n";
    h << "<script>try{" << script_safe(viewer_js())
      << "}catch(e){document.body.dataset.view3d='error';throw e;}</script>\n";
  }
  h << "<script>(window.__btPending||[]).forEach(function(m){document.getElementById('js-errors').textContent+=m+'\\n';"
       "});"
       "</script>\n</body></html>\n";
  return h.str();
}

}  // namespace bodytwin::pipeline
