#pragma once
/// \file
/// Cohorts: `bodytwin run` for many subjects, as parallel local processes or
/// as one Slurm array job, and the summary table of the results.
///
/// SUBJECTS.csv: a header row naming the columns, then one row per subject:
///   id,subject
///   s01,s01/subject.yaml
/// `subject` (required) is the subject file, relative to the CSV's folder;
/// `id` (optional; default: the subject file's id) names the output folder
/// OUTDIR/<id>/ and must be unique. Lines starting with '#' are comments.
/// Logs: OUTDIR/logs/<id>.out (run summary JSON) and <id>.err (progress, errors).
/// Summary: OUTDIR/batch.csv and OUTDIR/batch.json.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/pipeline/step_graph.hpp"

namespace bodytwin::pipeline {

struct BatchEntry {
  std::string id;
  std::string subject;  ///< absolute path of the subject file
};

/// Reads SUBJECTS.csv; throws ParseError("<csv>: line N: ...") for a missing
/// column, a missing subject file (checked with load_subject_file) or a duplicate id.
std::vector<BatchEntry> read_batch_csv(const std::string& path);

struct BatchOptions {
  std::string out_dir;  ///< OUTDIR
  std::string program;  ///< the bodytwin executable each task runs
  int jobs = 1;         ///< parallel subjects (local), array throttle (Slurm; 0 = no limit)
  bool force = false;   ///< pass --force to every run
  // Slurm only:
  std::string partition;  ///< empty: the cluster's default partition
  bool wait = false;      ///< sbatch --wait: block until every task ended, then summarise
  /// Empty if valid, else a message naming the option.
  std::string validate() const;
};

struct SubjectResult {
  std::string id;
  bool success = false;
  int ran = 0, cached = 0;
  double seconds = 0;
  double total_mass_kg = 0;  ///< of the exported model (0 if none)
  std::string message;       ///< the error, or empty
};

struct BatchSummary {
  std::vector<SubjectResult> subjects;
  int failed() const;
  std::string table() const;  ///< aligned text table, one row per subject
  std::string csv() const;
  nlohmann::json to_json() const;
};

/// Runs every entry as `program run SUBJECT -o OUTDIR/<id> -q --json` with at
/// most options.jobs processes at once; progress lines on stderr.
BatchSummary run_batch_local(const std::vector<BatchEntry>& entries, const BatchOptions& options);

/// Reads the results of finished runs (OUTDIR/<id>/run.json, the logs).
BatchSummary collect_batch(const std::vector<BatchEntry>& entries, const BatchOptions& options);

/// Resources one Slurm task requests: the most memory and CPUs any active step
/// needs and the sum of the steps' time limits.
struct TaskResources {
  int cpus = 1, mem_mb = 0, minutes = 0;
};
TaskResources task_resources(const std::vector<Step>& steps, const std::vector<BatchEntry>& entries);

/// The sbatch script of an array job with one task per entry (task i runs
/// line i+1 of OUTDIR/slurm/subjects.tsv).
std::string slurm_script(const std::vector<BatchEntry>& entries, const BatchOptions& options, const TaskResources& r);

/// Writes OUTDIR/slurm/{job.sh,subjects.tsv} and submits with sbatch; returns
/// the job id. Throws InputError with sbatch's message if submission fails.
std::string submit_slurm(const std::vector<BatchEntry>& entries, const BatchOptions& options, const TaskResources& r);

}  // namespace bodytwin::pipeline
