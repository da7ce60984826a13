// What `bodytwin` loads at start: only the MRI helper program (bodytwin-mri,
// apps/mri/) links OpenCV and PCL (and, through PCL, VTK and Qt), so every
// other command starts without them; mri-inertia is still listed and its help
// and errors are the helper's, in bodytwin's words.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "tests/support/cli_run.hpp"

namespace {

using bodytwin::testing::run_bodytwin;

const std::string kExe = BODYTWIN_EXE;

/// Runs `command` through the shell; returns its exit status and, in `out`, what it wrote on stdout and stderr.
int shell(const std::string& command, std::string& out) {
  const std::string file = std::string(BODYTWIN_TEST_TMP) + "/startup_" + std::to_string(::getpid()) + ".txt";
  const int status = std::system(("{ " + command + "; } >'" + file + "' 2>&1 </dev/null").c_str());
  out = bodytwin::testing::slurp(file);
  std::remove(file.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// What the dynamic loader reports opening for `bodytwin ARGS` (LD_DEBUG=files, on stderr).
std::string loaded_libraries(const std::string& args) {
  std::string out;
  shell("LD_DEBUG=files '" + kExe + "' " + args + " 2>&1 >/dev/null | grep 'file='", out);
  return out;
}

TEST(CliStartup, CommandsOtherThanMriLoadNoVisionLibraries) {
  for (const std::string args : {"--version", "--help", "inspect " BODYTWIN_DATA_DIR "/c3d/Gait.c3d"}) {
    const std::string libs = loaded_libraries(args);
    ASSERT_NE(libs.find("file="), std::string::npos) << "LD_DEBUG gave no list for " << args << ":\n" << libs;
    for (const char* heavy : {"libopencv", "libpcl", "libvtk", "libQt"})
      EXPECT_EQ(libs.find(heavy), std::string::npos) << args << " loads " << heavy;
  }
  // The same check sees them where they are linked: in the helper.
  std::string helper;
  const std::string dir = kExe.substr(0, kExe.rfind('/'));
  shell("LD_DEBUG=files '" + dir + "/bodytwin-mri' --version 2>&1 >/dev/null | grep 'file='", helper);
  EXPECT_NE(helper.find("libopencv"), std::string::npos) << helper.substr(0, 2000);
}

TEST(CliStartup, MriInertiaIsListedAndItsHelpAndErrorsComeFromTheHelper) {
  const auto list = run_bodytwin("--help");
  EXPECT_NE(list.out.find("mri-inertia"), std::string::npos) << list.out;
  const auto help = run_bodytwin("mri-inertia --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("Usage: bodytwin mri-inertia"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--labels"), std::string::npos) << help.out;
  const auto missing = run_bodytwin("mri-inertia -q --labels " BODYTWIN_DATA_DIR "/c3d/Gait.c3d");
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err_lines(), 1) << missing.err;
  EXPECT_NE(missing.err.find("bodytwin: error: --map is required"), std::string::npos) << missing.err;
}

TEST(CliStartup, AMissingHelperIsAOneLineErrorNamingIt) {
  std::string err;
  const int status = shell("BODYTWIN_HELPER_DIR=/nonexistent '" + kExe + "' mri-inertia --help", err);
  EXPECT_EQ(status, 1);
  EXPECT_EQ(err.find('\n'), err.size() - 1) << err;  // one line
  EXPECT_NE(err.find("bodytwin: error: /nonexistent/bodytwin-mri: cannot start the helper program"), std::string::npos)
      << err;
}

}  // namespace
