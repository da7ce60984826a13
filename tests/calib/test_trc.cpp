// The TRC reader/writer against every real TRC file in data/trc, and
// walking5.c3d -> TRC against OpenSim's reference conversion.
#include <gtest/gtest.h>

#include <cmath>

#include "calib/c3d.hpp"
#include "calib/csv_markers.hpp"
#include "calib/trc.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;

namespace {

std::string trc(const std::string& name) { return std::string(BODYTWIN_DATA_DIR) + "/trc/" + name; }

}  // namespace

TEST(TRCRead, KneeCrlfWithBlankCells) {
  const std::string text = read_file(trc("Knee.trc"));
  ASSERT_NE(text.find("\r\n"), std::string::npos);
  const Recording r = read_trc(trc("Knee.trc"));
  ASSERT_EQ(r.markers.size(), 71u);
  ASSERT_EQ(r.frames(), 200);
  EXPECT_DOUBLE_EQ(r.point_rate, 200.0);
  EXPECT_FLOAT_EQ(r.markers[1].position(0, 83), 301.65476e-3f) << "the file's value in metres, in the float storage";
  EXPECT_FALSE(r.markers[70].visible(82));
  EXPECT_TRUE(r.markers[70].position.col(82).array().isNaN().all());
  EXPECT_EQ(r.markers[3].name, "genou1_NewMarker3") << "names are trimmed";
  EXPECT_TRUE(r.warnings.empty());
}

TEST(TRCRead, MotekMillimetres) {
  const Recording r = read_trc(trc("MOTEK_T.trc"));
  ASSERT_EQ(r.markers.size(), 41u);
  ASSERT_EQ(r.frames(), 89);
  EXPECT_DOUBLE_EQ(r.point_rate, 30.0);
  EXPECT_EQ(r.source_units, "mm");
  EXPECT_EQ(r.markers[1].name, "LBHD");
  EXPECT_FLOAT_EQ(r.marker("LBHD").position(0, 3), -0.17103949f) << "metres";
}

TEST(TRCRead, ExampleFormatMetresBlankAndNaNSpellings) {
  const Recording r = read_trc(trc("exampleFormat.trc"));
  ASSERT_EQ(r.markers.size(), 3u);
  ASSERT_EQ(r.frames(), 5);
  EXPECT_DOUBLE_EQ(r.point_rate, 100.0);
  EXPECT_EQ(r.source_units, "m");
  EXPECT_FALSE(r.markers[0].visible(0)) << "blank cells";
  EXPECT_FALSE(r.markers[1].visible(2)) << "Nan nan NAN";
  EXPECT_FLOAT_EQ(r.markers[0].position(0, 1), -0.273f);
  EXPECT_DOUBLE_EQ(r.time[0], 0.01);
  EXPECT_EQ(r.missing_samples(), 2);
}

TEST(TRCRead, NaNsOfDifferentCases) {
  const Recording r = read_trc(trc("dataWithNaNsOfDifferentCases.trc"));
  ASSERT_EQ(r.markers.size(), 14u);
  ASSERT_EQ(r.frames(), 5);
  EXPECT_EQ(r.missing_samples(), 5) << "thigh is NaN (NaN, naN, NAN, Nan, nan) in all 5 frames";
  for (Eigen::Index f = 0; f < 5; ++f) EXPECT_FALSE(r.marker("thigh").visible(f));
  EXPECT_FLOAT_EQ(r.marker("toe").position(0, 0), 0.175798014f);
}

TEST(TRCRead, ExponentNotation) {
  const Recording r = read_trc(trc("dataWithEformat.trc"));
  ASSERT_EQ(r.markers.size(), 14u);
  ASSERT_EQ(r.frames(), 5);
  EXPECT_NEAR(r.point_rate, 119.88012, 1e-9);
  EXPECT_FLOAT_EQ(r.markers[0].position(0, 0), -0.273f);
  EXPECT_FLOAT_EQ(r.markers[0].position(2, 0), -1.57f);
  EXPECT_EQ(r.missing_samples(), 0);
}

