// `bodytwin scale`: a person's own 39-DoF model from a subject file
// (calib/subject.hpp, calib/scale_inputs.hpp, calib/scaling_export.hpp).
#include <iomanip>
#include <iostream>

#include "apps/command_registry.hpp"
#include "calib/scale_inputs.hpp"
#include "calib/scaling_export.hpp"
#include "core/error.hpp"

namespace bodytwin::app {
namespace {

struct ScaleOptions {
  std::string subject, outdir;
  double max_asymmetry = 0.10;
  bool no_functional = false;
};

void run(const ScaleOptions& o) {
  calib::SubjectDescription subject = calib::load_subject(o.subject);
  if (o.no_functional) subject.functional_trials.clear();
  calib::check_scaling_outputs(subject, o.outdir);  // before the scaling: a refusal costs nothing
  calib::ScalingOptions opt;
  opt.max_asymmetry = o.max_asymmetry;
  const auto progress = [](const std::string& line) { std::cerr << "bodytwin: " << line << "\n"; };
  const calib::ScaledSubject sc = calib::scale_subject_files(subject, opt, progress);
  for (const auto& w : sc.warnings) std::cerr << "bodytwin: warning: " << w << "\n";
  calib::write_scaling_outputs(subject, sc, o.outdir);

  std::cout << "subject " << subject.id << ": " << std::fixed << std::setprecision(2) << subject.mass_kg << " kg, "
            << subject.stature_m << " m, " << to_string(subject.sex) << " (De Leva 1996)\n";
  std::cout << "  segment         length [m]  mass [kg]  length from\n";
  for (const auto& s : sc.segments)
    std::cout << "  " << std::left << std::setw(14) << s.segment << std::right << std::setw(10) << std::setprecision(3)
              << s.length << std::setw(11) << s.inertial.mass << "  " << s.length_source << "\n";
  std::cout << "  joint centres:\n";
  for (const auto& j : sc.joint_centres) {
    std::cout << "    " << std::left << std::setw(11) << j.joint << std::right << j.source;
    if (j.has_regression && j.source != j.regression_source)
      std::cout << "; " << std::setprecision(1) << (j.lab - j.regression_lab).norm() * 1e3 << " mm from the "
                << j.regression_source;
    std::cout << "\n";
  }
  std::cout << "  total mass " << std::setprecision(3) << sc.model.total_mass() << " kg; " << sc.markers.size()
            << " markers placed; " << sc.default_segments.size() << " of 16 segment lengths are stature defaults\n";
  std::cout << "wrote " << o.outdir
            << "/{model.urdf, segments.csv, segments.json, scaling.json, markers.csv, model.svg}\n";
}

void setup(CLI::App& app) {
  auto o = std::make_shared<ScaleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "scale", "Scale the 39-DoF body to a person: static + functional trials, De Leva inertia, URDF");
  cmd->add_option("subject", o->subject, "subject description YAML (see data/sample_subject/subject.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->outdir, "output directory (created if missing)")->required();
  cmd->add_option("--max-asymmetry", o->max_asymmetry,
                  "warn when left/right segment lengths differ by more than this fraction")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 0.999));
  cmd->add_flag("--no-functional", o->no_functional,
                "ignore the subject's functional_trials (joint centres from landmarks/regressions only)");
  cmd->footer(
      "Writes model.urdf (the person's model with markers), segments.csv and segments.json (mass [kg],\n"
      "COM [m], inertia [kg m^2] in segment frames, length [m], source of each value), scaling.json (every\n"
      "scale factor and joint centre with its source, the segments that used stature defaults, warnings),\n"
      "markers.csv (marker positions in segment frames [m]) and model.svg (front view).\n"
      "Warnings (stderr) flag a BMI outside 12-60 kg/m^2 and left/right asymmetry above --max-asymmetry.\n\n"
      "Example:\n  bodytwin scale data/sample_subject/subject.yaml -o out/scale");
  cmd->callback([o] { run(*o); });
}

const bool registered = register_command("scale", &setup);

}  // namespace
}  // namespace bodytwin::app
