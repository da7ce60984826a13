#pragma once
/// \file
/// The pipeline engine: a list of steps, each declaring the files and settings
/// it reads; outputs in OUTDIR/<step>/, cached by a key over everything the
/// step depends on, recorded in OUTDIR/manifest.json.
///
/// Cache key of a step = digest of (bodytwin version, step name, the step's
/// settings as canonical JSON, every declared input file's key and content
/// digest, and the output digests of the upstream steps it reads). File paths
/// are not part of the key, so a moved or copied subject folder stays cached.
/// A step is a cache hit when its key equals the manifest's and its output
/// folder still has exactly the files (and contents) the manifest lists.
///
/// Atomicity: a step writes into OUTDIR/.<step>.partial/; only when it returns
/// is that folder swapped for OUTDIR/<step>/ and the manifest rewritten
/// (write_file_atomic). A step that throws leaves every other folder as it was,
/// its own previous outputs included; the manifest marks it failed and the
/// error names the step and the input to fix. Downstream steps do not run.
/// One run at a time writes a folder: run_steps holds OUTDIR/.bodytwin.lock
/// (folder_lock.hpp) and a second run on the same folder refuses.
///
/// manifest.json: {"bodytwin_version", "subject_id", "steps": {NAME: {"key",
/// "status" ("ok"|"failed"), "inputs": [{"key", "path", "digest"}],
/// "settings", "upstream": {STEP: digest}, "outputs": {FILE: digest},
/// "output_digest", "seconds", "message"}}}.

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "apps/pipeline/subject_file.hpp"

namespace bodytwin::pipeline {

/// A file a step reads, named by the subject-file key it came from.
struct StepInput {
  std::string key;   ///< e.g. "mri.labels" (used in messages: "fix mri.labels")
  std::string path;  ///< resolved path
};

/// What a step reads for one subject (declared before it runs).
struct StepInputs {
  std::vector<StepInput> files;
  nlohmann::json settings = nlohmann::json::object();
};

/// Handed to a running step.
class StepContext {
 public:
  StepContext(const SubjectFile& subject, std::string out_root, std::string work_dir, const StepInputs& inputs)
      : subject(subject), inputs(inputs), out_root_(std::move(out_root)), work_dir_(std::move(work_dir)) {}

  const SubjectFile& subject;
  const StepInputs& inputs;

  /// Path of an output file of this step (inside the partial folder).
  std::string output(const std::string& name) const { return work_dir_ + "/" + name; }
  /// Writes an output file atomically (never over an input).
  void write(const std::string& name, const std::string& content) const;
  /// Path of a file written by an earlier step (OUTDIR/<step>/<name>).
  std::string upstream(const std::string& step, const std::string& name) const;
  /// The declared input with this key; throws std::logic_error if undeclared.
  const std::string& input(const std::string& key) const;
  /// Prints "bodytwin: [<step>] <msg>" on stderr unless the run is quiet.
  void progress(const std::string& msg) const;
  /// Prints "bodytwin: [<step>] warning: <msg>" on stderr (also when quiet).
  void warning(const std::string& msg) const;
  /// True if upstream step `step` is active for this subject (its outputs exist).
  bool has_upstream(const std::string& step) const { return active_upstream.count(step) > 0; }
  /// One-line title of a step of this run (for reports).
  std::string step_title(const std::string& step) const {
    const auto it = titles.find(step);
    return it == titles.end() ? step : it->second;
  }
  std::string step_name;
  std::string version;  ///< bodytwin version of this run
  bool quiet = false;   ///< RunOptions::progress off: progress() prints nothing
  std::set<std::string> active_upstream;
  std::map<std::string, std::string> titles;

 private:
  std::string out_root_, work_dir_;
};

struct Step {
  std::string name;                ///< output folder name, [a-z0-9_]
  std::string title;               ///< one line for progress and the report
  std::vector<std::string> after;  ///< upstream steps whose outputs this one reads (when they are active)
  /// True when the subject file asks for this step (unset: always).
  std::function<bool(const SubjectFile&)> wanted;
  /// The subject-file key `wanted` looks for, for help texts (e.g. "mri");
  /// empty exactly when `wanted` is unset.
  std::string wanted_key;
  /// The files and settings the step reads; may throw InputError for a missing key.
  std::function<StepInputs(const SubjectFile&)> declare;
  /// Does the work, writing outputs through ctx.write / ctx.output.
  std::function<void(StepContext&)> run;
  /// What the step needs on a cluster node (batch --slurm): CPUs, memory
  /// [MB] and a generous wall-time limit [min].
  int cpus = 1, mem_mb = 500, minutes = 5;
};

struct RunOptions {
  std::string out_dir;          ///< subject output folder (created)
  bool force = false;           ///< ignore the cache: rerun every active step
  bool progress = true;         ///< progress lines on stderr
  std::string version = "dev";  ///< bodytwin version: part of every cache key
  /// Empty if valid, else a message naming the option.
  std::string validate() const;
};

enum class StepStatus { Ran, Cached, Skipped, Failed, NotRun };
const char* to_string(StepStatus s);

struct StepReport {
  std::string name;
  StepStatus status = StepStatus::NotRun;
  std::string key;
  double seconds = 0;
  std::string message;  ///< why skipped / the error
};

struct RunSummary {
  bool success = false;
  std::string message;            ///< the first failure, one line
  std::vector<StepReport> steps;  ///< one per step in the list, in order
  double seconds = 0;
  int count(StepStatus s) const;
  const StepReport* find(const std::string& name) const;
  nlohmann::json to_json() const;
};

/// Runs `steps` (in list order; `after` names must come earlier) for `subject`.
/// Never throws for a failing step: the summary says which failed and why.
/// Throws InputError for invalid options or an unwritable output folder, and
/// std::logic_error for a malformed step list.
RunSummary run_steps(const std::vector<Step>& steps, const SubjectFile& subject, const RunOptions& options);

}  // namespace bodytwin::pipeline
