// Force plates of real files: the ground reaction must be physically plausible.
#include <gtest/gtest.h>

#include "calib/c3d.hpp"

using namespace bodytwin::calib;

namespace {
std::string c3d(const std::string& name) { return std::string(BODYTWIN_DATA_DIR) + "/c3d/" + name; }
}  // namespace

// walking5: two AMTI (type 2) plates, one step on each. Vertical GRF up, peaks
// of 1-1.5 body weights (subject weight unknown; 500-1200 N covers adults),
// never pulling, friction well below 1, COP inside the plate, on its surface.
TEST(ForcePlates, Walking5GroundReactionIsPlausible) {
  const Recording r = read_c3d(c3d("walking5.c3d"));
  ASSERT_EQ(r.force_plates.size(), 2u);
  for (std::size_t p = 0; p < 2; ++p) {
    SCOPED_TRACE("plate " + std::to_string(p + 1));
    const ForcePlate& fp = r.force_plates[p];
    ASSERT_EQ(fp.force.cols(), r.analog_samples());
    const double peak = fp.force.row(2).maxCoeff();
    EXPECT_GT(peak, 600.0);
    EXPECT_LT(peak, 1200.0);
    EXPECT_GT(fp.force.row(2).minCoeff(), -40.0) << "N: a plate cannot pull the foot down";
    const Eigen::Vector3d lo = fp.corners.rowwise().minCoeff(), hi = fp.corners.rowwise().maxCoeff();
    int stance = 0;
    for (Eigen::Index s = 0; s < fp.force.cols(); ++s) {
      const double fz = fp.force(2, s);
      if (fz < 0.2 * peak) continue;  // loaded: COP well defined
      ++stance;
      EXPECT_LT(fp.force.col(s).head<2>().norm(), 0.4 * fz) << "sample " << s;
      for (int a = 0; a < 2; ++a) {
        EXPECT_GT(fp.cop(a, s), lo[a] - 0.01) << "sample " << s;
        EXPECT_LT(fp.cop(a, s), hi[a] + 0.01) << "sample " << s;
      }
      EXPECT_NEAR(fp.cop(2, s), 0.0, 1e-9) << "on the surface (corners at z = 0)";
      EXPECT_LT(std::abs(fp.moment(2, s)), 20.0) << "N·m free moment";
    }
    EXPECT_GT(stance, 500) << "samples at 2000 Hz: a stance phase lasts over 0.25 s";
  }
}

// sample02 (Vicon 370 with AMTI plates): the same checks at 200 Hz.
TEST(ForcePlates, Sample02ForcesAreUpAndCopOnPlate) {
  for (const char* f : {"sample02_pc_real.c3d", "sample02_DEC_INT.C3D", "sample02_sgi_int.c3d"}) {
    SCOPED_TRACE(f);
    const Recording r = read_c3d(c3d(f));
    ASSERT_EQ(r.force_plates.size(), 2u);
    for (const auto& fp : r.force_plates) {
      const double peak = fp.force.row(2).maxCoeff();
      EXPECT_GT(peak, 600.0);
      EXPECT_LT(peak, 1200.0);
      const Eigen::Vector3d lo = fp.corners.rowwise().minCoeff(), hi = fp.corners.rowwise().maxCoeff();
      for (Eigen::Index s = 0; s < fp.force.cols(); ++s) {
        if (fp.force(2, s) < 0.2 * peak) continue;
        for (int a = 0; a < 2; ++a) {
          EXPECT_GT(fp.cop(a, s), lo[a] - 0.01);
          EXPECT_LT(fp.cop(a, s), hi[a] + 0.01);
        }
      }
    }
  }
}
