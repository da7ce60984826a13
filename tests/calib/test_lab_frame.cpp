// Lab-frame rotations (calib/lab_frame.hpp) and ground reactions as OpenSim
// external loads (calib/opensim_loads.hpp), on walking5.c3d (z-up lab, two
// AMTI plates; data/c3d/PROVENANCE.md).
#include <gtest/gtest.h>

#include <cmath>

#include "calib/c3d.hpp"
#include "calib/lab_frame.hpp"
#include "calib/opensim_loads.hpp"
#include "calib/trial_anthropometry.hpp"
#include "core/error.hpp"

namespace bodytwin::calib {
namespace {

const Recording& walking5() {
  static const Recording r = read_c3d(std::string(BODYTWIN_DATA_DIR) + "/c3d/walking5.c3d");
  return r;
}

TEST(LabFrame, RotationsAreQuarterTurnsExactlyAndRefuseTypos) {
  const Eigen::Matrix3d y_up_to_z_up = parse_lab_rotation("x:90", "--rotate");
  EXPECT_EQ(y_up_to_z_up * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1));  // exact, not 6e-17 off
  const Eigen::Matrix3d turn = parse_lab_rotation("z:180", "--rotate");
  EXPECT_EQ(turn * Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(1, 0, 0));
  // In order, about the fixed lab axes: x first, then z.
  const Eigen::Matrix3d both = parse_lab_rotation("x:90, z:90", "--rotate");
  EXPECT_EQ(both * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(both * Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0));
  const Eigen::Matrix3d tilt = parse_lab_rotation("y:30", "--rotate");
  EXPECT_NEAR((tilt * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(std::cos(M_PI / 6), 0, -0.5)).norm(), 0, 1e-15);
  for (const char* bad : {"", "q:90", "x90", "x:abc", "x:inf", "x:90,"}) {
    try {
      parse_lab_rotation(bad, "--rotate");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--rotate: ", 0), 0u) << e.what();
    }
  }
}

TEST(LabFrame, RotatingTheLabMovesMarkersPlatesAndTheirCorners) {
  Recording r = walking5();
  rotate_lab(r, parse_lab_rotation("x:-90", "--rotate"));  // z-up to OpenSim's y-up: z becomes y
  const Recording& o = walking5();
  for (size_t m = 0; m < o.markers.size(); ++m)
    for (Eigen::Index f = 0; f < o.frames(); f += 97) {
      if (!o.markers[m].visible(f)) {
        EXPECT_FALSE(r.markers[m].visible(f));
        continue;
      }
      EXPECT_EQ(r.markers[m].position(1, f), o.markers[m].position(2, f));
      EXPECT_EQ(r.markers[m].position(2, f), -o.markers[m].position(1, f));
    }
  for (size_t p = 0; p < o.force_plates.size(); ++p) {
    EXPECT_EQ(r.force_plates[p].force.row(1), o.force_plates[p].force.row(2));  // vertical force now along y
    EXPECT_EQ(r.force_plates[p].corners.row(1), o.force_plates[p].corners.row(2));
    EXPECT_EQ(r.force_plates[p].normal, parse_lab_rotation("x:-90", "--rotate") * o.force_plates[p].normal);
    EXPECT_GT(r.force_plates[p].normal.y(), 0.999) << "up is y now";
  }
  const Parameter* before = o.parameters.find("FORCE_PLATFORM", "CORNERS");
  const Parameter* after = r.parameters.find("FORCE_PLATFORM", "CORNERS");
  ASSERT_TRUE(before && after);
  EXPECT_EQ(after->numbers[1], before->numbers[2]);  // corner 1's y is its old z
  // And back: the original recording.
  rotate_lab(r, parse_lab_rotation("x:90", "--rotate"));
  EXPECT_TRUE(r.markers[3].position.cwiseEqual(o.markers[3].position).count() +
                  r.markers[3].position.array().isNaN().count() ==
              o.markers[3].position.size());
  EXPECT_THROW(rotate_lab(r, Eigen::Matrix3d::Identity() * 2), InputError);
}

// The mass from the plates is their force along their normals: the same in a
// y-up lab (walking5 turned so, and the C3D written and read back: the plates
// recomputed from the rotated corners) as in the z-up original. Over 0.3 s of
// single support on plate 1 the plates carry about one body weight.
TEST(LabFrame, MassFromPlatesIsTheSameInAYUpLab) {
  const Recording& o = walking5();
  Recording y_up = o;
  rotate_lab(y_up, parse_lab_rotation("x:-90", "--rotate"));  // z-up to y-up: z becomes y
  const std::string bytes = c3d_bytes(y_up);
  const Recording r = read_c3d_memory(bytes.data(), bytes.size(), "y_up.c3d");
  ASSERT_EQ(r.force_plates.size(), 2u);
  EXPECT_GT(r.force_plates[0].normal.y(), 0.999);
  const ForcePlate& fp = o.force_plates[0];
  Eigen::Index peak = 0;
  fp.force.row(2).maxCoeff(&peak);
  const double t = o.time[0] + static_cast<double>(peak) / o.analog_rate;
  const double mass = mass_from_plates(o, t - 0.15, t + 0.15);
  EXPECT_GT(mass, 40);
  EXPECT_LT(mass, 120);
  EXPECT_NEAR(mass_from_plates(r, t - 0.15, t + 0.15), mass, 1e-6 * mass);
}

TEST(OpenSimLoads, GroundReactionsInOpenSimsExternalLoadsLayout) {
  const Recording& r = walking5();
  const OpenSimTable t = ground_reaction_table(r, 40);  // 2000 Hz -> every 0.02 s
  ASSERT_EQ(t.labels.size(), 18u);
  EXPECT_EQ(t.labels[0], "ground_force_vx");
  EXPECT_EQ(t.labels[3], "ground_force_px");
  EXPECT_EQ(t.labels[6], "1_ground_force_vx");
  EXPECT_EQ(t.labels[12], "ground_torque_x");
  EXPECT_EQ(t.labels[17], "1_ground_torque_z");
  EXPECT_EQ(static_cast<Eigen::Index>(t.time.size()), (r.analog_samples() - 1) / 40 + 1);
  EXPECT_DOUBLE_EQ(t.time[1] - t.time[0], 0.02);
  int loaded = 0, unloaded = 0;
  for (size_t row = 0; row < t.time.size(); ++row) {
    const Eigen::Index s = static_cast<Eigen::Index>(row) * 40;
    for (int p = 0; p < 2; ++p) {
      const ForcePlate& fp = r.force_plates[p];
      const Eigen::Index c = 6 * p;
      if (std::isnan(fp.cop(0, s))) {
        ++unloaded;
        EXPECT_EQ(t.values.row(static_cast<Eigen::Index>(row)).segment(c, 6).norm(), 0.0);
        continue;
      }
      ++loaded;
      EXPECT_EQ(t.values(static_cast<Eigen::Index>(row), c + 2), fp.force(2, s));
      EXPECT_EQ(t.values(static_cast<Eigen::Index>(row), c + 3), fp.cop(0, s));  // m, at the COP
      EXPECT_EQ(t.values(static_cast<Eigen::Index>(row), 12 + 3 * p + 2), fp.moment(2, s));
    }
  }
  EXPECT_GT(loaded, 20);
  EXPECT_GT(unloaded, 0);  // walking5's plates read ~-16 N unloaded (no zeroing, as in OpenSim's own extraction)
  const OpenSimTable back = parse_opensim_table(opensim_table_text(t), "grf.mot");
  EXPECT_TRUE(back.values == t.values);
  Recording none = r;
  none.force_plates.clear();
  EXPECT_THROW(ground_reaction_table(none), InputError);
}

}  // namespace
}  // namespace bodytwin::calib
