// C3D writer: read -> write -> read gives identical data for every real file.
#include <gtest/gtest.h>

#include <cmath>

#include "calib/c3d.hpp"
#include "calib/trc.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;

namespace {

std::string c3d(const std::string& name) { return std::string(BODYTWIN_DATA_DIR) + "/c3d/" + name; }

// Bitwise-equal values, with NaN equal to NaN.
// Bitwise-equal values (NaN equal to NaN), in the storage precision of the arrays.
template <typename A, typename B>
bool same(const A& a, const B& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const auto x = a.data()[i], y = b.data()[i];
    if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
  }
  return true;
}

void expect_identical(const Recording& a, const Recording& b) {
  ASSERT_EQ(a.markers.size(), b.markers.size());
  EXPECT_EQ(a.frames(), b.frames());
  EXPECT_EQ(a.first_frame, b.first_frame);
  EXPECT_EQ(a.point_rate, b.point_rate);
  EXPECT_EQ(a.source_units, b.source_units);
  EXPECT_TRUE(same(a.time, b.time));
  for (std::size_t m = 0; m < a.markers.size(); ++m) {
    SCOPED_TRACE(a.markers[m].name);
    EXPECT_EQ(a.markers[m].name, b.markers[m].name);
    EXPECT_EQ(a.markers[m].description, b.markers[m].description);
    EXPECT_TRUE(same(a.markers[m].position, b.markers[m].position));
    EXPECT_TRUE(same(a.markers[m].residual, b.markers[m].residual));
    EXPECT_EQ(a.markers[m].cameras, b.markers[m].cameras);
  }
  ASSERT_EQ(a.analogs.size(), b.analogs.size());
  EXPECT_EQ(a.analog_rate, b.analog_rate);
  for (std::size_t c = 0; c < a.analogs.size(); ++c) {
    SCOPED_TRACE(a.analogs[c].label);
    EXPECT_EQ(a.analogs[c].label, b.analogs[c].label);
    EXPECT_EQ(a.analogs[c].unit, b.analogs[c].unit);
    EXPECT_TRUE(same(a.analogs[c].values, b.analogs[c].values));
  }
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t e = 0; e < a.events.size(); ++e) {
    EXPECT_EQ(a.events[e].label, b.events[e].label);
    EXPECT_EQ(a.events[e].context, b.events[e].context);
    EXPECT_FLOAT_EQ(static_cast<float>(a.events[e].time), static_cast<float>(b.events[e].time));
  }
  ASSERT_EQ(a.force_plates.size(), b.force_plates.size());
  for (std::size_t p = 0; p < a.force_plates.size(); ++p) {
    EXPECT_TRUE(same(a.force_plates[p].force, b.force_plates[p].force));
    EXPECT_TRUE(same(a.force_plates[p].cop, b.force_plates[p].cop));
    EXPECT_TRUE(same(a.force_plates[p].moment, b.force_plates[p].moment));
  }
  // Every group of the source survives (values of groups the writer does not regenerate too).
  for (const auto& g : a.parameters.groups) {
    ASSERT_NE(b.parameters.group(g.name), nullptr) << g.name;
    for (const auto& p : g.parameters) {
      const Parameter* q = b.parameters.find(g.name, p.name);
      ASSERT_NE(q, nullptr) << g.name << ":" << p.name;
      if (g.name == "SUBJECT" || g.name == "FORCE_PLATFORM") {
        EXPECT_EQ(q->numbers, p.numbers) << g.name << ":" << p.name;
        EXPECT_EQ(q->strings(), p.strings()) << g.name << ":" << p.name;
      }
    }
  }
}

}  // namespace

TEST(C3DWrite, EveryRealFileRoundTripsIdentically) {
  for (const char* f :
       {"sample01_Eb015pi.c3d", "s01_Eb015pr.c3d", "s01_Eb015si.c3d", "s01_Eb015sr.c3d", "s01_Eb015vi.c3d",
        "sample01_Eb015vr.c3d", "sample02_DEC_INT.C3D", "sample02_pc_real.c3d", "sample02_sgi_int.c3d",
        "sample02_sgi_real.c3d", "s02_pc_int.c3d", "s02_dec_real.c3d", "s08_TESTBPI.c3d", "s08_TESTDPI.c3d",
        "s16_basketball.c3d", "Gait.c3d", "walking5.c3d", "badParameterOffset.c3d"}) {
    SCOPED_TRACE(f);
    const Recording a = read_c3d(c3d(f));
    const std::string bytes = c3d_bytes(a);
    EXPECT_EQ(bytes.size() % 512, 0u);
    const Recording b = read_c3d_memory(bytes.data(), bytes.size(), "written.c3d");
    EXPECT_EQ(b.c3d.is_float, a.c3d.is_float);
    EXPECT_EQ(b.c3d.processor, C3DStorage::Processor::Intel);
    expect_identical(a, b);
    for (const auto& w : b.warnings)
      EXPECT_EQ(w.find("parameter section"), std::string::npos) << "the writer must produce a clean section: " << w;
  }
}

