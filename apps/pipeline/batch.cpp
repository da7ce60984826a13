#include "apps/pipeline/batch.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

extern char** environ;

namespace bodytwin::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) {
    const auto b = c.find_first_not_of(" \t\r"), e = c.find_last_not_of(" \t\r");
    cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string first_error_line(const std::string& err) {
  std::istringstream in(err);
  std::string last;
  for (std::string l; std::getline(in, l);)
    if (l.rfind("bodytwin: error: ", 0) == 0 || l.rfind("bodytwin: internal error: ", 0) == 0) return l;
  return "";
}

}  // namespace

std::vector<BatchEntry> read_batch_csv(const std::string& path) {
  std::istringstream in(read_file(path));
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  std::vector<BatchEntry> out;
  std::set<std::string> ids;
  int id_col = -1, subject_col = -1, line_no = 0;
  bool header = true;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto cells = split_csv_line(line);
    const std::string where = path + ": line " + std::to_string(line_no);
    if (header) {
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i] == "id") id_col = static_cast<int>(i);
        if (cells[i] == "subject") subject_col = static_cast<int>(i);
      }
      if (subject_col < 0) throw ParseError(where, "the header needs a 'subject' column (and optionally 'id')");
      header = false;
      continue;
    }
    if (static_cast<int>(cells.size()) <= subject_col || cells[subject_col].empty())
      throw ParseError(where, "no subject file in column 'subject'");
    const fs::path subj =
        fs::path(cells[subject_col]).is_absolute() ? fs::path(cells[subject_col]) : base / cells[subject_col];
    BatchEntry e;
    e.subject = subj.lexically_normal().string();
    if (!fs::is_regular_file(e.subject)) throw ParseError(where, "subject file '" + e.subject + "' does not exist");
    e.id = id_col >= 0 && static_cast<int>(cells.size()) > id_col ? cells[id_col] : "";
    if (e.id.empty()) e.id = load_subject_file(e.subject).id;
    // logs/, slurm/, batch.csv and batch.json are the batch's own outputs beside the subjects' folders.
    if (e.id.find_first_of("/\\ \t'\"") != std::string::npos || e.id == "." || e.id == ".." || e.id == "logs" ||
        e.id == "slurm" || e.id == "batch.csv" || e.id == "batch.json")
      throw ParseError(where, "id '" + e.id +
                                  "' cannot name a folder (no slashes, spaces, quotes; not logs, slurm, batch.csv or "
                                  "batch.json, the batch's own outputs)");
    if (!ids.insert(e.id).second) throw ParseError(where, "id '" + e.id + "' appears twice");
    out.push_back(e);
  }
  if (out.empty()) throw ParseError(path, "no subjects (expected a header 'id,subject' and one row per subject)");
  return out;
}

std::string BatchOptions::validate() const {
  if (out_dir.empty()) return "-o/--output-dir: missing (the cohort's output folder)";
  if (jobs < 0 || jobs > 1024) return "-j/--jobs: " + std::to_string(jobs) + " is outside 0 .. 1024";
  if (program.empty()) return "internal: no bodytwin program to run";
  return "";
}

int BatchSummary::failed() const {
  return static_cast<int>(std::count_if(subjects.begin(), subjects.end(), [](const auto& s) { return !s.success; }));
}

std::string BatchSummary::table() const {
  std::ostringstream t;
  t << std::left << std::setw(16) << "subject" << std::setw(8) << "status" << std::right << std::setw(5) << "ran"
    << std::setw(8) << "cached" << std::setw(10) << "seconds" << std::setw(12) << "mass [kg]"
    << "  message\n";
  for (const auto& s : subjects)
    t << std::left << std::setw(16) << s.id << std::setw(8) << (s.success ? "ok" : "FAILED") << std::right
      << std::setw(5) << s.ran << std::setw(8) << s.cached << std::setw(10) << std::fixed << std::setprecision(2)
      << s.seconds << std::setw(12) << std::setprecision(3) << s.total_mass_kg << "  " << s.message << "\n";
  t << subjects.size() - failed() << " of " << subjects.size() << " subjects ok\n";
  return t.str();
}