TEST(TRCRead, CrlfLineEndings) {
  const Recording r = read_trc(trc("gait10dof18musc_walk_CRLF_line_ending.trc"));
  ASSERT_EQ(r.markers.size(), 41u);
  ASSERT_EQ(r.frames(), 10);
  EXPECT_DOUBLE_EQ(r.point_rate, 60.0);
  EXPECT_EQ(r.markers[0].name, "R.ASIS");
  EXPECT_FLOAT_EQ(r.markers[0].position(0, 0), 617.24762e-3f);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(TRCRead, GaitWithMoreColumnsThanNamesKeepsEveryValue) {
  const Recording r = read_trc(trc("Gait.trc"));
  EXPECT_EQ(r.frames(), 487);
  EXPECT_DOUBLE_EQ(r.point_rate, 100.0);
  EXPECT_EQ(r.markers[0].name, "R.Shoulder");
  EXPECT_EQ(r.find_marker("PX"), 32);
  EXPECT_GT(r.markers.size(), 33u);
  EXPECT_EQ(r.markers.size(), 105u) << "rows reach column 318 = 2 + 3 x 105 + 1";
  EXPECT_FALSE(r.warnings.empty()) << "NumMarkers 66 vs 33 names must be reported";
}

TEST(TRCRead, StdWalking5ShiftedNameColumns) {
  const Recording r = read_trc(trc("std_walking5_markers.trc"));
  ASSERT_EQ(r.markers.size(), 40u);
  ASSERT_EQ(r.frames(), 112);
  EXPECT_EQ(r.markers[0].name, "LTH3");
  EXPECT_EQ(r.markers[39].name, "RKJC");
  EXPECT_DOUBLE_EQ(r.time[1], 0.04);
}

TEST(TRCRead, NotATrcFileOrBadCellsThrow) {
  EXPECT_THROW(read_trc_text("hello\n", "x.trc"), ParseError);
  const std::string bad =
      "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t1\t1\tmm\n"
      "Frame#\tTime\tA\t\t\nX1\tY1\tZ1\n1\t0\t1\tabc\t3\n";
  try {
    read_trc_text(bad, "x.trc");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("column 4"), std::string::npos) << e.what();
  }
}

TEST(TRCWrite, RoundTripIsExactInMillimetresAndMetres) {
  const Recording a = read_trc(trc("Knee.trc"));
  for (const char* units : {"mm", "m"}) {
    TrcWriteOptions o;
    o.units = units;
    o.crlf = std::string(units) == "m";
    const Recording b = read_trc_text(trc_text(a, "knee.trc", o), "knee.trc");
    ASSERT_EQ(b.markers.size(), a.markers.size());
    ASSERT_EQ(b.frames(), a.frames());
    EXPECT_EQ(b.first_frame, a.first_frame);
    EXPECT_DOUBLE_EQ(b.point_rate, a.point_rate);
    for (std::size_t m = 0; m < a.markers.size(); ++m) {
      EXPECT_EQ(b.markers[m].name, a.markers[m].name);
      for (Eigen::Index f = 0; f < a.frames(); ++f) {
        ASSERT_EQ(a.markers[m].visible(f), b.markers[m].visible(f));
        if (a.markers[m].visible(f)) {
          ASSERT_NEAR(a.markers[m].position(0, f), b.markers[m].position(0, f), 1e-15);
        }
      }
    }
  }
}

