// Black-box tests of `bodytwin model ...`: exit codes, output and errors.
#include <gtest/gtest.h>

#include <cstdlib>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tests/support/cli_run.hpp"

using bodytwin::testing::run_bodytwin;
using bodytwin::testing::scratch_dir;

TEST(CliModel, TemplateThenInfoJson) {
  const std::string dir = scratch_dir("cli_model");
  const auto w = run_bodytwin("model template -o '" + dir + "/t.urdf' --stature 1.80 --mass 80");
  ASSERT_EQ(w.exit_code, 0) << w.err;
  const auto r = run_bodytwin("model info '" + dir + "/t.urdf' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["nv"], 39);
  EXPECT_NEAR(j["total_mass_kg"].get<double>(), 80.0, 1e-9);
  EXPECT_EQ(j["dof_names"][6], "lumbar_flexion");
  EXPECT_EQ(j["segments"].size(), 16u);
  const auto text = run_bodytwin("model info '" + dir + "/t.urdf'");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("DoFs: 39 (36 rotational, 3 translational)"), std::string::npos) << text.out;
}

TEST(CliModel, HelpShowsAnExample) {
  for (const char* cmd : {"model info --help", "model template --help"}) {
    const auto r = run_bodytwin(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Example"), std::string::npos) << cmd;
  }
}

TEST(CliModel, ErrorsAreOneLineAndNonZero) {
  const std::string dir = scratch_dir("cli_model_err");
  {
    std::ofstream(dir + "/bad.urdf") << "<robot name='x'><link name='a'>";
    const auto r = run_bodytwin("model info '" + dir + "/bad.urdf'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("bodytwin: error: " + dir + "/bad.urdf: not well-formed XML"), std::string::npos) << r.err;
  }
  {
    const auto r = run_bodytwin("model info '" + dir + "/missing.urdf'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("missing.urdf"), std::string::npos) << r.err;
  }
  {
    // An output that a rename would swap out (here a FIFO; /dev/null and
    // /dev/stdout alike): refused, and the FIFO is still there.
    std::filesystem::remove(dir + "/pipe.urdf");
    ASSERT_EQ(std::system(("mkfifo '" + dir + "/pipe.urdf'").c_str()), 0);
    const auto r = run_bodytwin("model template -o '" + dir + "/pipe.urdf'");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("pipe.urdf: the output is a FIFO, which bodytwin does not replace"), std::string::npos)
        << r.err;
    EXPECT_TRUE(std::filesystem::is_fifo(dir + "/pipe.urdf"));
  }
  {
    const auto r = run_bodytwin("model template -o '" + dir + "/x.urdf' --frobnicate");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
  }
  {
    const auto r = run_bodytwin("model template -o '" + dir + "/x.urdf' --mass -4");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find("mass"), std::string::npos) << r.err;
  }
  {
    const auto r = run_bodytwin("model template -o '" + dir + "/x.urdf' --sex other");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("sex 'other'"), std::string::npos) << r.err;
  }
}