std::string BatchSummary::csv() const {
  std::ostringstream t;
  t << "id,status,steps_ran,steps_cached,seconds,total_mass_kg,message\n";
  for (const auto& s : subjects) {
    std::string msg = s.message;
    std::replace(msg.begin(), msg.end(), '"', '\'');
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f,%.17g", s.seconds, s.total_mass_kg);
    t << s.id << "," << (s.success ? "ok" : "failed") << "," << s.ran << "," << s.cached << "," << buf << ",\"" << msg
      << "\"\n";
  }
  return t.str();
}

json BatchSummary::to_json() const {
  json j = {{"subjects", json::array()}, {"failed", failed()}};
  for (const auto& s : subjects)
    j["subjects"].push_back({{"id", s.id},
                             {"success", s.success},
                             {"steps_ran", s.ran},
                             {"steps_cached", s.cached},
                             {"seconds", s.seconds},
                             {"total_mass_kg", s.total_mass_kg},
                             {"message", s.message}});
  return j;
}

BatchSummary collect_batch(const std::vector<BatchEntry>& entries, const BatchOptions& o) {
  BatchSummary sum;
  for (const auto& e : entries) {
    SubjectResult r;
    r.id = e.id;
    const std::string dir = o.out_dir + "/" + e.id, log = o.out_dir + "/logs/" + e.id;
    const std::string err = fs::exists(log + ".err") ? read_file(log + ".err") : "";
    try {
      const json run = json::parse(read_file(log + ".out"));
      r.success = run.value("success", false);
      r.seconds = run.value("seconds", 0.0);
      for (const auto& s : run["steps"]) {
        r.ran += s["status"] == "ran";
        r.cached += s["status"] == "cached";
      }
      if (!r.success) r.message = run.value("message", "");
    } catch (const std::exception&) {
      r.success = false;
      r.message = first_error_line(err);
      if (r.message.empty()) r.message = "no result in " + log + ".out (see " + log + ".err)";
    }
    if (fs::exists(dir + "/export/model.json")) {
      try {
        r.total_mass_kg = json::parse(read_file(dir + "/export/model.json")).value("total_mass_kg", 0.0);
      } catch (const std::exception&) {
      }
    }
    sum.subjects.push_back(r);
  }
  write_file_atomic(o.out_dir + "/batch.csv", sum.csv());
  write_file_atomic(o.out_dir + "/batch.json", sum.to_json().dump(2) + "\n");
  return sum;
}

