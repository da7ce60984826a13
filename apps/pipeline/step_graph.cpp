#include "apps/pipeline/step_graph.hpp"

#include <unistd.h>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "apps/pipeline/digest.hpp"
#include "apps/pipeline/folder_lock.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

void StepContext::write(const std::string& name, const std::string& content) const {
  std::vector<std::string> in;
  for (const auto& f : inputs.files) in.push_back(f.path);
  in.push_back(subject.path);
  write_file_atomic(output(name), content, in);
}

std::string StepContext::upstream(const std::string& step, const std::string& name) const {
  return out_root_ + "/" + step + "/" + name;
}

const std::string& StepContext::input(const std::string& key) const {
  for (const auto& f : inputs.files)
    if (f.key == key) return f.path;
  throw std::logic_error("step " + step_name + " reads undeclared input " + key);
}

void StepContext::progress(const std::string& msg) const {
  if (!quiet) std::cerr << "bodytwin: [" << step_name << "] " << msg << "\n";
}

void StepContext::warning(const std::string& msg) const {
  std::cerr << "bodytwin: [" << step_name << "] warning: " << msg << "\n";
}

std::string RunOptions::validate() const {
  if (out_dir.empty()) return "-o/--output-dir: missing (the subject's output folder)";
  return "";
}

const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::Ran:
      return "ran";
    case StepStatus::Cached:
      return "cached";
    case StepStatus::Skipped:
      return "skipped";
    case StepStatus::Failed:
      return "failed";
    case StepStatus::NotRun:
      return "not-run";
  }
  return "?";
}

int RunSummary::count(StepStatus s) const {
  int n = 0;
  for (const auto& r : steps) n += r.status == s;
  return n;
}

const StepReport* RunSummary::find(const std::string& name) const {
  for (const auto& r : steps)
    if (r.name == name) return &r;
  return nullptr;
}

json RunSummary::to_json() const {
  json j = {{"success", success}, {"message", message}, {"seconds", seconds}, {"steps", json::array()}};
  for (const auto& r : steps)
    j["steps"].push_back({{"name", r.name},
                          {"status", to_string(r.status)},
                          {"key", r.key},
                          {"seconds", r.seconds},
                          {"message", r.message}});
  return j;
}

namespace {

/// File name -> digest of every file under `dir` (relative names, sorted).
std::map<std::string, std::string> digest_tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).generic_string()] = file_digest(e.path().string());
  return out;
}

std::string combined(const std::map<std::string, std::string>& files) {
  Digest d;
  for (const auto& [name, dig] : files) d.field(name, dig);
  return d.hex();
}

json load_manifest(const fs::path& file) {
  if (!fs::exists(file)) return json::object();
  try {
    json j = json::parse(read_file(file.string()));
    if (j.is_object() && j.contains("steps") && j["steps"].is_object()) return j;
  } catch (const json::exception&) {
  }
  // An unreadable manifest only costs a rerun: the outputs are rebuilt.
  std::cerr << "bodytwin: warning: " << file.string() << " is not a valid manifest; every step reruns\n";
  return json::object();
}

/// "fix <key> (<path>)" for the declared inputs the message mentions, else all.
std::string what_to_fix(const std::string& msg, const StepInputs& in, const SubjectFile& subject) {
  std::vector<std::string> hits;
  for (const auto& f : in.files) {
    const std::string base = fs::path(f.path).filename().string();
    if (msg.find(f.path) != std::string::npos || (!base.empty() && msg.find(base) != std::string::npos))
      hits.push_back(f.key + " (" + f.path + ")");
  }
  if (!hits.empty()) {
    std::string s = "fix input ";
    for (size_t i = 0; i < hits.size(); ++i) s += (i ? ", " : "") + hits[i];
    return s;
  }
  if (msg.find(subject.path) != std::string::npos) return "fix the subject file " + subject.path;
  if (in.files.empty()) return "check the settings of this step in " + subject.path;
  std::string s = "check the inputs of this step: ";
  for (size_t i = 0; i < in.files.size(); ++i) s += (i ? ", " : "") + in.files[i].key + " (" + in.files[i].path + ")";
  return s;
}

