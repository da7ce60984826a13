// The documented inverse-dynamics CSV (identify/inverse_dynamics_fit.hpp):
// the file's directions and zero map onto flexion-positive q as for a
// dynamometer channel, q = angle_sign·angle − angle_offset.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "identify/inverse_dynamics_fit.hpp"

namespace bodytwin::identify {
namespace {

/// 30 rows of a knee swing from 0.2 to 1.0 rad [SI units].
std::string write_trial(const std::string& name) {
  const std::string path = std::string(BODYTWIN_TEST_TMP) + "/" + name;
  std::ofstream f(path);
  f.precision(17);
  f << "time,q_knee_flexion_r,qdot_knee_flexion_r,tau_knee_flexion_r\n";
  for (int i = 0; i < 30; ++i)
    f << 0.01 * i << "," << 0.2 + 0.8 * i / 29.0 << "," << 0.8 / 0.29 << "," << 10 + i << "\n";
  return path;
}

TEST(InverseDynamicsCsv, SignAndOffsetMapTheFileAngleOntoQ) {
  const std::string path = write_trial("id_offset.csv");
  MotionColumns mc;
  mc.angle_sign = -1;
  mc.torque_sign = -1;
  mc.angle_offset = 0.5;
  const MotionTrial t = read_inverse_dynamics_csv(path, "knee_flexion_r", mc);
  ASSERT_EQ(t.q.rows(), 30);
  for (int i = 0; i < 30; ++i) {
    EXPECT_NEAR(t.q(i, 0), -(0.2 + 0.8 * i / 29.0) - 0.5, 1e-12) << i;
    EXPECT_NEAR(t.qdot(i, 0), -0.8 / 0.29, 1e-12) << i;  // an offset does not change the velocity
    EXPECT_NEAR(t.tau(i, 0), -(10.0 + i), 1e-12) << i;
  }
}

TEST(InverseDynamicsCsv, NonFiniteOffsetNamesTheFile) {
  const std::string path = write_trial("id_offset_nan.csv");
  MotionColumns mc;
  mc.angle_offset = std::nan("");
  try {
    read_inverse_dynamics_csv(path, "knee_flexion_r", mc);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("offset"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bodytwin::identify