BatchSummary run_batch_local(const std::vector<BatchEntry>& entries, const BatchOptions& o) {
  if (const std::string err = o.validate(); !err.empty()) throw InputError(err);
  ensure_directory(o.out_dir + "/logs");
  const int jobs = std::max(1, o.jobs);
  std::map<pid_t, size_t> running;
  size_t next = 0, done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto start = [&](size_t i) {
    const BatchEntry& e = entries[i];
    const std::string log = o.out_dir + "/logs/" + e.id;
    std::vector<std::string> args = {o.program, "run", e.subject, "-o", o.out_dir + "/" + e.id, "-q", "--json"};
    if (o.force) args.push_back("--force");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, (log + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, (log + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, o.program.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw InputError(o.program + ": cannot start (" + std::to_string(rc) + ") for subject " + e.id);
    running[pid] = i;
    std::cerr << "bodytwin: batch: started " << e.id << " (" << running.size() << " running)\n";
  };
  while (done < entries.size()) {
    while (next < entries.size() && static_cast<int>(running.size()) < jobs) start(next++);
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    ++done;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << "bodytwin: batch: [" << done << "/" << entries.size() << "] " << entries[it->second].id << " "
              << (WIFEXITED(status) && WEXITSTATUS(status) == 0 ? "ok" : "FAILED") << " after " << std::fixed
              << std::setprecision(1) << t << " s\n";
    running.erase(it);
  }
  return collect_batch(entries, o);
}

TaskResources task_resources(const std::vector<Step>& steps, const std::vector<BatchEntry>& entries) {
  TaskResources r;
  for (const auto& e : entries) {
    SubjectFile subj;
    try {
      subj = load_subject_file(e.subject);
    } catch (const Error&) {
      continue;  // that task fails with this message in its own log
    }
    TaskResources t;
    for (const auto& s : steps) {
      if (s.wanted && !s.wanted(subj)) continue;
      t.cpus = std::max(t.cpus, s.cpus);
      t.mem_mb = std::max(t.mem_mb, s.mem_mb);
      t.minutes += s.minutes;
    }
    r.cpus = std::max(r.cpus, t.cpus);
    r.mem_mb = std::max(r.mem_mb, t.mem_mb);
    r.minutes = std::max(r.minutes, t.minutes);
  }
  return r;
}

std::string slurm_script(const std::vector<BatchEntry>& entries, const BatchOptions& o, const TaskResources& r) {
  const std::string out = fs::absolute(o.out_dir).lexically_normal().string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by `bodytwin batch --slurm`: one array task per subject (line\n"
    << "# SLURM_ARRAY_TASK_ID + 1 of subjects.tsv: id<TAB>subject file).\n"
    << "# Resources: the most CPUs and memory any active step needs, the sum of\n"
    << "# the steps' time limits (apps/pipeline/steps.cpp).\n"
    << "#SBATCH --job-name=bodytwin-batch\n"
    << "#SBATCH --array=0-" << entries.size() - 1 << (o.jobs > 0 ? "%" + std::to_string(o.jobs) : "") << "\n"
    << "#SBATCH --cpus-per-task=" << r.cpus << "\n"
    << "#SBATCH --mem=" << r.mem_mb << "M\n"
    << "#SBATCH --time=" << r.minutes << "\n"
    << "#SBATCH --output=" << out << "/logs/slurm-%A_%a.log\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  s << "set -euo pipefail\n"
    << "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shell_quote(out + "/slurm/subjects.tsv") << ")\n"
    << "id=${line%%$'\\t'*}\n"
    << "subject=${line#*$'\\t'}\n"
    << "exec " << shell_quote(o.program) << " run \"$subject\" -o " << shell_quote(out) << "/\"$id\" -q --json"
    << (o.force ? " --force" : "") << " >" << shell_quote(out + "/logs") << "/\"$id\".out 2>"
    << shell_quote(out + "/logs") << "/\"$id\".err\n";
  return s.str();
}

std::string submit_slurm(const std::vector<BatchEntry>& entries, const BatchOptions& o, const TaskResources& r) {
  if (const std::string err = o.validate(); !err.empty()) throw InputError(err);
  ensure_directory(o.out_dir + "/logs");
  std::string tsv;
  for (const auto& e : entries) tsv += e.id + "\t" + e.subject + "\n";
  write_file_atomic(o.out_dir + "/slurm/subjects.tsv", tsv);
  const std::string job = o.out_dir + "/slurm/job.sh";
  write_file_atomic(job, slurm_script(entries, o, r));
  const std::string reply = o.out_dir + "/slurm/sbatch.out";
  const std::string cmd = "sbatch --parsable" + std::string(o.wait ? " --wait" : "") + " " + shell_quote(job) + " >" +
                          shell_quote(reply) + " 2>&1 </dev/null";
  const int rc = std::system(cmd.c_str());
  std::string text = fs::exists(reply) ? read_file(reply) : "";
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::string id = text.substr(0, text.find_first_of(";\n"));
  // With --wait, sbatch's exit code is the array's worst task exit code: a
  // failed subject is reported in the summary, not as a submission error.
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("sbatch " + job + " failed (exit " + std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1) +
                     "): " + (text.empty() ? "no reply; is Slurm configured (SLURM_CONF)?" : text));
  return id;
}

}  // namespace bodytwin::pipeline
