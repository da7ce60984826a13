// Black-box tests of `bodytwin model dynamics`.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "model/aba.hpp"
#include "model/fullbody_template.hpp"
#include "model/rnea.hpp"
#include "model/urdf.hpp"

namespace bodytwin {
namespace {

struct CliResult {
  int status;
  std::string out;
};

CliResult run(const std::string& args) {
  const std::string cmd = std::string(BODYTWIN_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  size_t k;
  while ((k = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, k);
  const int rc = pclose(p);
  return {WEXITSTATUS(rc), out};
}

std::string csv(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
  return s.str();
}

class CmdModelDynamics : public ::testing::Test {
 protected:
  void SetUp() override {
    path = std::string(BODYTWIN_TEST_TMP) + "/dynamics_template.urdf";
    save_urdf(model, path);
    for (int i = 0; i < 39; ++i) {
      q[i] = 0.02 * (i % 7) - 0.05;
      qd[i] = 0.1 * std::sin(i);
      qdd[i] = 0.3 * std::cos(i);
    }
  }
  Model model = fullbody_template();
  std::string path;
  Eigen::VectorXd q{39}, qd{39}, qdd{39};
};

TEST_F(CmdModelDynamics, InverseDynamicsPrintsTheLibraryTorques) {
  const CliResult r = run("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd) + " --qddot " + csv(qdd));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["dof_names"].size(), 39u);
  EXPECT_EQ(j["dof_names"][0], "root_tx");
  Data data(model);
  const Eigen::VectorXd tau = rnea(model, data, q, qd, qdd);
  ASSERT_EQ(j["tau"].size(), 39u);
  for (int i = 0; i < 39; ++i) EXPECT_NEAR(j["tau"][i].get<double>(), tau[i], 1e-9 * (1 + std::abs(tau[i])));
}

TEST_F(CmdModelDynamics, ForwardDynamicsInvertsInverseDynamics) {
  Data data(model);
  const Eigen::VectorXd tau = rnea(model, data, q, qd, qdd);
  const CliResult r = run("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd) + " --tau " + csv(tau));
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["qddot"].size(), 39u);
  for (int i = 0; i < 39; ++i) EXPECT_NEAR(j["qddot"][i].get<double>(), qdd[i], 1e-8);
}

TEST_F(CmdModelDynamics, WrongLengthNamesTheOptionAndTheDofCount) {
  const CliResult r = run("model dynamics " + path + " --q 0,0 --qdot " + csv(qd) + " --qddot " + csv(qdd));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("bodytwin: error: --q: 2 values given"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("39 DoFs"), std::string::npos) << r.out;
}

TEST_F(CmdModelDynamics, NeedsExactlyOneOfQddotAndTau) {
  const CliResult none = run("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd));
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.out.find("exactly one of --qddot"), std::string::npos) << none.out;
  const CliResult both = run("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd) + " --qddot " + csv(qdd) +
                       " --tau " + csv(qdd));
  EXPECT_NE(both.status, 0);
  const CliResult bad = run("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd) + " --tau 1,x");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("--tau: 'x' is not a finite number"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace bodytwin
