// Force plates of real files: the ground reaction must be physically plausible.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "calib/c3d.hpp"
#include "calib/force_plate.hpp"
#include "calib/opensim_table.hpp"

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

// walking5 against OpenSim's own extraction of the same file
// (data/opensim/std_cop_walking5_grfs.sto: force f, centre of pressure p [mm]
// and free moment m [N·mm] per plate, every 0.05 s, from OpenSim's
// C3DFileAdapter). Wherever a plate is loaded (Fz > 20 N) they must agree
// within 1 N, 1 mm and 1 N·m; they agree to the .sto's 8 decimals (measured
// 5e-9), so the test holds them to 1e-6: any difference in conventions
// (plate frame, origin sign, COP formula) would show at the newton level.
TEST(ForcePlates, Walking5AgreesWithOpenSimsExtraction) {
  const Recording r = read_c3d(c3d("walking5.c3d"));
  const OpenSimTable os = read_opensim_table(std::string(BODYTWIN_DATA_DIR) + "/opensim/std_cop_walking5_grfs.sto");
  ASSERT_EQ(r.force_plates.size(), 2u);
  int loaded = 0;
  double worst_f = 0, worst_p = 0, worst_m = 0;
  for (size_t row = 0; row < os.time.size(); ++row) {
    const long s = std::lround(os.time[row] * r.analog_rate);
    ASSERT_LT(s, r.analog_samples());
    for (int p = 0; p < 2; ++p) {
      const ForcePlate& fp = r.force_plates[p];
      const std::string n = std::to_string(p + 1);
      auto col = [&](const char* q, int axis) {
        return os.values(static_cast<Eigen::Index>(row), os.column(std::string(q) + n + "_" + std::to_string(axis)));
      };
      if (col("f", 3) < 20) continue;  // unloaded: the COP is undefined
      ++loaded;
      for (int a = 0; a < 3; ++a) {
        worst_f = std::max(worst_f, std::abs(fp.force(a, s) - col("f", a + 1)));
        if (a < 2) worst_p = std::max(worst_p, std::abs(1e3 * fp.cop(a, s) - col("p", a + 1)));
      }
      worst_m = std::max(worst_m, std::abs(fp.moment(2, s) - 1e-3 * col("m", 3)));
    }
  }
  std::printf("walking5 vs OpenSim at %d loaded samples: force %.3g N, COP %.3g mm, free moment %.3g N·m\n", loaded,
              worst_f, worst_p, worst_m);
  EXPECT_GT(loaded, 10);
  EXPECT_LT(worst_f, 1e-6);
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_m, 1e-6);
}

// A y-up lab (as ezc3d's BTS.c3d: plates in the lab's x-z plane): the vertical
// is each plate's upward surface normal, from its corners, not lab z.
// walking5 turned into a y-up lab (y' = z, z' = -y) by rotating its plate
// corners and recomputing the plates from the same analog channels must give
// the same plates, rotated: forces and COPs R times the originals, normals
// along +y, and the same vertical force.
TEST(ForcePlates, YUpLabGivesRotatedPlatesAndTheSameVerticalForce) {
  const Recording o = read_c3d(c3d("walking5.c3d"));
  ASSERT_EQ(o.force_plates.size(), 2u);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // a quarter turn about x: lab y' = z, z' = -y
  Recording r = o;
  Parameter corners = *r.parameters.find("FORCE_PLATFORM", "CORNERS");
  for (std::size_t i = 0; i + 2 < corners.numbers.size(); i += 3) {
    const Eigen::Vector3d c = R * Eigen::Vector3d(corners.numbers[i], corners.numbers[i + 1], corners.numbers[i + 2]);
    for (int a = 0; a < 3; ++a) corners.numbers[i + static_cast<std::size_t>(a)] = c[a];
  }
  r.parameters.set("FORCE_PLATFORM", corners);
  r.force_plates.clear();
  compute_force_plates(r, {}, unit_to_metres(o.source_units));
  ASSERT_EQ(r.force_plates.size(), 2u);
  for (std::size_t p = 0; p < 2; ++p) {
    SCOPED_TRACE("plate " + std::to_string(p + 1));
    const ForcePlate &a = o.force_plates[p], &b = r.force_plates[p];
    EXPECT_NEAR((a.normal - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-6) << "walking5's plates are level, z up";
    EXPECT_NEAR((b.normal - Eigen::Vector3d::UnitY()).norm(), 0, 1e-6) << "y up after the turn";
    EXPECT_NEAR((b.normal - R * a.normal).norm(), 0, 1e-12);
    ASSERT_EQ(b.force.cols(), a.force.cols());
    for (Eigen::Index s = 0; s < a.force.cols(); ++s) {
      const Eigen::Vector3d f = R * a.force.col(s);
      ASSERT_LE((b.force.col(s) - f).norm(), 1e-9 * f.norm() + 1e-12) << "sample " << s;
      ASSERT_EQ(std::isnan(b.cop(0, s)), std::isnan(a.cop(0, s))) << "sample " << s;
      if (std::isnan(a.cop(0, s))) continue;
      const Eigen::Vector3d c = R * a.cop.col(s);
      ASSERT_LE((b.cop.col(s) - c).norm(), 1e-9 * c.norm() + 1e-12) << "sample " << s;
      ASSERT_NEAR(b.normal_force(s), a.normal_force(s), 1e-9 * std::abs(a.normal_force(s)) + 1e-12);
    }
    const double peak = a.peak_normal_force();
    EXPECT_GT(peak, 500.0) << "N: a person steps on each plate";
    EXPECT_NEAR(peak, a.force.row(2).maxCoeff(), 1e-6 * peak) << "in the z-up lab the vertical is z";
    EXPECT_NEAR(b.peak_normal_force(), peak, 1e-9 * peak);
    EXPECT_LT(b.force.row(2).maxCoeff(), 0.5 * peak) << "lab z of the y-up lab is horizontal";
  }
}

// Every shipped C3D with plates is a z-up lab with level plates: the plates'
// corners (C3D: plate z down into the plate, normal = -z) give the normal +z,
// and the ground reaction on the subject points along it.
TEST(ForcePlates, NormalsOfTheShippedPlatesPointUp) {
  int plates = 0;
  for (const char* f : {"walking5.c3d", "Gait.c3d", "sample01_Eb015pi.c3d", "sample02_pc_real.c3d",
                        "sample02_DEC_INT.C3D", "sample02_sgi_int.c3d"}) {
    SCOPED_TRACE(f);
    const Recording r = read_c3d(c3d(f));
    EXPECT_FALSE(r.force_plates.empty());
    for (const auto& fp : r.force_plates) {
      ++plates;
      EXPECT_NEAR(fp.normal.norm(), 1.0, 1e-12);
      EXPECT_GT(fp.normal.z(), 0.999);
      EXPECT_GT(fp.peak_normal_force(), 500.0) << "N: a person on the plate, pushed up";
    }
  }
  EXPECT_GE(plates, 12);
}
