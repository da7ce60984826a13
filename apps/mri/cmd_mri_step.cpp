// The pipeline's MRI-inertia step as the MRI helper runs it (hidden command,
// driven by apps/pipeline/step_mri.cpp): the scan replaces the De Leva inertia
// of the segments it covers in the scaled model. Writes segments.json/.csv,
// merge.json/.csv and model.urdf into --output-dir. Progress and warnings go
// to stderr one per line as "progress: ..." and "warning: ...", which the step
// passes on; errors are main's one line.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/command_registry.hpp"
#include "apps/mri/mri_command.hpp"
#include "calib/mri/model_merge.hpp"
#include "calib/mri/mri_inertia.hpp"
#include "calib/mri/nifti.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/urdf.hpp"

namespace bodytwin::app {
namespace {
using nlohmann::json;

struct StepOptions {
  std::string labels, map, model, labels_name, map_name, outdir, total_mass = "keep";
  bool clean = true;
};

json merge_json(const mri::MergeReport& rep) {
  json rows = json::array();
  for (const auto& r : rep.segments)
    rows.push_back({{"segment", r.segment},
                    {"source", r.source},
                    {"note", r.note},
                    {"mass_before_kg", r.mass_before},
                    {"mass_after_kg", r.mass_after},
                    {"mass_change_kg", r.mass_change()},
                    {"com_shift_m", r.com_shift()},
                    {"inertia_change_rel", r.inertia_change()}});
  return {{"segments", rows},
          {"unmatched", rep.unmatched},
          {"replaced", rep.replaced()},
          {"total_mass", mri::to_string(rep.total_mass)},
          {"total_before_kg", rep.total_before},
          {"total_after_kg", rep.total_after},
          {"rescale_factor", rep.rescale_factor},
          {"warnings", rep.warnings}};
}

/// Replaces every `path` in `w` by `name`, the subject file's spelling, so a
/// copied subject folder gives byte-identical results. Searches on after each
/// replacement: an absolute path in the subject file is its own spelling and
/// would otherwise be found again forever.
void respell(std::string& w, const std::string& path, const std::string& name) {
  for (auto at = w.find(path); at != std::string::npos; at = w.find(path, at + name.size()))
    w.replace(at, path.size(), name);
}

void run(const StepOptions& o) {
  std::vector<std::string> warnings;
  mri::LabelVolume volume = mri::read_nifti(o.labels, &warnings);
  const mri::LabelMap map = mri::load_label_map(o.map);
  Model model = load_urdf(o.model);
  mri::MriInertiaOptions opt;
  opt.clean = o.clean;
  opt.progress = [](const std::string& line) { std::cerr << "progress: " << line << std::endl; };
  std::cerr << "progress: " << volume.dim[0] << "x" << volume.dim[1] << "x" << volume.dim[2] << " voxels" << std::endl;
  mri::MriInertiaSummary sum = mri::compute_mri_inertia(volume, map, opt, &model);
  sum.warnings.insert(sum.warnings.begin(), warnings.begin(), warnings.end());
  sum.volume_source = o.labels_name;
  sum.map_source = o.map_name;
  for (auto& w : sum.warnings) {
    respell(w, o.labels, o.labels_name);
    respell(w, o.map, o.map_name);
    std::cerr << "warning: " << w << std::endl;
  }
  mri::MergeOptions mo;
  mo.total_mass = mri::parse_total_mass(o.total_mass, "mri.total_mass");
  const mri::MergeReport rep = mri::merge_mri_inertia(model, sum.segments, mo);
  for (const auto& w : rep.warnings) std::cerr << "warning: " << w << std::endl;
  if (rep.replaced() == 0)
    throw InputError(o.map +
                     ": no scanned segment replaced a model segment (name MRI segments like the model's, e.g. "
                     "pelvis, thigh_r, and give >= 3 landmarks each)");
  const std::vector<std::string> inputs{o.labels, o.map, o.model};
  const auto write = [&](const char* name, const std::string& content) {
    write_file_atomic((std::filesystem::path(o.outdir) / name).string(), content, inputs);
  };
  write("segments.json", mri::to_json(sum));
  write("segments.csv", mri::to_csv(sum));
  write("merge.json", merge_json(rep).dump(2) + "\n");
  write("merge.csv", mri::merge_csv(rep));
  write("model.urdf", to_urdf(model));
}

void setup(CLI::App& app) {
  auto o = std::make_shared<StepOptions>();
  CLI::App* c = app.add_subcommand(kMriStepName, "the MRI-inertia step of `bodytwin run`");
  c->group("");  // not listed: only the pipeline runs it
  c->add_option("--labels", o->labels, "NIfTI label volume")->required();
  c->add_option("--map", o->map, "label map YAML")->required();
  c->add_option("--model", o->model, "scaled model URDF")->required();
  c->add_option("--labels-name", o->labels_name, "the subject file's spelling of --labels")->required();
  c->add_option("--map-name", o->map_name, "the subject file's spelling of --map")->required();
  c->add_option("--clean", o->clean, "slice-wise clean-up")->required();
  c->add_option("--total-mass", o->total_mass, "keep or scan (calib/mri/model_merge.hpp)");
  c->add_option("-o,--output-dir", o->outdir, "existing folder for the outputs")->required();
  c->callback([o] { run(*o); });
}

const bool registered = register_command(kMriStepName, &setup);

}  // namespace
}  // namespace bodytwin::app
