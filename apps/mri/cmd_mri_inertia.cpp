// `bodytwin mri-inertia` as the MRI helper program runs it: segment mass, COM
// and inertia from a segmented scan.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>

#include "apps/command_registry.hpp"
#include "apps/mri/mri_command.hpp"
#include "calib/mri/image_stack.hpp"
#include "calib/mri/model_merge.hpp"
#include "calib/mri/mri_inertia.hpp"
#include "calib/mri/nifti.hpp"
#include "calib/scale_inputs.hpp"
#include "calib/subject.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/svg_plot.hpp"
#include "model/urdf.hpp"

namespace bodytwin::app {
namespace {

struct MriOptions {
  std::string labels, map, model, subject, outdir = "mri_inertia";
  std::string total_mass;  ///< empty: the subject file's mri.total_mass, else keep
  std::string spacing_mm, slice_order = "ascending";
  bool no_clean = false, no_outliers = false, no_pcl_check = false, quiet = false;
  // Defaults are the library's (Options structs), shown in --help.
  double min_island_mm2 = mri::CleanupOptions{}.min_island_area * 1e6;
  double max_hole_mm2 = mri::CleanupOptions{}.max_hole_area * 1e6;
  double outlier_std = mri::CloudOptions{}.outlier_stddev;
  int outlier_k = mri::CloudOptions{}.outlier_neighbours;
};

bool is_nifti(const std::string& path) {
  const auto ends = [&](const char* s) {
    const std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  return ends(".nii") || ends(".nii.gz");
}

mri::LabelVolume load_labels(const MriOptions& o, std::vector<std::string>& warnings) {
  if (is_nifti(o.labels)) {
    if (!o.spacing_mm.empty())
      warnings.push_back("--spacing-mm is ignored for NIfTI files (their header gives the spacing)");
    return mri::read_nifti(o.labels, &warnings);
  }
  if (o.spacing_mm.empty())
    throw InputError("--labels " + o.labels +
                     ": image stacks need --spacing-mm SX,SY,SZ (column, row, slice spacing in mm)");
  const std::vector<double> sp = parse_number_list(o.spacing_mm, "--spacing-mm");
  if (sp.size() != 3) throw InputError("--spacing-mm: give 3 numbers SX,SY,SZ in mm, e.g. 0.8,0.8,2");
  mri::SliceOrder order;
  if (o.slice_order == "ascending")
    order = mri::SliceOrder::Ascending;
  else if (o.slice_order == "descending")
    order = mri::SliceOrder::Descending;
  else
    throw InputError("--slice-order: '" + o.slice_order + "' is not ascending or descending");
  const std::vector<std::string> files =
      std::filesystem::is_directory(o.labels) ? mri::list_label_images(o.labels) : std::vector<std::string>{o.labels};
  return mri::read_label_stack(files, Eigen::Vector3d(sp[0], sp[1], sp[2]) * 1e-3, order);
}

// With --subject, the subject file's mri section supplies --labels / --map
// when they are not given, and the model to update is the subject's scaled
// model (calib::scale_subject_files: the same code as `bodytwin scale`).
calib::SubjectDescription subject_inputs(MriOptions& o) {
  calib::SubjectDescription subject = calib::load_subject(o.subject);
  if (o.labels.empty() || o.map.empty()) {
    if (!subject.mri)
      throw InputError("--subject " + o.subject +
                       ": has no mri section (mri: {labels: FILE, label_map: FILE}); give --labels and --map");
    if (o.labels.empty()) o.labels = subject.mri->labels;
    if (o.map.empty()) o.map = subject.mri->label_map;
  }
  if (o.total_mass.empty() && subject.mri) o.total_mass = subject.mri->total_mass;
  return subject;
}

Model scaled_model(const calib::SubjectDescription& subject, const MriOptions& o) {
  const auto progress = [&o](const std::string& line) {
    if (!o.quiet) std::cerr << "bodytwin: mri-inertia: " << line << "\n";
  };
  progress("scaling subject " + subject.id + " from " + o.subject);
  calib::ScaledSubject scaled = calib::scale_subject_files(subject, calib::ScalingOptions{}, progress);
  for (const auto& w : scaled.warnings) std::cerr << "bodytwin: warning: " << o.subject << ": " << w << "\n";
  return std::move(scaled.model);
}

void run(MriOptions o) {
  std::vector<std::string> warnings, inputs;
  std::optional<calib::SubjectDescription> subject;
  if (!o.subject.empty()) {
    subject = subject_inputs(o);
    inputs = subject->input_files();
  }
  if (o.labels.empty() || o.map.empty())
    throw InputError(std::string(o.labels.empty() ? "--labels" : "--map") +
                     " is required (or --subject with an mri section)");
  const bool has_model = !o.model.empty() || subject;
  inputs.insert(inputs.end(), {o.labels, o.map, o.model});
  const auto out = [&](const char* name) { return (std::filesystem::path(o.outdir) / name).string(); };
  std::vector<std::string> outputs{out("segments.json"), out("segments.csv"), out("mass_profile.svg")};
  if (has_model) outputs.insert(outputs.end(), {out("model.urdf"), out("merge.csv")});
  // All outputs checked before any is written (or any volume read): a refusal leaves nothing behind.
  check_output_folder(o.outdir);
  check_outputs(outputs, inputs);
  // Volume and map first: their errors come before the slower scaling.
  mri::LabelVolume volume = load_labels(o, warnings);
  const mri::LabelMap map = mri::load_label_map(o.map);
  Model model;
  if (!o.model.empty()) model = load_urdf(o.model, UrdfOptions{}, &warnings);
  if (subject) model = scaled_model(*subject, o);

  mri::MriInertiaOptions opt;
  opt.clean = !o.no_clean;
  opt.cleanup.min_island_area = o.min_island_mm2 * 1e-6;
  opt.cleanup.max_hole_area = o.max_hole_mm2 * 1e-6;
  opt.cloud.remove_outliers = !o.no_outliers;
  opt.cloud.outlier_neighbours = o.outlier_k;
  opt.cloud.outlier_stddev = o.outlier_std;
  opt.cloud.pcl_cross_check = !o.no_pcl_check;
  if (!o.quiet) opt.progress = [](const std::string& line) { std::cerr << "bodytwin: mri-inertia: " << line << "\n"; };
  if (!o.quiet)
    std::cerr << "bodytwin: mri-inertia: " << volume.dim[0] << "x" << volume.dim[1] << "x" << volume.dim[2]
              << " voxels of " << std::setprecision(4) << volume.spacing().transpose() * 1e3 << " mm from " << o.labels
              << "\n";
  mri::MriInertiaSummary s = mri::compute_mri_inertia(volume, map, opt, has_model ? &model : nullptr);
  s.warnings.insert(s.warnings.begin(), warnings.begin(), warnings.end());
  for (const auto& w : s.warnings) std::cerr << "bodytwin: warning: " << w << "\n";

  ensure_directory(o.outdir);
  const std::string base = (std::filesystem::path(o.outdir) / "segments").string();
  write_file_atomic(outputs[0], mri::to_json(s), inputs);
  write_file_atomic(outputs[1], mri::to_csv(s), inputs);

  SvgPlot plot("Mass along each segment's long axis (first principal axis)", "position from the COM [mm]",
               "linear mass density [kg/m]");
  for (const auto& r : s.segments) {
    std::vector<double> mm;
    for (double x : r.profile_position) mm.push_back(x * 1e3);
    plot.add_line(mm, r.profile_density, r.name);
  }
  write_file_atomic(outputs[2], plot.to_svg(), inputs);

  std::cout << std::left << std::setw(16) << "segment" << std::right << std::setw(9) << "voxels" << std::setw(12)
            << "volume cm3" << std::setw(10) << "mass kg" << std::setw(30) << "COM scanner [mm]" << std::setw(12)
            << "reg rms mm"
            << "\n";
  for (const auto& r : s.segments) {
    std::ostringstream com;
    com << std::fixed << std::setprecision(1) << r.scanner.com.x() * 1e3 << ", " << r.scanner.com.y() * 1e3 << ", "
        << r.scanner.com.z() * 1e3;
    std::cout << std::left << std::setw(16) << r.name << std::right << std::setw(9) << r.scanner.voxel_count
              << std::fixed << std::setprecision(2) << std::setw(12) << r.scanner.volume * 1e6 << std::setprecision(4)
              << std::setw(10) << r.scanner.mass << std::setw(30) << com.str() << std::setw(12);
    if (r.registered)
      std::cout << std::setprecision(2) << r.registration.rms_residual * 1e3;
    else
      std::cout << "-";
    std::cout << "\n";
  }
  std::cerr << "bodytwin: wrote " << base << ".json, " << base << ".csv, mass_profile.svg (" << s.segments.size()
            << " segments, " << std::setprecision(2) << s.seconds << " s)\n";

  if (has_model) {
    mri::MergeOptions mo;
    mo.total_mass = mri::parse_total_mass(o.total_mass.empty() ? "keep" : o.total_mass, "--total-mass");
    const mri::MergeReport rep = mri::merge_mri_inertia(model, s.segments, mo);
    for (const auto& w : rep.warnings) std::cerr << "bodytwin: warning: " << w << "\n";
    const std::string& urdf = outputs[3];
    const std::string& table = outputs[4];
    save_urdf(model, urdf, inputs);
    write_file_atomic(table, mri::merge_csv(rep), inputs);
    for (const auto& u : rep.unmatched)
      std::cerr << "bodytwin: warning: MRI segment '" << u << "' has no model segment of that name; not merged\n";
    for (const auto& r : rep.segments)
      if (r.source == "mri")
        std::cout << "merged " << r.segment << ": mass " << std::setprecision(3) << r.mass_before << " -> "
                  << r.mass_after << " kg, COM shift " << std::setprecision(1) << r.com_shift() * 1e3 << " mm\n";
    std::cout << "total mass: " << std::setprecision(4) << rep.total_before << " -> " << rep.total_after << " kg ("
              << mri::to_string(rep.total_mass) << ", the other segments scaled by " << rep.rescale_factor << ")\n";
    std::cerr << "bodytwin: wrote " << urdf << " (" << rep.replaced() << " segments from MRI) and " << table << "\n";
  }
}

void setup(CLI::App& app) {
  auto o = std::make_shared<MriOptions>();
  CLI::App* c = app.add_subcommand(kMriInertiaName, kMriInertiaSummary);
  c->add_option(
       "--labels", o->labels,
       "label volume: .nii/.nii.gz, or PNG/TIFF label images (a folder, one file per slice, or a multi-page TIFF); "
       "required unless --subject has an mri section")
      ->check(CLI::ExistingPath);
  c->add_option(
       "--map", o->map,
       "label map YAML: labels: {LABEL: {segment: NAME, tissue: NAME}}, optional densities [kg/m^3], cuts, landmarks; "
       "required unless --subject has an mri section")
      ->check(CLI::ExistingFile);
  CLI::Option* model_opt =
      c->add_option("--model", o->model,
                    "URDF model: registered segments replace its inertia; writes OUTDIR/model.urdf and merge.csv")
          ->check(CLI::ExistingFile);
  c->add_option(
       "--subject", o->subject,
       "subject YAML: the model to update is the subject scaled as by `bodytwin scale` "
       "(static trial, landmarks, functional trials); its mri section gives --labels/--map when they are omitted; "
       "writes OUTDIR/model.urdf and merge.csv")
      ->check(CLI::ExistingFile)
      ->excludes(model_opt);
  c->add_option("-o,--output-dir", o->outdir, "output folder (segments.json, segments.csv, mass_profile.svg)")
      ->capture_default_str();
  c->add_option("--spacing-mm", o->spacing_mm, "image stacks only: voxel spacing SX,SY,SZ [mm] (column, row, slice)");
  c->add_option("--slice-order", o->slice_order, "image stacks only: ascending (first image = slice 0) or descending")
      ->capture_default_str();
  c->add_option("--total-mass", o->total_mass,
                "with --model/--subject: keep (the segments the scan does not cover are rescaled so the model keeps "
                "its total mass, the person's measured mass; the default, unless --subject's mri.total_mass says "
                "otherwise) or scan (the total becomes what the scan gives)");
  c->add_flag("--no-clean", o->no_clean, "skip the slice-wise clean-up (island removal, hole filling)");
  c->add_option("--min-island-mm2", o->min_island_mm2, "clean-up: remove in-slice islands smaller than this [mm^2]")
      ->capture_default_str();
  c->add_option("--max-hole-mm2", o->max_hole_mm2, "clean-up: fill enclosed background holes up to this [mm^2]")
      ->capture_default_str();
  c->add_flag("--no-outliers", o->no_outliers, "skip the statistical outlier removal");
  c->add_option("--outlier-k", o->outlier_k, "outlier removal: neighbours per voxel")->capture_default_str();
  c->add_option("--outlier-std", o->outlier_std, "outlier removal: threshold in standard deviations")
      ->capture_default_str();
  c->add_flag("--no-pcl-check", o->no_pcl_check, "skip the PCL moment-of-inertia cross-check");
  c->add_flag("-q,--quiet", o->quiet, "no progress on stderr");
  c->footer(
      "Units: JSON/CSV in SI (m, m^3, kg, kg*m^2); scanner frame = the NIfTI world frame.\n"
      "Examples:\n"
      "  bodytwin mri-inertia --labels data/sample_subject/mri/labels.nii.gz \\\n"
      "      --map data/sample_subject/mri/label_map.yaml -o out/mri\n"
      "  bodytwin mri-inertia --labels data/sample_subject/mri/labels.nii.gz \\\n"
      "      --map data/sample_subject/mri/label_map.yaml --model out/scale/model.urdf -o out/mri_merged\n"
      "  bodytwin mri-inertia --subject data/sample_subject/subject.yaml -o out/mri");
  c->callback([o] { run(*o); });
}

const bool registered = register_command(kMriInertiaName, &setup);

}  // namespace
}  // namespace bodytwin::app
