// `bodytwin run SUBJECT.yaml -o OUTDIR`: every step the subject file asks for,
// cached (apps/pipeline/step_graph.hpp), then the report.
#include <iomanip>
#include <iostream>

#include "apps/command_registry.hpp"
#include "apps/pipeline/steps.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::app {
namespace {

struct RunCliOptions {
  std::string subject, out_dir;
  bool force = false, quiet = false, json = false;
};

void print_summary(const pipeline::RunSummary& s, std::ostream& out) {
  out << std::left << std::setw(22) << "step" << std::setw(9) << "status" << std::right << std::setw(9) << "seconds"
      << "\n";
  for (const auto& r : s.steps) {
    out << std::left << std::setw(22) << r.name << std::setw(9) << pipeline::to_string(r.status) << std::right
        << std::setw(9) << std::fixed << std::setprecision(2) << r.seconds;
    if (r.status == pipeline::StepStatus::Skipped) out << "  (" << r.message << ")";
    out << "\n";
  }
}

void run(const RunCliOptions& o) {
  const pipeline::SubjectFile subject = pipeline::load_subject_file(o.subject);
  pipeline::RunOptions opt;
  opt.out_dir = o.out_dir;
  opt.force = o.force;
  opt.progress = !o.quiet;
  opt.version = BODYTWIN_VERSION;
  const pipeline::RunSummary s = pipeline::run_steps(pipeline::standard_steps(), subject, opt);
  write_file_atomic(o.out_dir + "/run.json", s.to_json().dump(2) + "\n");
  if (o.json)
    std::cout << s.to_json().dump(2) << "\n";
  else
    print_summary(s, std::cout);
  if (!s.success) throw InputError(s.message);
  if (!o.quiet)
    std::cerr << "bodytwin: " << subject.id << ": " << s.count(pipeline::StepStatus::Ran) << " steps ran, "
              << s.count(pipeline::StepStatus::Cached) << " cached; report: " << o.out_dir << "/report/report.html\n";
}

/// A step as the help names it: "mri_inertia (with mri)".
std::string step_label(const pipeline::Step& step) {
  return step.wanted_key.empty() ? step.name : step.name + " (with " + step.wanted_key + ")";
}

/// "Steps: a (with KEY) -> b -> ... -> z." from the step list itself, so the
/// help names every step; lines break before an arrow at `width` columns.
std::string steps_text(const std::vector<pipeline::Step>& steps, std::size_t width = 96) {
  std::string text = "Steps:";
  std::size_t line = text.size();
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string item = step_label(steps[i]) + (i + 1 < steps.size() ? "" : ".");
    const std::string sep = i == 0 ? " " : " -> ";
    const bool wrap = i > 0 && line + sep.size() + item.size() > width;
    text += (wrap ? "\n-> " : sep) + item;
    line = (wrap ? 3 : line + sep.size()) + item.size();
  }
  return text;
}

void setup(CLI::App& app) {
  auto o = std::make_shared<RunCliOptions>();
  CLI::App* c = app.add_subcommand("run", "Run every step the subject file asks for (cached) and write the report");
  c->add_option("subject", o->subject, "subject file (YAML: id, mass_kg, stature_m, sex, inputs of each step)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output-dir", o->out_dir,
                "subject output folder: one sub-folder per step, manifest.json, run.json")
      ->required();
  c->add_flag("--force", o->force, "ignore the cache and redo every step");
  c->add_flag("-q,--quiet", o->quiet, "no progress on stderr");
  c->add_flag("--json", o->json, "print the run summary as JSON (as in OUTDIR/run.json)");
  c->footer(steps_text(pipeline::standard_steps()) +
            "\nA step marked (with KEY) runs only when the subject file has KEY.\n"
            "A rerun redoes only steps whose inputs, settings or upstream outputs changed.\n"
            "Example:\n  bodytwin run data/sample_subject/subject.yaml -o out/sample\n"
            "  bodytwin run data/subjects/walking5.yaml -o out/walking5_run --force --json");
  c->callback([o] { run(*o); });
}

const bool registered = register_command("run", &setup);

}  // namespace
}  // namespace bodytwin::app
