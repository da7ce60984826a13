// The scaled subject's URDF export loads in orocos KDL and its
// fixed-base inverse dynamics agree with bodytwin's RNEA on the scaled model;
// walking5 has no head landmarks, so head and neck must get sensible defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "calib/scale_inputs.hpp"
#include "calib/scaling_export.hpp"
#include "core/atomic_file.hpp"
#include "model/deleva1996.hpp"
#include "model/kinematics.hpp"
#include "model/rnea.hpp"
#include "model/urdf.hpp"
#include "tests/model/dynamics_test_util.hpp"
#include "tests/support/kdl_oracle.hpp"

using namespace bodytwin;
using namespace bodytwin::calib;

namespace {
const std::string kData = BODYTWIN_DATA_DIR;

struct Walking5 {
  SubjectDescription subject;
  ScaledSubject scaled;
  std::string urdf;  ///< the model.urdf `bodytwin scale` writes
};

const Walking5& walking5() {
  static const Walking5 w = [] {
    Walking5 r;
    r.subject = load_subject(kData + "/subjects/walking5.yaml");
    r.scaled = scale_subject_files(r.subject);
    const std::string dir = std::string(BODYTWIN_TEST_TMP) + "/scaled_urdf_kdl";
    std::filesystem::remove_all(dir);
    write_scaling_outputs(r.subject, r.scaled, dir);
    r.urdf = read_file(dir + "/model.urdf");
    return r;
  }();
  return w;
}

const LengthReport& length_report(const ScaledSubject& sc, const std::string& name) {
  for (const auto& l : sc.lengths)
    if (l.name == name) return l;
  throw std::runtime_error("no length report " + name);
}
}  // namespace

TEST(ScaledUrdfKdl, Walking5InverseDynamicsAgreeWithKdlOnTheExportedUrdf) {
  const Walking5& w = walking5();
  const Model& model = w.scaled.model;
  const test::KdlOracle kdl(model, w.urdf);
  ASSERT_EQ(kdl.tree.getNrOfJoints(), 39u);
  Data data(model);
  std::mt19937 rng(61);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(39);
  for (int trial = 0; trial < 8; ++trial) {
    const Eigen::VectorXd q = test::random_q(model, rng);
    // The first trial is static: q̇ = q̈ = 0 isolates the gravity torques.
    const Eigen::VectorXd qd = trial ? test::random_vector(39, rng) : zero,
                          qdd = trial ? test::random_vector(39, rng) : zero;
    const Eigen::VectorXd tau = rnea(model, data, q, qd, qdd);
    const Eigen::VectorXd tau_kdl = kdl.inverse_dynamics(model, q, qd, qdd);
    EXPECT_LT(test::relative_error(tau, tau_kdl), 1e-9) << "trial " << trial;
  }
}

TEST(ScaledUrdfKdl, Walking5HeadAndNeckWithoutHeadLandmarksGetSensibleDefaults) {
  const Walking5& w = walking5();
  const ScaledSubject& sc = w.scaled;
  const double H = w.subject.stature_m, k = H / deleva1996_reference(Sex::Male).stature_m;
  const DeLevaRow& row = deleva1996_row(Sex::Male, "head");
  // Head length: De Leva's vertex to mid-gonion for this stature, reported as a default.
  const LengthReport& head = length_report(sc, "head");
  EXPECT_FALSE(head.measured);
  EXPECT_NEAR(head.value, row.length_mm / 1000 * k, 1e-12);
  EXPECT_EQ(head.source.rfind("default", 0), 0u) << head.source;
  EXPECT_NE(std::find(sc.default_segments.begin(), sc.default_segments.end(), "head"), sc.default_segments.end());
  // Neck: closes the stature, within a factor 1.5 of the stature-proportional one.
  const LengthReport& neck = length_report(sc, "neck");
  EXPECT_EQ(neck.source, "closes the stature (subject.stature_m minus the measured chain)");
  const double generic_neck = generic_dimensions(H, w.subject.mass_kg, Sex::Male).neck;
  std::printf("walking5: head %.1f mm, neck %.1f mm (stature-proportional %.1f mm)\n", head.value * 1000,
              neck.value * 1000, generic_neck * 1000);
  EXPECT_GT(neck.value, generic_neck / 1.5);
  EXPECT_LT(neck.value, generic_neck * 1.5);
  // So the standing model is as tall as the subject: vertex above the right sole.
  const Model& m = sc.model;
  Data d(m);
  forward_kinematics(m, d, Eigen::VectorXd::Zero(m.nv()));
  const int head_body = m.segments[m.segment_index("head")].body;
  const Eigen::Vector3d vertex = point_position(d, head_body, Eigen::Vector3d(0, 0, sc.dims.neck + sc.dims.head));
  const auto& heel = m.markers[m.marker_index("RHEEL_CONTACT")];
  const double sole = point_position(d, heel.body, heel.position).z();
  std::printf("walking5: standing model height %.4f m (stature %.4f m)\n", vertex.z() - sole, H);
  EXPECT_NEAR(vertex.z() - sole, H, 1e-3);
  // Head inertia from De Leva's head row on those lengths: mass share, centre
  // of mass 59.76 % of the head length below the vertex, radii of gyration.
  const SegmentInertial& hi = sc.dims.inertial.at("head");
  EXPECT_NEAR(hi.mass / w.subject.mass_kg, row.mass_pct / 100, 0.002);
  EXPECT_NEAR(hi.com.z(), sc.dims.neck + sc.dims.head * (1 - row.com_pct / 100), 1e-12);
  EXPECT_NEAR(hi.com.x(), 0.0, 1e-12);
  EXPECT_NEAR(hi.com.y(), 0.0, 1e-12);
  const double L = sc.dims.head;
  EXPECT_NEAR(hi.inertia_com(2, 2), hi.mass * std::pow(row.r_long_pct / 100 * L, 2), 1e-12);
  EXPECT_NEAR(hi.inertia_com(0, 0), hi.mass * std::pow(row.r_sag_pct / 100 * L, 2), 1e-12);
  // And the exported URDF carries exactly that head.
  const Model back = parse_urdf(w.urdf, "model.urdf");
  EXPECT_NEAR(back.I[head_body].m, hi.mass, 1e-9);
  EXPECT_LT((back.I[head_body].com() - hi.com).norm(), 1e-9);
}
