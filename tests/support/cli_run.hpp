#pragma once
// Black-box runs of the `bodytwin` program for CLI tests: exit code, stdout
// and stderr captured separately.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace bodytwin::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
  /// Number of non-empty lines on stderr (errors must be one line).
  int err_lines() const {
    std::istringstream s(err);
    int n = 0;
    for (std::string l; std::getline(s, l);) n += !l.empty();
    return n;
  }
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs `BODYTWIN_EXE <args>` through the shell (quote arguments yourself).
inline CliResult run_bodytwin(const std::string& args) {
  static int counter = 0;
  const std::string base =
      std::string(BODYTWIN_TEST_TMP) + "/cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string cmd =
      std::string("'") + BODYTWIN_EXE + "' " + args + " >'" + base + ".out' 2>'" + base + ".err' </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

/// A fresh scratch directory under BODYTWIN_TEST_TMP.
inline std::string scratch_dir(const std::string& name) {
  const std::string d = std::string(BODYTWIN_TEST_TMP) + "/" + name + "_" + std::to_string(::getpid());
  std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str());
  return d;
}

/// A scratch subject folder as the scaling step leaves it for the lifting2017
/// subject (1.73 m, 81.68 kg; data/lifting2017): model.urdf (the 39-DoF
/// template) and muscles.json (its 66 torque muscles). Failures of the two
/// commands are reported as test failures.
inline std::string lifting2017_subject_dir(const std::string& name) {
  const std::string dir = scratch_dir(name);
  const CliResult m = run_bodytwin("model template -o '" + dir + "/model.urdf' --stature 1.73 --mass 81.68");
  EXPECT_EQ(m.exit_code, 0) << m.err;
  const CliResult s = run_bodytwin("muscle set --mass 81.68 --height 1.73 -o '" + dir + "/muscles.json'");
  EXPECT_EQ(s.exit_code, 0) << s.err;
  return dir;
}

}  // namespace bodytwin::testing
