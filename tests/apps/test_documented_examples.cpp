// The examples users copy: every command line in the README's quick start and
// in each command's --help names only files that exist, either shipped under
// data/ or written under out/ by another documented example (an -o target, a
// convert output, or the muscles file `muscle set --urdf` writes beside the
// model). The quick start then runs, command by command, on the shipped data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_run.hpp"

namespace fs = std::filesystem;
using bodytwin::testing::run_bodytwin;
using bodytwin::testing::scratch_dir;
using bodytwin::testing::slurp;

namespace {

const std::string kRepo = std::string(BODYTWIN_DATA_DIR) + "/..";

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream in(line);
  for (std::string t; in >> t;) {
    if (t[0] == '#' || t[0] == '(') break;  // a comment after the command
    w.push_back(t);
  }
  return w;
}

/// Command lines starting with "bodytwin " in `text`, continuation lines ("\") joined.
std::vector<std::string> command_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string joined;
  for (std::string line; std::getline(in, line);) {
    const auto start = line.find_first_not_of(' ');
    if (start == std::string::npos) continue;
    line = line.substr(start);
    if (joined.empty() && line.rfind("bodytwin ", 0) != 0) continue;
    const bool more = !line.empty() && line.back() == '\\';
    joined += (joined.empty() ? "" : " ") + (more ? line.substr(0, line.size() - 1) : line);
    if (!more) out.push_back(joined), joined.clear();
  }
  return out;
}

/// The subcommand names a help text lists under "Subcommands:".
std::vector<std::string> subcommands(const std::string& help) {
  std::vector<std::string> names;
  const auto at = help.find("Subcommands:\n");
  if (at == std::string::npos) return names;
  std::istringstream in(help.substr(at + 13));
  for (std::string line; std::getline(in, line) && !line.empty();) {
    std::string name = words(line).at(0);
    if (name.back() == ',') name.pop_back();
    names.push_back(name);
  }
  return names;
}

/// Every command's help text, subcommands included ("model info", ...).
std::vector<std::string> all_help_texts() {
  std::vector<std::string> texts;
  for (const auto& c : subcommands(run_bodytwin("--help").out)) {
    const std::string help = run_bodytwin(c + " --help").out;
    texts.push_back(help);
    for (const auto& s : subcommands(help)) texts.push_back(run_bodytwin(c + " " + s + " --help").out);
  }
  return texts;
}

/// The README's quick-start commands.
std::vector<std::string> quick_start() {
  const std::string readme = slurp(kRepo + "/README.md");
  const auto section = readme.find("## Quick start");
  const auto block = readme.find("```sh\n", section);
  const auto end = readme.find("```\n", block + 6);
  EXPECT_NE(section, std::string::npos);
  return command_lines(readme.substr(block + 6, end - block - 6));
}

bool looks_like_path(const std::string& t) {
  if (t[0] == '-' || t.find(',') != std::string::npos || t.find(':') != std::string::npos) return false;
  if (t.find('/') != std::string::npos) return true;
  for (const char* ext : {".c3d", ".trc", ".csv", ".yaml", ".urdf", ".json", ".mot", ".sto", ".nii", ".gz"})
    if (t.size() > std::string(ext).size() &&
        t.compare(t.size() - std::string(ext).size(), std::string::npos, ext) == 0)
      return true;
  return false;
}

/// The files or folders an example writes.
std::vector<std::string> outputs_of(const std::vector<std::string>& w) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    if (w[i] == "-o" || w[i] == "--output") out.push_back(w[i + 1]);
    if (w[i] == "--urdf" && w[1] == "muscle") out.push_back(w[i + 1].substr(0, w[i + 1].size() - 5) + ".muscles.json");
  }
  if (w.size() > 3 && w[1] == "convert") out.push_back(w[3]);
  return out;
}

}  // namespace

TEST(DocumentedExamples, NameOnlyShippedFilesOrFilesAnotherExampleWrites) {
  std::vector<std::vector<std::string>> examples;
  for (const auto& text : all_help_texts())
    for (const auto& line : command_lines(text)) examples.push_back(words(line));
  const auto readme = quick_start();
  ASSERT_GE(readme.size(), 5u);
  for (const auto& line : readme) examples.push_back(words(line));
  ASSERT_GE(examples.size(), 30u);  // every command documents at least one example
  std::set<std::string> written;
  for (const auto& w : examples)
    for (const auto& o : outputs_of(w)) written.insert(o);
  const auto is_written = [&](const std::string& path) {
    for (const auto& o : written)
      if (path == o || path.rfind(o + "/", 0) == 0) return true;
    return false;
  };
  for (const auto& w : examples) {
    const auto outs = outputs_of(w);
    std::string line;
    for (const auto& t : w) line += t + " ";
    for (std::size_t i = 2; i < w.size(); ++i) {
      const std::string& t = w[i];
      if (!looks_like_path(t) || std::find(outs.begin(), outs.end(), t) != outs.end()) continue;
      EXPECT_TRUE(fs::exists(kRepo + "/" + t) || is_written(t)) << t << " in: " << line;
    }
  }
}

// The quick start on the shipped walking trial, as a user types it (from the
// repository root: here a scratch folder whose data/ is the shipped one). The
// exoskeleton prediction is left out: its walking solves take minutes under
// the sanitizers, and its inputs are checked above and by the OcpWalking tests.
// ik gets a frame range (ten frames of mid-stance) for the same reason; the
// full trial is what bench/results/ik.md reports.
TEST(DocumentedExamples, TheQuickStartRunsOnTheShippedData) {
  const std::string dir = scratch_dir("quick_start");
  fs::create_directory_symlink(fs::canonical(BODYTWIN_DATA_DIR), dir + "/data");
  for (std::string line : quick_start()) {
    if (line.rfind("bodytwin optimize-exo ", 0) == 0) continue;
    if (line.rfind("bodytwin ik ", 0) == 0) line += " --frames 585,595";
    const std::string cmd =
        "cd '" + dir + "' && '" + BODYTWIN_EXE + "' " + line.substr(9) + " > '" + dir + "/log' 2>&1 </dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << line << "\n" << slurp(dir + "/log");
  }
  for (const char* f : {"out/walking5/model.urdf", "out/walking5/ik/ik.mot", "out/walking5/id/id.sto",
                        "out/walking5/model.muscles.json"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
}
