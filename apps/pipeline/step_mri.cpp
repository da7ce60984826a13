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
#include <filesystem>

#include "apps/pipeline/steps.hpp"
#include "calib/mri/model_merge.hpp"
#include "calib/mri/mri_inertia.hpp"
#include "calib/mri/nifti.hpp"
#include "model/error.hpp"
#include "model/urdf.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

json merge_json(const mri::MergeReport& rep) {
  json rows = json::array();
  for (const auto& r : rep.segments)
    rows.push_back({{"segment", r.segment}, {"source", r.source}, {"note", r.note}, {"mass_before_kg", r.mass_before},
                    {"mass_after_kg", r.mass_after}, {"mass_change_kg", r.mass_change()}, {"com_shift_m", r.com_shift()},
                    {"inertia_change_rel", r.inertia_change()}});
  return {{"segments", rows}, {"unmatched", rep.unmatched}, {"replaced", rep.replaced()}};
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
  s.declare = [](const SubjectFile& subj) {
    StepInputs in;
    in.files = {{"mri.labels", subj.input_path("mri.labels")}, {"mri.label_map", subj.input_path("mri.label_map")}};
    if (!ends_with(in.files[0].path, ".nii") && !ends_with(in.files[0].path, ".nii.gz"))
      throw InputError(subj.path + ": mri.labels: '" + in.files[0].path +
                       "' is not a NIfTI file (.nii/.nii.gz); convert image stacks with bodytwin mri-inertia first");
    const YAML::Node clean = subj.node("mri.clean");
    in.settings = {{"clean", clean.IsDefined() ? clean.as<bool>() : true}};
    return in;
  };
  s.run = [](StepContext& ctx) {
    std::vector<std::string> warnings;
    mri::LabelVolume volume = mri::read_nifti(ctx.input("mri.labels"), &warnings);
    const mri::LabelMap map = mri::load_label_map(ctx.input("mri.label_map"));
    Model model = load_urdf(ctx.upstream("scaling", "model.urdf"));
    mri::MriInertiaOptions opt;
    opt.clean = ctx.inputs.settings["clean"];
    ctx.progress(std::to_string(volume.dim[0]) + "x" + std::to_string(volume.dim[1]) + "x" +
                 std::to_string(volume.dim[2]) + " voxels");
    mri::MriInertiaSummary sum = mri::compute_mri_inertia(volume, map, opt, &model);
    sum.warnings.insert(sum.warnings.begin(), warnings.begin(), warnings.end());
    // Outputs name inputs as the subject file does, so a copied subject
    // folder gives byte-identical results.
    sum.volume_source = ctx.subject.node("mri.labels").as<std::string>();
    sum.map_source = ctx.subject.node("mri.label_map").as<std::string>();
    for (auto& w : sum.warnings) {
      for (const auto& [key, rel] : {std::pair{"mri.labels", sum.volume_source}, std::pair{"mri.label_map", sum.map_source}})
        // Search on after the replacement: an absolute path in the subject file
        // is its own spelling and would otherwise be found again forever.
        for (auto at = w.find(ctx.input(key)); at != std::string::npos; at = w.find(ctx.input(key), at + rel.size()))
          w.replace(at, ctx.input(key).size(), rel);
      ctx.warning(w);
    }
    const mri::MergeReport rep = mri::merge_mri_inertia(model, sum.segments);
    if (rep.replaced() == 0)
      throw InputError(ctx.input("mri.label_map") +
                       ": no scanned segment replaced a model segment (name MRI segments like the model's, e.g. "
                       "pelvis, thigh_r, and give >= 3 landmarks each)");
    ctx.write("segments.json", mri::to_json(sum));
    ctx.write("segments.csv", mri::to_csv(sum));
    ctx.write("merge.json", merge_json(rep).dump(2) + "\n");
    ctx.write("merge.csv", mri::merge_csv(rep));
    ctx.write("model.urdf", to_urdf(model));
  };
  return s;
}

}  // namespace bodytwin::pipeline
