// Black-box tests of what every command shares: the command list, --help and
// --version (exit 0, on stdout), and usage errors found while parsing the
// command line (unknown or missing option, bad value, missing file), which are
// one line "bodytwin: error: ..." naming the command's help, exit code 1.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli_run.hpp"

namespace {

using bodytwin::testing::run_bodytwin;
using bodytwin::testing::scratch_dir;

/// The line of the `bodytwin --help` command list that describes `command`.
std::string listing_line(const std::string& help, const std::string& command) {
  std::istringstream lines(help);
  for (std::string l; std::getline(lines, l);)
    if (l.rfind("  " + command + " ", 0) == 0) return l;
  return "";
}

TEST(CliUsage, CommandListDescribesEveryTaskAndDataSource) {
  const auto r = run_bodytwin("--help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string exo = listing_line(r.out, "optimize-exo");
  EXPECT_NE(exo.find("lifting"), std::string::npos) << r.out;
  EXPECT_NE(exo.find("walking"), std::string::npos) << exo;
  const std::string identify = listing_line(r.out, "identify-muscles");
  EXPECT_NE(identify.find("dynamometer"), std::string::npos) << r.out;
  EXPECT_NE(identify.find("inverse-dynamics"), std::string::npos) << identify;
}

TEST(CliUsage, CommandListFollowsTheOneOrderWithoutTheHiddenHelperStep) {
  const auto r = run_bodytwin("--help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t previous = 0;
  for (const char* command : {"model", "scale", "inspect", "convert", "joint-centre", "muscle", "run", "batch",
                              "identify-muscles", "mri-inertia", "ocp", "optimize-exo", "track-lifting"}) {
    std::size_t at = r.out.find("\n  " + std::string(command) + " ");
    if (at == std::string::npos) at = r.out.find("\n  " + std::string(command) + ",");  // listed with its aliases
    ASSERT_NE(at, std::string::npos) << command << " is not listed:\n" << r.out;
    EXPECT_GT(at, previous) << command << " is out of order:\n" << r.out;
    previous = at;
  }
  EXPECT_EQ(r.out.find("pipeline-mri-step"), std::string::npos) << "the helper's hidden step is not a bodytwin command";
}

TEST(CliUsage, HelpAndVersionGoToStdoutWithExitCodeZero) {
  for (const std::string& args : {"--help", "run --help", "model --help", "model info --help", "muscle set -h"}) {
    const auto r = run_bodytwin(args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
    EXPECT_NE(r.out.find("Usage: bodytwin"), std::string::npos) << args << ": " << r.out;
    EXPECT_TRUE(r.err.empty()) << args << ": " << r.err;
  }
  const auto v = run_bodytwin("--version");
  EXPECT_EQ(v.exit_code, 0) << v.err;
  EXPECT_EQ(v.out.rfind("bodytwin ", 0), 0u) << v.out;
  EXPECT_TRUE(v.err.empty()) << v.err;
}

TEST(CliUsage, ParseErrorsAreOneLineWithExitCodeOne) {
  const std::string dir = scratch_dir("cli_usage");
  struct Case {
    std::string args, message, command;
  };
  const std::vector<Case> cases = {
      {"model info '" + dir + "/arm.urdf'", "File does not exist: " + dir + "/arm.urdf", "bodytwin model info"},
      {"muscle set --urdf '" + dir + "/arm.urdf'", "--urdf: File does not exist", "bodytwin muscle set"},
      {"model template -o '" + dir + "/x.urdf' --frobnicate", "--frobnicate", "bodytwin model template"},
      {"model template -o '" + dir + "/x.urdf' --mass abc", "--mass = abc", "bodytwin model template"},
      {"run '" + std::string(BODYTWIN_DATA_DIR) + "/sample_subject/subject.yaml'", "--output-dir is required",
       "bodytwin run"},
      {"optimize-exo --task swim", "--task: swim not in {lifting,walking}", "bodytwin optimize-exo"},
      {"model", "A subcommand is required", "bodytwin model"},
      {"", "A subcommand is required", "bodytwin"},
  };
  for (const auto& c : cases) {
    const auto r = run_bodytwin(c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args << ": " << r.err;
    EXPECT_EQ(r.err_lines(), 1) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind("bodytwin: error: ", 0), 0u) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find("(see '" + c.command + " --help')"), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << ": " << r.out;
  }
}

}  // namespace
