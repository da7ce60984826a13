// `bodytwin batch SUBJECTS.csv -o OUTDIR [-j N] [--slurm [--wait]]`: a cohort
// through `bodytwin run`, locally in parallel or as a Slurm array job.
#include <filesystem>
#include <iostream>

#include "apps/command_registry.hpp"
#include "apps/pipeline/batch.hpp"
#include "apps/pipeline/steps.hpp"
#include "core/error.hpp"

namespace bodytwin::app {
namespace {

struct BatchCliOptions {
  std::string csv;
  pipeline::BatchOptions batch;
  bool slurm = false;
};

std::string self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("cannot find the bodytwin program (/proc/self/exe): " + ec.message());
  return p.string();
}

void run(BatchCliOptions o) {
  o.batch.program = self_path();
  const auto entries = pipeline::read_batch_csv(o.csv);
  pipeline::BatchSummary sum;
  if (o.slurm) {
    const auto res = pipeline::task_resources(pipeline::standard_steps(), entries);
    const std::string job = pipeline::submit_slurm(entries, o.batch, res);
    std::cerr << "bodytwin: batch: submitted Slurm array job " << job << " (" << entries.size() << " tasks, "
              << res.cpus << " CPU, " << res.mem_mb << " MB, " << res.minutes << " min each; script " << o.batch.out_dir
              << "/slurm/job.sh)\n";
    if (!o.batch.wait) {
      std::cout << job << "\n";
      return;
    }
    sum = pipeline::collect_batch(entries, o.batch);
  } else {
    sum = pipeline::run_batch_local(entries, o.batch);
  }
  std::cout << sum.table();
  if (sum.failed() > 0)
    throw InputError(std::to_string(sum.failed()) + " of " + std::to_string(sum.subjects.size()) +
                     " subjects failed; see the table above and " + o.batch.out_dir + "/logs/<id>.err");
}

void setup(CLI::App& app) {
  auto o = std::make_shared<BatchCliOptions>();
  CLI::App* c =
      app.add_subcommand("batch", "Run `bodytwin run` for every subject of a CSV list, in parallel or on Slurm");
  c->add_option("subjects", o->csv, "CSV with a header: id,subject (subject file relative to the CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("-o,--output-dir", o->batch.out_dir,
                "cohort folder: OUTDIR/<id>/ per subject, logs/, batch.csv, batch.json")
      ->required();
  c->add_option("-j,--jobs", o->batch.jobs,
                "subjects at once (local processes; with --slurm the array throttle, 0 = none)")
      ->capture_default_str();
  c->add_flag("--force", o->batch.force, "redo every step of every subject");
  c->add_flag("--slurm", o->slurm, "write OUTDIR/slurm/job.sh (one array task per subject) and submit it with sbatch");
  c->add_flag("--wait", o->batch.wait, "with --slurm: wait for the job to end, then print the summary");
  c->add_option("--partition", o->batch.partition, "with --slurm: partition (default: the cluster's)");
  c->footer(
      "SUBJECTS.csv example (data/subjects/cohort.csv; paths relative to the CSV):\n  id,subject\n"
      "  sample,../sample_subject/subject.yaml\n  walking5,walking5.yaml\n"
      "Example:\n  bodytwin batch data/subjects/cohort.csv -o out/cohort -j 2\n"
      "  bodytwin batch data/subjects/cohort.csv -o out/cohort --slurm --wait");
  c->callback([o] { run(*o); });
}

const bool registered = register_command("batch", &setup);

}  // namespace
}  // namespace bodytwin::app