// OpenSim testC3DFileAdapter: walking5.c3d written as TRC equals
// std_walking5_markers.trc (every 10th frame and the last) "to 1e-4". That
// reference was exported with 5 significant digits (4283.8, -2320.8, 253), so
// the tolerance can only be relative: |ours - ref| <= 1e-4 |ref|; and printed
// with 5 significant digits ours must reproduce the reference text.
TEST(TRCWrite, Walking5C3DToTrcMatchesOpenSimReference) {
  const Recording c = read_c3d(std::string(BODYTWIN_DATA_DIR) + "/c3d/walking5.c3d");
  const Recording ours = read_trc_text(trc_text(c, "walking5_markers.trc"), "walking5_markers.trc");
  const Recording ref = read_trc(trc("std_walking5_markers.trc"));
  ASSERT_EQ(ours.markers.size(), ref.markers.size());
  int compared = 0, same_text = 0;
  double worst_rel = 0;
  for (Eigen::Index row = 0; row < ref.frames(); ++row) {
    const auto f = static_cast<Eigen::Index>(std::lround(ref.time[row] * 250.0));
    ASSERT_LT(f, ours.frames());
    ASSERT_NEAR(ours.time[f], ref.time[row], 1e-9);
    for (std::size_t m = 0; m < ref.markers.size(); ++m) {
      ASSERT_EQ(ours.markers[m].name, ref.markers[m].name);
      ASSERT_EQ(ours.markers[m].visible(f), ref.markers[m].visible(row)) << ref.markers[m].name << " row " << row;
      if (!ref.markers[m].visible(row)) continue;
      for (int a = 0; a < 3; ++a) {
        const double o = ours.markers[m].position(a, f) * 1000, e = ref.markers[m].position(a, row) * 1000;
        ASSERT_LE(std::abs(o - e), 1e-4 * std::max(std::abs(e), 1.0))
            << ref.markers[m].name << " row " << row << " axis " << a;
        worst_rel = std::max(worst_rel, std::abs(o - e) / std::max(std::abs(e), 1.0));
        char bo[32], be[32];
        std::snprintf(bo, sizeof bo, "%.5g", o);
        std::snprintf(be, sizeof be, "%.5g", e);
        same_text += std::string(bo) == be;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 1000);
  // A handful may sit on a rounding tie (the C3D holds floats; Mokka rounded them differently).
  EXPECT_GE(same_text, compared - compared / 1000) << "values that differ at 5 significant digits";
  std::printf("walking5 vs OpenSim reference: %d values, worst relative difference %.2e\n", compared, worst_rel);
}

namespace {
// A two-marker TRC (mm) whose second data row is `row2`; the error read_trc_text gives, or "".
std::string trc_error(const std::string& row2) {
  const std::string text =
      "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t2\tmm\n"
      "Frame#\tTime\tA\t\t\tB\t\t\nX1\tY1\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n" +
      row2 + "\n";
  try {
    read_trc_text(text, "x.trc");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TRCRead, ARowWithAMissingColumnOrAnExtremeCellIsAnErrorNotAShift) {
  EXPECT_EQ(trc_error("2\t0.01\t1\t2\t3\t4\t5\t6"), "") << "the well-formed file reads";
  EXPECT_EQ(trc_error("2\t0.01\t1\t2\t3\t\t\t"), "") << "a blank trailing marker is a missing sample";
  const std::string shifted = trc_error("2\t0.01\t1\t2\t4\t5\t6");
  EXPECT_NE(shifted.find("data row 2"), std::string::npos) << shifted;
  EXPECT_NE(shifted.find("has 5 values after Frame# and Time, not 3 per marker"), std::string::npos) << shifted;
  for (const char* cell : {"inf", "-inf", "1e308"}) {
    const std::string e = trc_error(std::string("2\t0.01\t1\t2\t3\t4\t") + cell + "\t6");
    EXPECT_NE(e.find("column 7"), std::string::npos) << cell << ": " << e;
    EXPECT_NE(e.find("is not a lab coordinate"), std::string::npos) << cell << ": " << e;
  }
}

TEST(MarkerCsvRead, BadRateDuplicateMarkersAndExtremeCellsAreErrors) {
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      read_marker_csv_text(text, "m.csv");
    } catch (const ParseError& e) {
      return e.what();
    }
    return "";
  };
  const std::string head = "frame,time,A_x,A_y,A_z,B_x,B_y,B_z\n";
  EXPECT_EQ(error_of("# bodytwin markers: units=m rate_hz=100\n" + head + "1,0,1,2,3,4,5,6\n"), "");
  for (const char* rate : {"nan", "0", "-5", "fast"})
    EXPECT_NE(error_of(std::string("# bodytwin markers: units=m rate_hz=") + rate + "\n" + head + "1,0,1,2,3,4,5,6\n")
                  .find("is not a positive number of Hz"),
              std::string::npos)
        << rate;
  EXPECT_NE(error_of("frame,time,A_x,A_y,A_z,A_x,A_y,A_z\n1,0,1,2,3,4,5,6\n").find("marker 'A' appears twice"),
            std::string::npos);
  const std::string e = error_of(head + "1,0,1,2,3,inf,5,6\n");
  EXPECT_NE(e.find("column 6"), std::string::npos) << e;
  EXPECT_NE(e.find("is not a lab coordinate"), std::string::npos) << e;
}

namespace {
/// A TRC file of one frame with markers `a` and `b` (as bytes).
std::string two_marker_trc(const std::string& a, const std::string& b) {
  return "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t1\t2\tmm\n"
         "Frame#\tTime\t" +
         a + "\t\t\t" + b + "\t\t\nX1\tY1\tZ1\tX2\tY2\tZ2\n\n1\t0\t1\t2\t3\t4\t5\t6\n";
}
}  // namespace

// A marker name written in Latin-1 (Knée with the byte 0xE9) made `inspect --json`
// fail on invalid UTF-8: names come out as UTF-8, and UTF-8 ones unchanged.
TEST(TRCRead, Latin1MarkerNamesComeOutAsUtf8) {
  const Recording r = read_trc_text(two_marker_trc("Kn\351e", "H\u00FCfte"), "latin1.trc");  // \351 = 0xE9
  ASSERT_EQ(r.markers.size(), 2u);
  EXPECT_EQ(r.markers[0].name, "Kn\u00E9e");
  EXPECT_EQ(r.markers[1].name, "H\u00FCfte") << "valid UTF-8 is kept";
  EXPECT_EQ(read_trc_text(trc_text(r, "x.trc"), "again.trc").markers[0].name, r.markers[0].name);
}

TEST(TRCRead, DuplicateMarkerNamesAreRefused) {
  try {
    read_trc_text(two_marker_trc("LASI", "LASI"), "twice.trc");
    FAIL() << "two markers named LASI";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "twice.trc: line 4: markers 1 and 2 are both named 'LASI'; rename one of them");
  }
}
