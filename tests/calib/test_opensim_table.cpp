// OpenSim .mot/.sto tables (calib/opensim_table.hpp) on OpenSim's own files
// (data/opensim/PROVENANCE.md): the three layouts a lab exchanges (IK motion,
// ID storage, external loads) and OpenSim's force-plate extraction; exact
// round trips through bodytwin's writer; damaged copies refused.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "calib/opensim_table.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::calib {
namespace {

std::string data(const std::string& name) { return std::string(BODYTWIN_DATA_DIR) + "/opensim/" + name; }

double at(const OpenSimTable& t, size_t row, const std::string& label) {
  const int c = t.column(label);
  EXPECT_GE(c, 0) << label;
  return c < 0 ? NAN : t.values(static_cast<Eigen::Index>(row), c);
}

/// The ParseError message of parsing `text`, "" if it parses.
std::string error_of(const std::string& text) {
  try {
    parse_opensim_table(text, "t.sto");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(OpenSimTable, ReadsTheOldSimmIkMotionFile) {
  const OpenSimTable t = read_opensim_table(data("subject01_walk1_ik.mot"));
  EXPECT_EQ(t.name, "first trial");
  EXPECT_FALSE(t.in_degrees.has_value());  // the SIMM layout has no inDegrees line
  EXPECT_EQ(t.header.at("datarows"), "73");
  EXPECT_EQ(t.header.at("range"), "0.400000 1.600000");
  ASSERT_EQ(t.time.size(), 73u);
  ASSERT_EQ(t.labels.size(), 164u);
  EXPECT_EQ(t.labels[0], "pelvis_tx");
  EXPECT_DOUBLE_EQ(t.time.front(), 0.4);
  EXPECT_DOUBLE_EQ(t.time.back(), 1.6);
  EXPECT_DOUBLE_EQ(at(t, 0, "pelvis_tilt"), 5.18756704);  // degrees, as the file holds them
  EXPECT_DOUBLE_EQ(at(t, 0, "knee_angle_r"), -55.15546834);
  EXPECT_DOUBLE_EQ(at(t, 72, "pelvis_ty"), 1.04576195);
  // Both feet's ground reactions under the same labels, as old OpenSim wrote them.
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_NE(t.warnings[0].find("subject01_walk1_ik.mot:12: columns appear twice (ground_force_vx, ground_force_vy"),
            std::string::npos)
      << t.warnings[0];
}

TEST(OpenSimTable, ReadsInverseDynamicsAndExternalLoads) {
  const OpenSimTable id = read_opensim_table(data("subject01_walk1_InverseDynamics.sto"));
  EXPECT_EQ(id.name, "Inverse Dynamics");
  EXPECT_EQ(id.header.at("description"), "This file contains inverse dynamics results.");
  ASSERT_EQ(id.time.size(), 76u);
  ASSERT_EQ(id.labels.size(), 23u);
  EXPECT_DOUBLE_EQ(id.time[0], 0.39199999999999852);
  EXPECT_DOUBLE_EQ(at(id, 0, "pelvis_tilt_moment"), -26.27878602112985);
  EXPECT_DOUBLE_EQ(at(id, 0, "pelvis_ty_force"), 788.20108918815026);

  const OpenSimTable grf = read_opensim_table(data("subject02_grf_HiFreq.mot"));
  EXPECT_EQ(grf.name, "myname");
  ASSERT_TRUE(grf.in_degrees.has_value());
  EXPECT_TRUE(*grf.in_degrees);
  EXPECT_EQ(grf.time.size(), 439u);
  EXPECT_EQ(grf.labels.size(), 18u);
  EXPECT_EQ(grf.labels[0], "ground_force_vx");
  EXPECT_GE(grf.column("1_ground_force_vz"), 0);
  EXPECT_DOUBLE_EQ(grf.time.back(), 1.43);

  const OpenSimTable plates = read_opensim_table(data("std_walking5_grfs.sto"));
  EXPECT_EQ(plates.name, "ds_std_walking5_grfs.sto");
  ASSERT_EQ(plates.time.size(), 90u);
  EXPECT_DOUBLE_EQ(at(plates, 0, "f1_3"), -16.66185951);
  EXPECT_DOUBLE_EQ(at(plates, 0, "p1_1"), 918.59997559);  // mm, as OpenSim keeps the C3D's units
  EXPECT_DOUBLE_EQ(plates.time.back(), 4.4115);

  const OpenSimTable analog = read_opensim_table(data("std_walking5_analog.sto"));
  EXPECT_EQ(analog.header.at("DataRate"), "2000.000000");
  EXPECT_EQ(analog.time.size(), 10u);
  EXPECT_DOUBLE_EQ(at(analog, 0, "Fz1"), 16.6618595123291);
}

TEST(OpenSimTable, WrittenTablesReadBackExactly) {
  for (const char* name : {"subject01_walk1_ik.mot", "subject01_walk1_InverseDynamics.sto", "subject02_grf_HiFreq.mot",
                           "std_walking5_grfs.sto", "std_walking5_analog.sto"}) {
    SCOPED_TRACE(name);
    const OpenSimTable t = read_opensim_table(data(name));
    const std::string text = opensim_table_text(t);
    const std::string first = t.name.empty() ? "bodytwin" : t.name;  // the analog file has no name line
    EXPECT_EQ(text.rfind(first + "\nversion=1\nnRows=" + std::to_string(t.time.size()) + "\n", 0), 0u);
    const OpenSimTable back = parse_opensim_table(text, "written");
    EXPECT_EQ(back.labels, t.labels);
    EXPECT_EQ(back.time, t.time);
    EXPECT_EQ(back.in_degrees, t.in_degrees);
    EXPECT_TRUE(back.values == t.values);  // shortest round-trip text: bit-identical
    EXPECT_EQ(back.warnings.size(), t.warnings.size());
  }
  OpenSimTable nan_cell = read_opensim_table(data("std_walking5_analog.sto"));
  nan_cell.values(2, 3) = NAN;
  const OpenSimTable back = parse_opensim_table(opensim_table_text(nan_cell), "written");
  EXPECT_TRUE(std::isnan(back.values(2, 3)));  // a missing value stays missing
  const std::string file = std::string(BODYTWIN_TEST_TMP) + "/opensim_written.sto";
  write_opensim_table(nan_cell, file);
  EXPECT_EQ(read_opensim_table(file).time, nan_cell.time);
  nan_cell.labels[0] = "two words";
  EXPECT_THROW(opensim_table_text(nan_cell), InputError);
}

TEST(OpenSimTable, DamagedFilesAreRefusedNamingTheLine) {
  const std::string good = read_file(data("subject01_walk1_ik.mot"));
  // Truncated in the middle of the last row: a short row, named by its line.
  const std::string cut = good.substr(0, good.size() - 40);
  EXPECT_NE(error_of(cut).find("t.sto:85: row has "), std::string::npos) << error_of(cut);
  // Whole rows missing: the header's row count gives it away.
  const std::string rows_missing = good.substr(0, good.rfind('\n', good.size() - 2) + 1);
  EXPECT_EQ(error_of(rows_missing), "t.sto: nRows declares 73 rows, the file has 72; the file is truncated or damaged");
  EXPECT_NE(error_of("name\nnRows=1\n").find("no 'endheader' line"), std::string::npos);
  EXPECT_NE(error_of("x\nendheader\n").find("no label row"), std::string::npos);
  EXPECT_EQ(error_of("x\nendheader\nframe\ta\n0\t1\n"), "t.sto:3: the label row must start with 'time', got 'frame'");
  EXPECT_EQ(error_of("x\nendheader\ntime\ta\n0\tabc\n"), "t.sto:4: column 'a': 'abc' is not a number");
  EXPECT_EQ(error_of("x\nendheader\ntime\ta\n0\tinf\n"), "t.sto:4: column 'a': 'inf' is not a number");
  EXPECT_EQ(error_of("x\nendheader\ntime\ta\n0.1\t1\n0.1\t2\n"),
            "t.sto:5: time 0.1 s does not increase; give the rows in time order, once each");
  EXPECT_EQ(error_of("x\ninDegrees=maybe\nendheader\ntime\ta\n0\t1\n"), "t.sto: inDegrees=maybe: give yes or no");
  EXPECT_NE(error_of("x\nendheader\ntime\ta\n").find("no data rows"), std::string::npos);
  EXPECT_EQ(error_of("x\nendheader\ntime\ta\n0\tNaN\n"), "");  // OpenSim's missing value
}

}  // namespace
}  // namespace bodytwin::calib
