// Black-box tests of `bodytwin muscle eval|plot|set`.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "model/muscle_set.hpp"
#include "model/torque_muscle_data.hpp"
#include "model/urdf.hpp"

namespace {

struct CliRun {
  int code = -1;
  std::string out;  // stdout and stderr
};

CliRun run(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(BODYTWIN_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(CmdMuscle, EvalPrintsTheTorqueAndItsParts) {
  const CliRun r =
      run("muscle eval --set anderson2007 --muscle hip_extension --mass 80 --height 1.8 --q 0.9 --qdot -2 "
          "--activation 0.5");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const bodytwin::TorqueMuscle m(bodytwin::muscle_from_data_set("anderson2007", "hip_extension", 80, 1.8));
  const bodytwin::TorqueMuscleEval e = m.evaluate(0.9, -2, 0.5);
  EXPECT_NEAR(j["joint_torque"].get<double>(), e.joint_torque, 1e-9);
  EXPECT_NEAR(j["tau_iso"].get<double>(), 0.161 * 80 * 1.8 * 9.81, 1e-9);
  EXPECT_NEAR(j["omega_max"].get<double>(), m.params().omega_max, 1e-12);
  const double tau_iso = j["tau_iso"], ta = j["ta"], tv = j["tv"], tp = j["tp"], wn = j["omega_norm"];
  EXPECT_NEAR(j["joint_torque"].get<double>(), -tau_iso * (0.5 * ta * tv + tp * (1 - 0.1 * wn)), 1e-9);
  EXPECT_LT(j["joint_torque"].get<double>(), 0);  // an extensor, in Anderson's flexion-positive angle
}

TEST(CmdMuscle, EvalHonoursSignsOffsetAndInverse) {
  const CliRun a = run("muscle eval --muscle knee_flexion --q 0.6 --qdot 1 --activation 0.7");
  const CliRun b =
      run("muscle eval --muscle knee_flexion --q -0.4 --qdot -1 --activation 0.7 --offset 0.2 --angle-sign -1 "
          "--torque-sign -1 --torque -12");
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  // θf = −(−0.4 − 0.2) = 0.6 and ωf = −(−1) = 1: the same fiber state, opposite torque.
  EXPECT_NEAR(jb["fiber_torque"].get<double>(), ja["fiber_torque"].get<double>(), 1e-9);
  EXPECT_NEAR(jb["joint_torque"].get<double>(), -ja["joint_torque"].get<double>(), 1e-9);
  EXPECT_TRUE(jb["inverse"]["valid"].get<bool>());
  EXPECT_TRUE(jb["inverse"]["feasible"].get<bool>());  // an activation in [0, 1], which --activation accepts
  const double act = jb["inverse"]["activation"];
  const CliRun c =
      run("muscle eval --muscle knee_flexion --q -0.4 --qdot -1 --offset 0.2 --angle-sign -1 --torque-sign -1 "
          "--activation " +
          std::to_string(act));
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_NEAR(nlohmann::json::parse(c.out)["joint_torque"].get<double>(), -12.0, 1e-4);
}

TEST(CmdMuscle, BadInputGivesOneLineErrors) {
  CliRun r = run("muscle eval --set anderson2007 --muscle elbow_flexion --q 0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bodytwin: error: --muscle: set 'anderson2007' has no muscle 'elbow_flexion'"),
            std::string::npos)
      << r.out;
  r = run("muscle eval --muscle hip_extension --mass -3 --q 0");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bodytwin: error: --mass: subject mass must be positive [kg]"), std::string::npos) << r.out;
  // The same check as `muscle set` (FullBodyMuscleOptions), also for data sets that ignore the subject.
  r = run("muscle plot --set gymnast --muscle knee_extension --height 0 -o " + std::string(BODYTWIN_TEST_TMP) +
          "/no.svg");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bodytwin: error: --height: subject height must be positive [m]"), std::string::npos) << r.out;
  r = run("muscle set --mass 0 -o " + std::string(BODYTWIN_TEST_TMP) + "/no.json");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("bodytwin: error: --mass: subject mass must be positive [kg]"), std::string::npos) << r.out;
  r = run("muscle eval --muscle hip_extension --q 0 --torque-sign 2");
  EXPECT_NE(r.code, 0);
  // Not-a-number states and activations outside [0, 1] gave null or nonsense torques with exit 0.
  for (const char* args : {"--q nan", "--q 0 --qdot inf", "--q 0 --torque nan"}) {
    r = run(std::string("muscle eval --muscle hip_extension ") + args);
    EXPECT_EQ(r.code, 1) << args;
    EXPECT_NE(r.out.find("give a finite number"), std::string::npos) << args << ": " << r.out;
  }
  for (const char* a : {"2", "-1"}) {
    r = run(std::string("muscle eval --muscle hip_extension --q 0 --activation ") + a);
    EXPECT_EQ(r.code, 1) << a;
    EXPECT_NE(r.out.find("bodytwin: error: --activation: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("is outside [0, 1]"), std::string::npos) << r.out;
  }
}

TEST(CmdMuscle, SetWritesTheFullBodySetAndPlotWritesSvg) {
  const std::string dir = BODYTWIN_TEST_TMP;
  const std::string json = dir + "/cli.muscles.json";
  CliRun r = run("muscle set --mass 81.68 --height 1.73 -o " + json);
  ASSERT_EQ(r.code, 0) << r.out;
  const bodytwin::MuscleSet set = bodytwin::load_muscle_set(json);
  EXPECT_EQ(set.size(), 66);
  EXPECT_DOUBLE_EQ(set.subject_mass, 81.68);
  r = run("muscle eval --from " + json + " --muscle ankle_flexion_l.extensor --q 0.3");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_LT(nlohmann::json::parse(r.out)["joint_torque"].get<double>(), 0);
  const std::string svg = dir + "/knee.svg";
  r = run("muscle plot --set gymnast --muscle knee_extension -o " + svg);
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(svg);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str().rfind("<svg", 0), 0u);
  EXPECT_NE(ss.str().find("torque-velocity"), std::string::npos);
  EXPECT_NE(ss.str().find("</svg>"), std::string::npos);
  // Next to a URDF: MODEL.muscles.json, DoFs checked against the model.
  const std::string urdf = dir + "/cli_model.urdf";
  ASSERT_EQ(run("model template -o " + urdf).code, 0);
  r = run("muscle set --height 1.75 --urdf " + urdf);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(bodytwin::load_muscle_set(dir + "/cli_model.muscles.json").size(), 66);
}

TEST(CmdMuscle, SetForAUrdfTakesTheModelsMassAndNeedsTheHeight) {
  const std::string dir = BODYTWIN_TEST_TMP;
  const std::string urdf = dir + "/cli_heavy.urdf", json = dir + "/cli_heavy.muscles.json";
  ASSERT_EQ(run("model template --mass 92.5 --stature 1.9 -o " + urdf).code, 0);
  const double model_mass = bodytwin::load_urdf(urdf).total_mass();
  ASSERT_NEAR(model_mass, 92.5, 1e-6);
  // A URDF does not record stature: refused, saying what to pass.
  CliRun r = run("muscle set --urdf " + urdf);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line: " << r.out;
  EXPECT_EQ(r.out.rfind("bodytwin: error: muscle set: --urdf " + urdf, 0), 0u) << r.out;
  EXPECT_NE(r.out.find("pass --height M"), std::string::npos) << r.out;
  // The mass is the model's, and the muscles are scaled to it (not to 75 kg).
  r = run("muscle set --height 1.9 --urdf " + urdf);
  ASSERT_EQ(r.code, 0) << r.out;
  const bodytwin::MuscleSet set = bodytwin::load_muscle_set(json);
  EXPECT_DOUBLE_EQ(set.subject_mass, model_mass);
  EXPECT_DOUBLE_EQ(set.subject_height, 1.9);
  bodytwin::FullBodyMuscleOptions expected_subject;
  expected_subject.mass_kg = model_mass;
  expected_subject.height_m = 1.9;
  const bodytwin::MuscleSet expected = bodytwin::fullbody_muscle_set(expected_subject);
  ASSERT_EQ(set.size(), expected.size());
  for (int i = 0; i < set.size(); ++i)
    EXPECT_DOUBLE_EQ(set.muscles[i].params().tau_iso, expected.muscles[i].params().tau_iso) << set.muscles[i].name();
  // --mass overrides the model's.
  r = run("muscle set --mass 70 --height 1.9 --urdf " + urdf);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_DOUBLE_EQ(bodytwin::load_muscle_set(json).subject_mass, 70);
}

}  // namespace
