// Reading dynamometer sessions (C3D analog channels, CSV) and their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>

#include "core/error.hpp"
#include "identify/dynamometer_session.hpp"

namespace bodytwin::identify {
namespace {

const std::string kS35 = std::string(BODYTWIN_DATA_DIR) + "/dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d";
constexpr double kPi = 3.14159265358979323846;

std::string write_csv(const std::string& name, const std::string& header, int rows, double (*angle)(double),
                      double (*torque)(double), double rate = 100) {
  const std::string path = std::string(BODYTWIN_TEST_TMP) + "/" + name;
  std::ofstream f(path);
  f << header << "\n";
  for (int i = 0; i < rows; ++i) {
    const double t = i / rate;
    f << t << "," << angle(t) << "," << torque(t) << "\n";
  }
  return path;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

double sweep_deg(double t) { return 45.0 + 40.0 * std::sin(2 * kPi * 0.25 * t); }
double torque_nm(double t) { return 50.0 * std::cos(2 * kPi * 0.25 * t); }
double constant_deg(double) { return 30.0; }

TEST(DynamometerInput, ReadsCsvColumnsInDegreesAndNewtonMetres) {
  const std::string path = write_csv("dyn_ok.csv", "time,knee angle,moment", 800, sweep_deg, torque_nm);
  DynamometerChannels ch;
  ch.angle = "knee angle";
  ch.torque = "moment";
  ch.resample_hz = 0;
  ch.filter_hz = 0;
  const DynamometerSession s = read_dynamometer_session(path, ch);
  ASSERT_EQ(s.q.size(), 800);
  EXPECT_NEAR(s.rate_hz, 100.0, 1e-9);
  EXPECT_NEAR(s.q[0], 45.0 * kPi / 180, 1e-6);
  EXPECT_NEAR(s.tau[0], 50.0, 1e-9);
  // Central differences of 40°·sin(πt/2): 40·π/2 °/s at t = 0 (one-sided there), check t = 2 s.
  EXPECT_NEAR(s.qdot[200], -40.0 * kPi / 180 * kPi / 2, 0.01);
}

TEST(DynamometerInput, SignsOffsetAndResampling) {
  const std::string path = write_csv("dyn_sign.csv", "time,Angle,Torque", 1000, sweep_deg, torque_nm, 1000);
  DynamometerChannels ch;
  ch.angle_sign = -1;
  ch.angle_offset = -kPi / 2;  // q = 90° − angle
  ch.torque_sign = -1;
  ch.resample_hz = 100;
  const DynamometerSession s = read_dynamometer_session(path, ch);
  EXPECT_EQ(s.q.size(), 100);
  EXPECT_NEAR(s.rate_hz, 100.0, 1e-9);
  EXPECT_NEAR(s.q[10], (90.0 - sweep_deg(0.01 * 10)) * kPi / 180, 2e-3);
  EXPECT_NEAR(s.tau[10], -torque_nm(0.1), 0.5);
}

TEST(DynamometerInput, MissingC3dChannelNamesFileAndChannels) {
  DynamometerChannels ch;
  ch.torque = "Moment";
  const std::string m = message_of([&] { read_dynamometer_session(kS35, ch); });
  EXPECT_NE(m.find("s35_MegaIsokinetic_EMG_Angle_Torque.c3d"), std::string::npos) << m;
  EXPECT_NE(m.find("'Moment'"), std::string::npos) << m;
  EXPECT_NE(m.find("Torque"), std::string::npos) << m;  // lists what is there
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(DynamometerInput, MissingCsvColumn) {
  const std::string path = write_csv("dyn_cols.csv", "time,angle_deg,torque_Nm", 200, sweep_deg, torque_nm);
  const std::string m = message_of([&] { read_dynamometer_session(path); });
  EXPECT_NE(m.find("dyn_cols.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("no column 'Angle'"), std::string::npos) << m;
  EXPECT_NE(m.find("angle_deg"), std::string::npos) << m;
}

TEST(DynamometerInput, ConstantAngleIsRejected) {
  const std::string path = write_csv("dyn_const.csv", "time,Angle,Torque", 500, constant_deg, torque_nm);
  const std::string m = message_of([&] { read_dynamometer_session(path); });
  EXPECT_NE(m.find("dyn_const.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("'Angle' is constant"), std::string::npos) << m;
}

TEST(DynamometerInput, ATimeColumnThatDoesNotIncreaseIsRejected) {
  // rate = inf writes t = 0 on every row: the fit used to loop forever on an infinite rate.
  const std::string path = write_csv("dyn_time0.csv", "time,Angle,Torque", 300, sweep_deg, torque_nm, INFINITY);
  const std::string m = message_of([&] { read_dynamometer_session(path); });
  EXPECT_NE(m.find("dyn_time0.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("column 'time' does not increase"), std::string::npos) << m;
}

TEST(DynamometerInput, TooFewSamplesIsRejected) {
  const std::string path = write_csv("dyn_short.csv", "time,Angle,Torque", 20, sweep_deg, torque_nm);
  const std::string m = message_of([&] { read_dynamometer_session(path); });
  EXPECT_NE(m.find("dyn_short.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("only 20 samples"), std::string::npos) << m;
}

TEST(DynamometerInput, BadUnitAndBadCellAreRejected) {
  const std::string path = write_csv("dyn_unit.csv", "time,Angle,Torque", 200, sweep_deg, torque_nm);
  DynamometerChannels ch;
  ch.torque_unit = "lbft";
  EXPECT_NE(message_of([&] { read_dynamometer_session(path, ch); }).find("unknown torque unit 'lbft'"),
            std::string::npos);
  const std::string bad = std::string(BODYTWIN_TEST_TMP) + "/dyn_cell.csv";
  std::ofstream(bad) << "time,Angle,Torque\n0,1,2\n0.01,x,3\n";
  const std::string m = message_of([&] { read_dynamometer_session(bad); });
  EXPECT_NE(m.find("line 3"), std::string::npos) << m;
  EXPECT_NE(m.find("'Angle'"), std::string::npos) << m;
}

TEST(DynamometerInput, SessionWithoutMovementHasNoRepetitions) {
  // Moves, but slower than min_speed everywhere and without contractions.
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(500, 0.0, 0.2), tau = Eigen::VectorXd::Zero(500);
  const DynamometerSession s = make_dynamometer_session("slow", 100, q, tau);
  const std::string m = message_of([&] { segment_repetitions(s); });
  EXPECT_NE(m.find("slow: no repetition"), std::string::npos) << m;
}

}  // namespace
}  // namespace bodytwin::identify
