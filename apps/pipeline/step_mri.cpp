// The MRI-inertia step: the subject's segmented scan (calib/mri/) replaces the
// De Leva inertia of the segments it covers in the scaled model.
//
// Subject file:
//   mri:
//     labels: mri/labels.nii.gz   # NIfTI-1 label volume (.nii / .nii.gz)
//     label_map: mri/label_map.yaml    # label -> segment/tissue, densities, landmarks
//     clean: true                 # optional: slice-wise clean-up (default true)
// Outputs (OUTDIR/mri_inertia/): segments.json / segments.csv (calib/mri
// to_json/to_csv), merge.json + merge.csv (per model segment: source, mass
// before/after, COM shift, relative inertia change), model.urdf.
// The scan is read and processed by the MRI helper program (apps/mri/, the only
// one linking OpenCV and PCL): this step runs its hidden pipeline-mri-step
// command, which writes the outputs straight into the step's folder, and passes
// its progress and warnings on.
#include <filesystem>

#include "apps/mri/mri_command.hpp"
#include "apps/pipeline/helper_program.hpp"
#include "apps/pipeline/steps.hpp"
#include "core/error.hpp"

namespace bodytwin::pipeline {

namespace {

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

/// Runs the helper's step command; throws its error line as InputError.
void run_mri_helper(StepContext& ctx) {
  const std::vector<std::string> args = {app::kMriStepName,
                                         "--labels",
                                         ctx.input("mri.labels"),
                                         "--map",
                                         ctx.input("mri.label_map"),
                                         "--model",
                                         ctx.upstream("scaling", "model.urdf"),
                                         "--labels-name",
                                         ctx.subject.node("mri.labels").as<std::string>(),
                                         "--map-name",
                                         ctx.subject.node("mri.label_map").as<std::string>(),
                                         "--clean",
                                         ctx.inputs.settings["clean"].get<bool>() ? "1" : "0",
                                         "--total-mass",
                                         ctx.inputs.settings["total_mass"].get<std::string>(),
                                         "-o",
                                         std::filesystem::path(ctx.output("x")).parent_path().string()};
  std::vector<std::string> other;
  const auto on_line = [&](const std::string& line) {
    const auto strip = [&](const std::string& prefix) {
      return line.rfind(prefix, 0) == 0 ? line.substr(prefix.size()) : std::string();
    };
    if (const std::string p = strip("progress: "); !p.empty())
      ctx.progress(p);
    else if (const std::string w = strip("warning: "); !w.empty())
      ctx.warning(w);
    else if (!line.empty())
      other.push_back(line);
  };
  const int status = run_helper(kMriHelper, args, on_line);
  if (status == 0) return;
  std::string error = other.empty() ? "exit status " + std::to_string(status) : other.back();
  for (const char* prefix : {"bodytwin: error: ", "bodytwin: "})
    if (error.rfind(prefix, 0) == 0) {
      error = error.substr(std::string(prefix).size());
      break;
    }
  throw InputError(error);
}

}  // namespace

Step mri_step() {
  Step s;
  s.name = "mri_inertia";
  s.title = "segment inertia from the segmented MRI (replaces De Leva where the scan covers a segment)";
  s.after = {"scaling"};
  s.mem_mb = 2000;
  s.minutes = 10;
  s.wanted = [](const SubjectFile& subj) { return subj.has("mri"); };
  s.wanted_key = "mri";
  s.declare = [](const SubjectFile& subj) {
    StepInputs in;
    in.files = {{"mri.labels", subj.input_path("mri.labels")}, {"mri.label_map", subj.input_path("mri.label_map")}};
    if (!ends_with(in.files[0].path, ".nii") && !ends_with(in.files[0].path, ".nii.gz"))
      throw InputError(subj.path + ": mri.labels: '" + in.files[0].path +
                       "' is not a NIfTI file (.nii/.nii.gz); convert image stacks with bodytwin mri-inertia first");
    in.settings = {{"clean", subj.description.mri->clean}, {"total_mass", subj.description.mri->total_mass}};
    return in;
  };
  s.run = [](StepContext& ctx) { run_mri_helper(ctx); };
  return s;
}

}  // namespace bodytwin::pipeline