void check_steps(const std::vector<Step>& steps) {
  std::set<std::string> seen;
  for (const auto& s : steps) {
    if (s.name.empty() || s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
      throw std::logic_error("pipeline step name '" + s.name + "' must be [a-z0-9_]+");
    if (!s.declare || !s.run) throw std::logic_error("pipeline step " + s.name + " lacks declare/run");
    for (const auto& a : s.after)
      if (!seen.count(a)) throw std::logic_error("pipeline step " + s.name + " runs after unknown/later step " + a);
    if (!seen.insert(s.name).second) throw std::logic_error("pipeline step " + s.name + " listed twice");
  }
}

/// Swaps `partial` in for `final_dir` with two renames (the old folder is kept
/// aside until the new one is in place).
void publish(const fs::path& partial, const fs::path& final_dir) {
  const fs::path old = final_dir.parent_path() / ("." + final_dir.filename().string() + ".old");
  fs::remove_all(old);
  if (fs::exists(final_dir)) fs::rename(final_dir, old);
  fs::rename(partial, final_dir);
  fs::remove_all(old);
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

namespace {

/// One run over the steps: the output folder, its manifest and the digests
/// of the outputs of the steps that ran or were cached so far.
struct Run {
  const std::vector<Step>& steps;
  const SubjectFile& subject;
  const RunOptions& options;
  fs::path root;
  fs::path manifest_file;
  json manifest;
  std::map<std::string, std::string> output_digest;  ///< active upstream step -> digest of its outputs

  void save_manifest() const { write_file_atomic(manifest_file.string(), manifest.dump(2) + "\n"); }
  void log(const std::string& tag, const std::string& what) const {
    if (options.progress) std::cerr << "bodytwin: " << tag << ": " << what << "\n";
  }

  /// The step's cache key: version, settings, input files' and active
  /// upstream steps' digests; records them in the manifest entry.
  std::string cache_key(const Step& step, const StepInputs& in, json& entry) const {
    Digest key;
    key.field("version", options.version).field("step", step.name).field("settings", in.settings.dump());
    entry["inputs"] = json::array();
    for (const auto& f : in.files) {
      const std::string d = file_digest(f.path);
      key.field("input:" + f.key, d);
      entry["inputs"].push_back({{"key", f.key}, {"path", f.path}, {"digest", d}});
    }
    entry["upstream"] = json::object();
    for (const auto& a : step.after) {
      auto it = output_digest.find(a);
      if (it == output_digest.end()) continue;  // upstream step not active for this subject
      key.field("upstream:" + a, it->second);
      entry["upstream"][a] = it->second;
    }
    entry["settings"] = in.settings;
    entry["key"] = key.hex();
    return key.hex();
  }

  /// True if the manifest holds a successful run with this key whose outputs are unchanged.
  bool cached(const Step& step, const std::string& key, const fs::path& final_dir) {
    const json& old = manifest["steps"].contains(step.name) ? manifest["steps"][step.name] : json();
    if (options.force || !old.is_object() || old.value("status", "") != "ok" || old.value("key", "") != key ||
        !old.contains("outputs") || json(digest_tree(final_dir)) != old["outputs"])
      return false;
    output_digest[step.name] = old.value("output_digest", "");
    return true;
  }

  /// Runs the step into its partial folder, publishes it and records it.
  void execute(const Step& step, const StepInputs& in, const std::string& tag, json& entry, StepReport& rep) {
    const auto t0 = std::chrono::steady_clock::now();
    const fs::path final_dir = root / step.name, partial = root / ("." + step.name + ".partial");
    log(tag, step.title + " ...");
    fs::remove_all(partial);
    fs::create_directories(partial);
    StepContext ctx(subject, root.string(), partial.string(), in);
    ctx.step_name = step.name;
    ctx.version = options.version;
    ctx.quiet = !options.progress;
    for (const auto& t : steps) ctx.titles[t.name] = t.title;
    for (const auto& a : step.after)
      if (output_digest.count(a)) ctx.active_upstream.insert(a);
    step.run(ctx);
    const auto outputs = digest_tree(partial);
    publish(partial, final_dir);
    rep.status = StepStatus::Ran;
    rep.seconds = since(t0);
    entry["status"] = "ok";
    entry["outputs"] = outputs;
    entry["output_digest"] = combined(outputs);
    entry["seconds"] = rep.seconds;
    entry["message"] = "";
    output_digest[step.name] = entry["output_digest"];
    manifest["steps"][step.name] = entry;
    save_manifest();
    std::ostringstream t;
    t << std::fixed << std::setprecision(2) << rep.seconds;
    log(tag, "done in " + t.str() + " s (" + std::to_string(outputs.size()) + " files in " + final_dir.string() + ")");
  }

  /// Declares, checks the cache and runs one active step; a failure of the
  /// user's input is recorded (rep.status Failed) with what to fix.
  StepReport attempt(const Step& step, const std::string& tag) {
    StepReport rep;
    rep.name = step.name;
    const auto t0 = std::chrono::steady_clock::now();
    StepInputs in;
    json entry = json::object();
    const fs::path final_dir = root / step.name, partial = root / ("." + step.name + ".partial");
    try {
      in = step.declare(subject);
      rep.key = cache_key(step, in, entry);
      if (cached(step, rep.key, final_dir)) {
        rep.status = StepStatus::Cached;
        log(tag, "cached (" + rep.key + ")");
        return rep;
      }
      execute(step, in, tag, entry, rep);
    } catch (const fs::filesystem_error& e) {
      std::error_code ec;
      fs::remove_all(partial, ec);
      throw InputError(root.string() + ": cannot write the outputs of step " + step.name + " (" + e.what() + ")");
    } catch (const std::logic_error&) {
      throw;  // a programming error in a step, not the user's input
    } catch (const std::exception& e) {
      std::error_code ec;
      fs::remove_all(partial, ec);
      rep.status = StepStatus::Failed;
      rep.seconds = since(t0);
      rep.message = "step " + step.name + " failed: " + e.what() + "; " + what_to_fix(e.what(), in, subject) +
                    " and rerun (earlier results are kept)";
      entry["status"] = "failed";
      entry["message"] = rep.message;
      manifest["steps"][step.name] = entry;
      save_manifest();
      log(tag, "FAILED");
    }
    return rep;
  }
};

}  // namespace

RunSummary run_steps(const std::vector<Step>& steps, const SubjectFile& subject, const RunOptions& options) {
  if (const std::string err = options.validate(); !err.empty()) throw InputError(err);
  check_steps(steps);
  const auto t_start = std::chrono::steady_clock::now();
  Run run{steps, subject, options, fs::path(options.out_dir), fs::path(options.out_dir) / "manifest.json", {}, {}};
  ensure_directory(run.root.string());
  const FolderLock lock(run.root.string());  // before the manifest is read: a second run must not see it half-done
  run.manifest = load_manifest(run.manifest_file);
  run.manifest["bodytwin_version"] = options.version;
  run.manifest["subject_id"] = subject.id;
  if (!run.manifest.contains("steps")) run.manifest["steps"] = json::object();

  RunSummary summary;
  bool stopped = false;
  int active_total = 0, active_index = 0;
  for (const auto& s : steps) active_total += !s.wanted || s.wanted(subject);
  for (const Step& step : steps) {
    StepReport rep;
    rep.name = step.name;
    const bool active = !step.wanted || step.wanted(subject);
    if (active) ++active_index;
    if (!active) {
      rep.status = StepStatus::Skipped;
      rep.message = "not requested by the subject file";
    } else if (stopped) {
      rep.message = "an earlier step failed";
    } else {
      rep =
          run.attempt(step, "[" + std::to_string(active_index) + "/" + std::to_string(active_total) + "] " + step.name);
      if (rep.status == StepStatus::Failed) {
        summary.message = rep.message;
        stopped = true;
      }
    }
    summary.steps.push_back(rep);
  }
  summary.success = !stopped;
  summary.seconds = since(t_start);
  return summary;
}

}  // namespace bodytwin::pipeline
