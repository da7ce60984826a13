// The report step: gathers every JSON and SVG output of the steps before it
// and renders report/report.html (report.hpp).
#include <filesystem>

#include "apps/pipeline/report.hpp"
#include "apps/pipeline/steps.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* sex_name(Sex s) { return s == Sex::Male ? "male" : "female"; }

}  // namespace

Step report_step() {
  Step s;
  s.name = "report";
  s.title = "write the HTML report";
  s.after = {"joint_centres",         "scaling", "mri_inertia", "motion", "muscles",
             "muscle_identification", "export",  "exoskeleton"};
  s.declare = [](const SubjectFile& subj) {
    StepInputs in;
    in.settings = {{"id", subj.id},
                   {"mass_kg", subj.mass_kg},
                   {"stature_m", subj.stature_m},
                   {"sex", sex_name(subj.sex)},
                   {"subject_file", fs::path(subj.path).filename().string()}};
    // Where the scan and the muscle data come from, shown beside their results
    // (another person's data must say so where it is used).
    for (const auto& [step, key] : {std::pair<const char*, const char*>{"mri_inertia", "mri.provenance"},
                                    {"muscle_identification", "muscle_identification.provenance"}}) {
      const YAML::Node n = subj.node(key);
      if (!n.IsDefined() || n.IsNull()) continue;
      if (!n.IsScalar()) throw InputError(subj.path + ": " + key + ": give the data's origin as one line of text");
      in.settings["provenance"][step] = n.as<std::string>();
    }
    return in;
  };
  s.run = [after = s.after](StepContext& ctx) {
    ReportData d;
    d.subject_id = ctx.subject.id;
    d.subject_file = ctx.inputs.settings["subject_file"];
    d.version = ctx.version;
    d.subject = ctx.inputs.settings;
    for (const auto& step : after) {
      if (!ctx.has_upstream(step)) continue;
      const fs::path dir = fs::path(ctx.upstream(step, ""));
      for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string(), ext = e.path().extension().string();
        const std::string key = step + "/" + name;
        if (ext == ".json") {
          try {
            d.outputs[key] = json::parse(read_file(e.path().string()));
          } catch (const json::exception& ex) {
            throw ParseError(e.path().string(), std::string("not valid JSON: ") + ex.what());
          }
        } else if (ext == ".svg") {
          d.svgs[key] = read_file(e.path().string());
        }
      }
    }
    for (const auto& step : after)
      if (ctx.has_upstream(step)) d.steps.push_back({step, ctx.step_title(step)});
    if (ctx.has_upstream("export")) d.urdf = read_file(ctx.upstream("export", "model.urdf"));
    ctx.write("report.html", render_report(d));
  };
  return s;
}

}  // namespace bodytwin::pipeline
