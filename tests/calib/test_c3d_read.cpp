// The C3D reader against every real C3D file in data/c3d and the values that
// BTK, py-c3d and OpenSim assert about them (data/c3d/PROVENANCE.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "calib/c3d.hpp"
#include "calib/csv_markers.hpp"
#include "core/error.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;

namespace {

std::string c3d(const std::string& name) { return std::string(BODYTWIN_DATA_DIR) + "/c3d/" + name; }

/// `rec` written to C3D and read back (a file with what `rec` holds).
Recording reread(const Recording& rec) {
  const std::string bytes = c3d_bytes(rec);
  return read_c3d_memory(bytes.data(), bytes.size(), "edited.c3d");
}

// Positions are in metres; the published values are in the files' mm.
double mm(const Recording& r, int marker, int frame, int axis) {
  return r.markers[static_cast<std::size_t>(marker)].position(axis, frame) * 1000.0;
}

const char* kSample01[] = {"sample01_Eb015pi.c3d", "s01_Eb015pr.c3d", "s01_Eb015si.c3d",
                           "s01_Eb015sr.c3d",      "s01_Eb015vi.c3d", "sample01_Eb015vr.c3d"};

bool has_warning(const Recording& r, const std::string& text) {
  for (const auto& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(C3DRead, Sample01AllSixEncodingsGiveThePublishedValues) {
  const C3DStorage::Processor expected_proc[] = {C3DStorage::Processor::Intel, C3DStorage::Processor::Intel,
                                                 C3DStorage::Processor::Mips,  C3DStorage::Processor::Mips,
                                                 C3DStorage::Processor::Dec,   C3DStorage::Processor::Dec};
  const bool expected_float[] = {false, true, false, true, false, true};
  for (int k = 0; k < 6; ++k) {
    SCOPED_TRACE(kSample01[k]);
    const Recording r = read_c3d(c3d(kSample01[k]));
    EXPECT_EQ(r.c3d.processor, expected_proc[k]);
    EXPECT_EQ(r.c3d.is_float, expected_float[k]);
    ASSERT_EQ(r.markers.size(), 26u);
    ASSERT_EQ(r.frames(), 450);
    EXPECT_EQ(r.first_frame, 1);
    EXPECT_DOUBLE_EQ(r.point_rate, 50.0);
    ASSERT_EQ(r.analogs.size(), 16u);
    EXPECT_DOUBLE_EQ(r.analog_rate, 200.0);
    EXPECT_EQ(r.analog_samples(), 1800);
    EXPECT_NEAR(r.c3d.point_scale, 0.08333, 1e-5);
    EXPECT_NEAR(std::abs(r.parameters.find("POINT", "SCALE")->number()), 0.08333, 1e-5);
    EXPECT_EQ(r.markers[0].name, "RFT1");
    EXPECT_EQ(r.source_units, "mm");
    EXPECT_NEAR(mm(r, 0, 8, 0), 250.4166, 1e-3);
    EXPECT_NEAR(mm(r, 17, 16, 0), 285.0, 1e-3);
    EXPECT_NEAR(mm(r, 17, 16, 1), 222.4166, 1e-3);
    EXPECT_NEAR(mm(r, 17, 16, 2), 564.4166, 1e-3);
    EXPECT_NEAR(r.markers[0].residual[0] * 1000, 1.3333, 1e-3);
    EXPECT_NEAR(r.markers[14].residual[20] * 1000, 1.91667, 1e-3);
    EXPECT_NEAR(r.analogs[0].values[0], -26.6599, 1e-3);
    EXPECT_NEAR(r.analogs[0].values[1], -25.8, 1e-3);
    ASSERT_EQ(r.events.size(), 3u);
    EXPECT_EQ(r.events[0].label, "RIC");
    EXPECT_NEAR(r.events[0].time, 2.72, 1e-4);
    EXPECT_EQ(r.events[1].label, "RHS");
    EXPECT_NEAR(r.events[1].time, 5.40, 1e-4);
    EXPECT_EQ(r.events[2].label, "RTO");
    EXPECT_NEAR(r.events[2].time, 7.32, 1e-4);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  }
}

TEST(C3DRead, Sample01EncodingsHoldIdenticalData) {
  const Recording ref = read_c3d(c3d(kSample01[0]));
  for (int k = 1; k < 6; ++k) {
    SCOPED_TRACE(kSample01[k]);
    const Recording r = read_c3d(c3d(kSample01[k]));
    double worst = 0;
    for (std::size_t m = 0; m < 26; ++m) {
      ASSERT_EQ(r.markers[m].name, ref.markers[m].name);
      for (Eigen::Index f = 0; f < 450; ++f) {
        ASSERT_EQ(r.markers[m].visible(f), ref.markers[m].visible(f)) << "marker " << m << " frame " << f;
        if (ref.markers[m].visible(f))
          worst = std::max(worst, (r.markers[m].at(f) - ref.markers[m].at(f)).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LT(worst * 1000, 1e-3) << "mm";
    for (std::size_t c = 0; c < 16; ++c)
      EXPECT_LT((r.analogs[c].values - ref.analogs[c].values).cwiseAbs().maxCoeff(), 1e-3) << "channel " << c;
    // Same parameter content regardless of the processor's number encoding.
    EXPECT_EQ(r.parameters.find("POINT", "LABELS")->strings(), ref.parameters.find("POINT", "LABELS")->strings());
    EXPECT_NEAR(r.parameters.find("ANALOG", "GEN_SCALE")->number(),
                ref.parameters.find("ANALOG", "GEN_SCALE")->number(), 1e-7);
  }
}

TEST(C3DRead, Sample02IntegerAndFloatFilesGiveThePublishedValues) {
  struct Case {
    const char* file;
    double y;
  };
  const Case cases[] = {{"sample02_pc_real.c3d", 523.8417}, {"sample02_sgi_real.c3d", 523.8417},
                        {"s02_dec_real.c3d", 523.8417},     {"s02_pc_int.c3d", 523.5606},
                        {"sample02_sgi_int.c3d", 523.5606}, {"sample02_DEC_INT.C3D", 523.8418}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const Recording r = read_c3d(c3d(c.file));
    ASSERT_EQ(r.markers.size(), 36u);
    ASSERT_EQ(r.frames(), 89);
    EXPECT_DOUBLE_EQ(r.point_rate, 50.0);
    ASSERT_EQ(r.analogs.size(), 16u);
    EXPECT_DOUBLE_EQ(r.analog_rate, 200.0);
    EXPECT_EQ(r.analog_samples(), 356);
    EXPECT_EQ(r.markers[3].name, "RSK1");
    EXPECT_NEAR(mm(r, 3, 16, 0), 384.0944, 2e-3);
    EXPECT_NEAR(mm(r, 3, 16, 1), c.y, 2e-3);
    EXPECT_NEAR(mm(r, 3, 16, 2), 311.2683, 2e-3);
    const int fz1 = r.find_analog("FZ1");
    ASSERT_GE(fz1, 0);
    EXPECT_NEAR(r.analogs[static_cast<std::size_t>(fz1)].values[15], 8.928, 1e-3);
    EXPECT_NEAR(r.analogs[static_cast<std::size_t>(fz1)].values[39], 5.952, 1e-3);
    // The SGI files' last parameter has a stale offset; the section must still be complete.
    EXPECT_NE(r.parameters.find("SUBJECT", "WEIGHT"), nullptr);
    EXPECT_EQ(r.force_plates.size(), 2u);
  }
}

TEST(C3DRead, Sample08FollowsTheHeaderPointers) {
  const Recording ref = read_c3d(c3d("sample01_Eb015pi.c3d"));
  for (const char* f : {"s08_TESTBPI.c3d", "s08_TESTDPI.c3d"}) {
    SCOPED_TRACE(f);
    std::ifstream in(c3d(f), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(static_cast<int>(static_cast<unsigned char>(bytes[0])), std::string(f) == "s08_TESTBPI.c3d" ? 11 : 7);
    EXPECT_EQ(static_cast<int>(static_cast<unsigned char>(bytes[16])), 20);  // data block, Intel word 9
    const Recording r = read_c3d_memory(bytes.data(), bytes.size(), f);
    ASSERT_EQ(r.markers.size(), 26u);
    ASSERT_EQ(r.frames(), 450);
    EXPECT_EQ(r.first_frame, 1);
    EXPECT_DOUBLE_EQ(r.point_rate, 50.0);
    EXPECT_EQ(r.analogs.size(), 16u);
    EXPECT_DOUBLE_EQ(r.parameters.find("ANALOG", "RATE")->number(), 200.0);
    for (std::size_t m = 0; m < 26; ++m)
      for (Eigen::Index fr = 0; fr < 450; fr += 7)
        ASSERT_TRUE(r.markers[m].position.col(fr).cwiseEqual(ref.markers[m].position.col(fr)).all() ||
                    (!r.markers[m].visible(fr) && !ref.markers[m].visible(fr)));
  }
}

TEST(C3DRead, Sample16AllInvalidPointsAreNaN) {
  const Recording r = read_c3d(c3d("s16_basketball.c3d"));
  ASSERT_EQ(r.markers.size(), 22u);
  ASSERT_EQ(r.frames(), 34);
  EXPECT_NEAR(r.point_rate, 25.0, 1e-5) << "stored as a float";
  EXPECT_EQ(r.missing_samples(), 22 * 34);
  for (const auto& m : r.markers) EXPECT_TRUE(m.residual.array().isNaN().all());
  EXPECT_TRUE(has_warning(r, "POINT:UNITS is missing"));
}

TEST(C3DRead, BadParameterOffsetIsReportedAndRecovered) {
  const Recording r = read_c3d(c3d("badParameterOffset.c3d"));
  EXPECT_TRUE(has_warning(r, "ANALOG") || has_warning(r, "UNITS")) << "the damaged entry must be named";
  EXPECT_EQ(r.markers.size(), 41u);
  EXPECT_EQ(r.frames(), 111);
  EXPECT_NE(r.parameters.find("POINT", "LABELS"), nullptr);
  EXPECT_EQ(r.missing_samples() < 41 * 111, true);
}

TEST(C3DRead, GaitWithAnalogAndType4Plates) {
  const Recording r = read_c3d(c3d("Gait.c3d"));
  EXPECT_EQ(r.c3d.processor, C3DStorage::Processor::Dec);
  EXPECT_EQ(r.markers.size(), 33u);
  EXPECT_EQ(r.frames(), 487);
  EXPECT_DOUBLE_EQ(r.point_rate, 100.0);
  EXPECT_EQ(r.analogs.size(), 28u);
  EXPECT_DOUBLE_EQ(r.analog_rate, 1000.0);
  ASSERT_EQ(r.force_plates.size(), 2u);
  for (const auto& fp : r.force_plates) {
    EXPECT_EQ(fp.type, 4);
    EXPECT_GT(fp.force.row(2).maxCoeff(), 500.0) << "N: someone walks over each plate";
  }
}

TEST(C3DRead, Walking5MarkersAnalogAndPlates) {
  const Recording r = read_c3d(c3d("walking5.c3d"));
  EXPECT_EQ(r.markers.size(), 40u);
  EXPECT_EQ(r.frames(), 1103);
  EXPECT_DOUBLE_EQ(r.point_rate, 250.0);
  EXPECT_EQ(r.source_units, "mm");
  EXPECT_EQ(r.analog_samples(), 8824);
  EXPECT_DOUBLE_EQ(r.analog_rate, 2000.0);
  ASSERT_EQ(r.force_plates.size(), 2u);
  EXPECT_EQ(r.force_plates[0].type, 2);
  EXPECT_EQ(r.force_plates[1].type, 2);
  EXPECT_GE(r.find_marker("LHJC"), 0);
  EXPECT_GE(r.find_marker("RHJC"), 0);
}

TEST(C3DRead, MissingOrForeignFilesThrowOneLineErrors) {
  EXPECT_THROW(read_c3d(c3d("no_such_file.c3d")), InputError);
  const std::string text = "PathFileType\t4\t(X/Y/Z)\tx.trc\n" + std::string(600, 'a');
  try {
    read_c3d_memory(text.data(), text.size(), "x.trc");
    FAIL() << "a TRC text must not parse as C3D";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("not a C3D file"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

// c3d.org sample 35 stores Angle's unit as the Latin-1 degree sign (the byte
// 0xB0); `inspect --json` failed on it (nlohmann::json refuses invalid UTF-8).
// Every text the reader returns, and every parameter name and description,
// must now dump, and the unit must be the UTF-8 degree sign.
TEST(C3DRead, Latin1TextComesOutAsUtf8AndDumpsAsJson) {
  const Recording r = read_c3d(std::string(BODYTWIN_DATA_DIR) + "/dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d");
  const int angle = r.find_analog("Angle");
  ASSERT_GE(angle, 0);
  EXPECT_EQ(r.analogs[static_cast<std::size_t>(angle)].unit, "\u00B0");
  nlohmann::json j;  // what `bodytwin inspect --json` writes, and every parameter's text
  j["units"] = r.source_units;
  for (const auto& m : r.markers) j["markers"].push_back({m.name, m.description});
  for (const auto& a : r.analogs) j["analog"].push_back({a.label, a.unit, a.description});
  for (const auto& e : r.events) j["events"].push_back({e.label, e.context, e.description, e.subject});
  for (const auto& g : r.parameters.groups) {
    j["groups"].push_back({g.name, g.description});
    for (const auto& p : g.parameters) j["parameters"].push_back({p.name, p.description});
  }
  j["warnings"] = r.warnings;
  std::string text;
  EXPECT_NO_THROW(text = j.dump());
  EXPECT_NE(text.find("\u00B0"), std::string::npos) << "the degree sign, not a replacement";
}

// A C3D point with a blank label became a CSV column "_x" that `inspect` then
// rejected, and two points of one label made every lookup pick the first:
// each point now gets a name of its own, with a warning, and converts.
TEST(C3DRead, BlankAndRepeatedLabelsGetNamesOfTheirOwn) {
  Recording rec = read_c3d(c3d("walking5.c3d"));
  const std::string first = rec.markers[0].name;
  rec.markers[2].name = "";
  rec.markers[3].name = first;
  const Recording r = reread(rec);
  EXPECT_EQ(r.markers[2].name, "POINT3");
  EXPECT_EQ(r.markers[3].name, first + "_2");
  EXPECT_TRUE(has_warning(r,
                          "edited.c3d: POINT:LABELS has 1 blank label(s); those points are called POINT<n> by "
                          "their number (POINT3)"));
  EXPECT_TRUE(has_warning(r,
                          "edited.c3d: POINT:LABELS has 1 label(s) of an earlier point; each is renamed with a "
                          "suffix (point 4 '" +
                              first + "' is called " + first + "_2)"));
  const Recording csv = read_marker_csv_text(marker_csv_text(r), "converted.csv");
  EXPECT_EQ(csv.markers[2].name, "POINT3");
  EXPECT_EQ(csv.markers[3].name, first + "_2");
}

// BTK's Gait.c3d labels points 12 and 23 both RKNE.
TEST(C3DRead, GaitRepeatedLabelIsRenamed) {
  const Recording r = read_c3d(c3d("Gait.c3d"));
  EXPECT_EQ(r.markers[11].name, "RKNE");
  EXPECT_EQ(r.markers[22].name, "RKNE_2");
  EXPECT_TRUE(has_warning(r, "point 23 'RKNE' is called RKNE_2"));
}

// c3d.org sample 20 (PhaseSpace) has a parameter section without groups; the
// header alone describes its data. A real float file with its parameter
// blocks zeroed (header and data kept) must read as the original does, with
// unnamed markers and one warning saying so.
TEST(C3DRead, ParameterSectionWithoutGroupsIsReadFromTheHeader) {
  const std::string name = "s01_Eb015pr.c3d";
  const Recording original = read_c3d(c3d(name));
  ASSERT_EQ(original.source_units, "mm");
  ASSERT_TRUE(original.c3d.is_float);
  std::ifstream in(c3d(name), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1024u);
  const std::size_t pblock = static_cast<unsigned char>(bytes[0]);
  const std::size_t dblock = static_cast<unsigned char>(bytes[16]) | static_cast<unsigned char>(bytes[17]) << 8;
  ASSERT_GE(pblock, 2u);
  ASSERT_GT(dblock, pblock);
  std::fill(bytes.begin() + static_cast<long>((pblock - 1) * 512),
            bytes.begin() + static_cast<long>((dblock - 1) * 512), '\0');
  const std::string path = std::string(BODYTWIN_TEST_TMP) + "/no_parameter_groups.c3d";
  std::ofstream(path, std::ios::binary) << bytes;

  const Recording r = read_c3d(path);
  EXPECT_TRUE(r.parameters.groups.empty());
  EXPECT_TRUE(has_warning(r, "has no groups; the data are read from the header alone: markers are unnamed"));
  EXPECT_TRUE(has_warning(r, "lengths assumed in mm"));
  EXPECT_TRUE(has_warning(r, "assuming Intel")) << "the processor byte was zeroed too";
  EXPECT_EQ(r.source_units, "mm");
  ASSERT_EQ(original.markers.size(), 26u);
  ASSERT_EQ(r.markers.size(), 26u);
  EXPECT_EQ(r.markers[0].name, "M001");
  EXPECT_EQ(r.markers[1].name, "M002");
  EXPECT_EQ(r.markers[25].name, "M026");
  ASSERT_EQ(r.frames(), original.frames());
  EXPECT_EQ(r.first_frame, original.first_frame);
  EXPECT_DOUBLE_EQ(r.point_rate, original.point_rate);
  for (std::size_t m = 0; m < r.markers.size(); ++m)
    for (Eigen::Index f = 0; f < r.frames(); ++f) {
      const Eigen::Vector3f a = r.markers[m].position.col(f), b = original.markers[m].position.col(f);
      ASSERT_TRUE(a == b || (a.array().isNaN().all() && b.array().isNaN().all()))
          << "marker " << m << " frame " << f << ": " << a.transpose() << " vs " << b.transpose();
    }
  // Analog channels: unnamed, in raw counts (no ANALOG:SCALE/OFFSET).
  ASSERT_EQ(r.analogs.size(), original.analogs.size());
  ASSERT_GT(r.analogs.size(), 0u);
  EXPECT_EQ(r.analogs[0].label, "A001");
  EXPECT_DOUBLE_EQ(r.analog_rate, original.analog_rate);
  for (std::size_t c = 0; c < r.analogs.size(); ++c) {
    const AnalogChannel &raw = r.analogs[c], &a = original.analogs[c];
    ASSERT_EQ(raw.values.size(), a.values.size());
    for (Eigen::Index s = 0; s < raw.values.size(); ++s)
      ASSERT_NEAR((raw.values[s] - a.offset) * a.scale, a.values[s], 1e-5 * (1 + std::abs(a.values[s])))
          << "channel " << c << " sample " << s;
  }

  // A header that declares no data as well is still refused.
  bytes[2] = bytes[3] = bytes[4] = bytes[5] = '\0';  // header words 2 and 3: no points, no analog values
  try {
    read_c3d_memory(bytes.data(), bytes.size(), "empty.c3d");
    FAIL() << "a file without parameters nor data must not read";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("no parameter groups"), std::string::npos) << e.what();
  }
}
