// Black-box tests of `bodytwin model dynamics`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "model/aba.hpp"
#include "model/fullbody_template.hpp"
#include "model/rnea.hpp"
#include "model/urdf.hpp"
#include "tests/support/cli_run.hpp"

namespace bodytwin {
namespace {

using testing::run_bodytwin;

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
  const auto r =
      run_bodytwin("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd) + " --qddot " + csv(qdd));
  ASSERT_EQ(r.exit_code, 0) << r.err;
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
  const auto r =
      run_bodytwin("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd) + " --tau " + csv(tau));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["qddot"].size(), 39u);
  for (int i = 0; i < 39; ++i) EXPECT_NEAR(j["qddot"][i].get<double>(), qdd[i], 1e-8);
}

TEST_F(CmdModelDynamics, WrongLengthNamesTheOptionAndTheDofCount) {
  const auto r = run_bodytwin("model dynamics " + path + " --q 0,0 --qdot " + csv(qd) + " --qddot " + csv(qdd));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bodytwin: error: --q: 2 values given"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("39 DoFs"), std::string::npos) << r.err;
  EXPECT_EQ(r.err_lines(), 1);
}

TEST_F(CmdModelDynamics, NeedsExactlyOneOfQddotAndTau) {
  const auto none = run_bodytwin("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd));
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("exactly one of --qddot"), std::string::npos) << none.err;
  const auto both = run_bodytwin("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd) + " --qddot " +
                                 csv(qdd) + " --tau " + csv(qdd));
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_EQ(both.err_lines(), 1) << both.err;
  const auto bad = run_bodytwin("model dynamics " + path + " --q " + csv(q) + " --qdot " + csv(qd) + " --tau 1,x");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--tau: 'x' is not a finite number"), std::string::npos) << bad.err;
}

// A finite but huge state overflowed to an all-null tau with exit 0.
TEST_F(CmdModelDynamics, AStateWhoseDynamicsOverflowIsAnError) {
  const Eigen::VectorXd huge = Eigen::VectorXd::Constant(39, 1e308);  // finite, as parse_number_list requires
  for (const std::string& last : {" --qddot " + csv(qdd), " --tau " + csv(qdd)}) {
    const auto r = run_bodytwin("model dynamics " + path + " --q " + csv(huge) + " --qdot " + csv(qd) + last);
    EXPECT_EQ(r.exit_code, 1) << last;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    // Forward dynamics stops earlier, at ABA's singularity check (NaN articulated inertia).
    if (last.find("--qddot") != std::string::npos)
      EXPECT_NE(r.err.find("is not finite at this state"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

}  // namespace
}  // namespace bodytwin