TEST(C3DWrite, ChangingStorageKeepsValuesWithinItsResolution) {
  const Recording a = read_c3d(c3d("sample01_Eb015pi.c3d"));
  C3DWriteOptions o;
  o.storage = C3DWriteOptions::Storage::Float;
  const std::string fbytes = c3d_bytes(a, o);
  const Recording f = read_c3d_memory(fbytes.data(), fbytes.size(), "float.c3d");
  EXPECT_TRUE(f.c3d.is_float);
  o.storage = C3DWriteOptions::Storage::Integer;
  const std::string ibytes = c3d_bytes(f, o);
  const Recording i = read_c3d_memory(ibytes.data(), ibytes.size(), "int.c3d");
  EXPECT_FALSE(i.c3d.is_float);
  for (std::size_t m = 0; m < a.markers.size(); ++m)
    for (Eigen::Index fr = 0; fr < a.frames(); ++fr) {
      ASSERT_EQ(a.markers[m].visible(fr), i.markers[m].visible(fr));
      if (a.markers[m].visible(fr)) {
        // Half a count of the new automatic scale (file mm -> m), plus the float intermediate.
        ASSERT_LE((a.markers[m].position.col(fr) - i.markers[m].position.col(fr)).cwiseAbs().maxCoeff(),
                  0.51 * i.c3d.point_scale * 1e-3);
      }
    }
}

TEST(C3DWrite, TrcToC3DToTrcKeepsMarkers) {
  const Recording a = read_trc(std::string(BODYTWIN_DATA_DIR) + "/trc/Knee.trc");
  const std::string bytes = c3d_bytes(a);  // float storage for non-C3D sources
  const Recording b = read_c3d_memory(bytes.data(), bytes.size(), "knee.c3d");
  ASSERT_EQ(b.markers.size(), 71u);
  ASSERT_EQ(b.frames(), 200);
  EXPECT_DOUBLE_EQ(b.point_rate, 200.0);
  for (std::size_t m = 0; m < 71; ++m)
    for (Eigen::Index f = 0; f < 200; ++f) {
      ASSERT_EQ(a.markers[m].visible(f), b.markers[m].visible(f));
      if (a.markers[m].visible(f)) {
        ASSERT_LT((a.markers[m].position.col(f) - b.markers[m].position.col(f)).cwiseAbs().maxCoeff(), 1e-6)
            << "float mm";
      }
    }
}

TEST(C3DWrite, LongRecordingUsesTrialFieldsAndManyLabels) {
  Recording r;
  r.point_rate = 100;
  std::vector<std::string> names;
  for (int i = 0; i < 260; ++i) names.push_back("M" + std::to_string(i));
  r.allocate_markers(names, 66000, false);
  for (auto& m : r.markers) m.position.setConstant(0.5);
  r.markers[259].position(2, 65999) = 1.25;
  const std::string bytes = c3d_bytes(r);
  const Recording b = read_c3d_memory(bytes.data(), bytes.size(), "long.c3d");
  ASSERT_EQ(b.frames(), 66000) << "more than the header's 16-bit frame words";
  ASSERT_EQ(b.markers.size(), 260u) << "LABELS + LABELS2";
  EXPECT_EQ(b.markers[259].name, "M259");
  EXPECT_DOUBLE_EQ(b.markers[259].position(2, 65999), 1.25);
  EXPECT_TRUE(b.warnings.empty()) << b.warnings.front();
}

TEST(C3DWrite, RefusesToOverwriteItsSource) {
  const std::string tmp = std::string(BODYTWIN_TEST_TMP) + "/rt_source.c3d";
  Recording r = read_c3d(c3d("s16_basketball.c3d"));
  write_c3d(r, tmp);
  const Recording again = read_c3d(tmp);
  EXPECT_THROW(write_c3d(again, tmp), InputError);
}

TEST(C3DWrite, AnEmptyTrialIsRefusedAndADataPointerPastTheEndIsAnError) {
  Recording empty;
  empty.point_rate = 100;
  empty.allocate_markers({"A"}, 0, false);
  EXPECT_THROW(c3d_bytes(empty), InputError) << "a C3D cannot say 0 frames: it would declare 1 and hold none";

  Recording r;
  r.point_rate = 100;
  r.allocate_markers({"A", "B"}, 20, false);
  for (auto& m : r.markers) m.position.setConstant(0.25f);
  std::string bytes = c3d_bytes(r);
  // Header word 9 (bytes 16-17, Intel order): the data section's 512-byte block, 1-based.
  const auto past_end = static_cast<unsigned>(bytes.size() / 512 + 3);
  bytes[16] = static_cast<char>(past_end & 0xFF);
  bytes[17] = static_cast<char>(past_end >> 8);
  try {
    read_c3d_memory(bytes.data(), bytes.size(), "pointer.c3d");
    FAIL() << "20 declared frames and none in the file must not read as an empty trial";
  } catch (const ParseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("pointer.c3d"), std::string::npos) << m;
    EXPECT_NE(m.find("declare 20 frames but the data section"), std::string::npos) << m;
  }
}
