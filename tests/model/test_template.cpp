// The 39-DoF full-body template: structure, mass, geometry and DoF signs.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"

using namespace bodytwin;
using Eigen::Vector3d;

namespace {
Vector3d origin_of(const Model& m, const Data& d, const std::string& segment) {
  return body_pose(d, m.segments[m.segment_index(segment)].body).p;
}
Vector3d marker_pos(const Model& m, const Data& d, const std::string& name) {
  const auto& mk = m.markers[m.marker_index(name)];
  return point_position(d, mk.body, mk.position);
}
}  // namespace

TEST(Template, HasTheDocumentedStructure) {
  const Model m = fullbody_template();
  EXPECT_EQ(m.nv(), 39);
  int rot = 0;
  for (auto t : m.joint_type) rot += t == JointType::Revolute;
  EXPECT_EQ(rot, 36);  // 33 anatomical + 3 root rotations
  EXPECT_EQ(m.segments.size(), 16u);
  std::set<std::string> names(m.dof_name.begin(), m.dof_name.end());
  EXPECT_EQ(names.size(), 39u);
  for (const char* dof :
       {"lumbar_flexion", "thoracic_bending", "neck_rotation", "shoulder_adduction_l", "elbow_flexion_r", "pronation_l",
        "wrist_flexion_r", "hip_rotation_l", "knee_flexion_r", "ankle_inversion_l"})
    EXPECT_GE(m.dof_index(dof), 0) << dof;
  // Per-group DoF counts from the issue: lumbar 3, thoracic 3, neck 3; shoulder 3, elbow 1,
  // pronation 1, wrist 1, hip 3, knee 1, ankle 2.
  std::map<std::string, size_t> expected = {{"root", 6},       {"lumbar", 3},  {"thoracic", 3},     {"neck", 3},
                                            {"shoulder_l", 3}, {"elbow_l", 1}, {"radioulnar_l", 1}, {"wrist_l", 1},
                                            {"hip_r", 3},      {"knee_r", 1},  {"ankle_r", 2}};
  for (const auto& g : m.groups)
    if (expected.count(g.name)) EXPECT_EQ(g.dofs.size(), expected[g.name]) << g.name;
  EXPECT_EQ(m.groups.size(), 4u + 2u * 7u);
  EXPECT_THROW(m.require_dof("hip_flexion"), ModelError);
}

TEST(Template, MassIsExactAndSegmentsFollowDeLeva) {
  for (Sex sex : {Sex::Male, Sex::Female}) {
    const Model m = build_fullbody_model(generic_dimensions(1.68, 61.3, sex));
    EXPECT_NEAR(m.total_mass(), 61.3, 1e-12);
    const double thigh = m.I[m.segments[m.segment_index("thigh_l")].body].m;
    EXPECT_NEAR(thigh / 61.3 * 100, deleva1996_row(sex, "thigh").mass_pct, 0.01);
  }
}

TEST(Template, NeutralPoseStandsOnTheGroundWithTheRightStature) {
  const Model m = fullbody_template();
  Data d(m);
  forward_kinematics(m, d, Eigen::VectorXd::Zero(m.nv()));
  for (const char* c : {"LHEEL_CONTACT", "RTOE_CONTACT"}) EXPECT_NEAR(marker_pos(m, d, c).z(), 0.0, 1e-12) << c;
  // Vertex = neck joint + neck + head length.
  const auto dims = generic_dimensions();
  const double vertex = origin_of(m, d, "head").z() + dims.neck + dims.head;
  EXPECT_NEAR(vertex, 1.75, 1e-12);
  // Left is +y.
  EXPECT_GT(origin_of(m, d, "thigh_l").y(), 0);
  EXPECT_LT(origin_of(m, d, "upper_arm_r").y(), 0);
  // The centre of mass of a standing man is at about 55-57 % of stature (Winter 2009, Table 4.1 sums).
  const double com_ratio = center_of_mass(m, d).z() / 1.75;
  EXPECT_GT(com_ratio, 0.53);
  EXPECT_LT(com_ratio, 0.59);
}

TEST(Template, PositiveAnglesMoveSegmentsTheAnatomicalWay) {
  const Model m = fullbody_template();
  Data d0(m), d(m);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
  forward_kinematics(m, d0, zero);
  auto moved = [&](const std::string& dof, double angle, const std::string& marker) {
    Eigen::VectorXd q = zero;
    q[m.require_dof(dof)] = angle;
    forward_kinematics(m, d, q);
    return Vector3d(marker_pos(m, d, marker) - marker_pos(m, d0, marker));
  };
  EXPECT_GT(moved("hip_flexion_r", 0.5, "RKNE").x(), 0.1);     // knee forward
  EXPECT_LT(moved("knee_flexion_l", 0.5, "LANK").x(), -0.1);   // ankle backward
  EXPECT_GT(moved("ankle_flexion_r", 0.3, "RTOE").z(), 0.02);  // toes up (dorsiflexion)
  EXPECT_GT(moved("shoulder_flexion_l", 0.5, "LFIN").x(), 0.1);
  EXPECT_GT(moved("elbow_flexion_r", 0.5, "RFIN").x(), 0.05);
  EXPECT_GT(moved("lumbar_flexion", 0.3, "LFHD").x(), 0.1);    // trunk forward
  EXPECT_LT(moved("lumbar_bending", 0.3, "LFHD").y(), -0.1);   // bends to the right
  EXPECT_GT(moved("hip_adduction_r", 0.3, "RANK").y(), 0.1);   // right foot towards the midline (+y)
  EXPECT_LT(moved("hip_adduction_l", 0.3, "LANK").y(), -0.1);  // left foot towards the midline (-y)
  EXPECT_GT(moved("hip_rotation_r", 0.4, "RTOE").y(), 0.02);   // right toes turn in
  EXPECT_LT(moved("hip_rotation_l", 0.4, "LTOE").y(), -0.02);
  EXPECT_GT(moved("root_tilt", 0.3, "C7").x(), 0.1);  // whole body leans forward
}

TEST(Template, RejectsNonPhysicalDimensions) {
  auto dims = generic_dimensions();
  dims.thigh[0] = -0.1;
  EXPECT_THROW(build_fullbody_model(dims), ModelError);
  EXPECT_THROW(generic_dimensions(0.1, 75), InputError);
  EXPECT_THROW(generic_dimensions(1.75, -3), InputError);
  auto dims2 = generic_dimensions();
  dims2.inertial.erase("head");
  EXPECT_THROW(build_fullbody_model(dims2), ModelError);
}

TEST(DeLeva1996, TablesAreCompleteAndConsistent) {
  for (Sex sex : {Sex::Male, Sex::Female}) {
    EXPECT_EQ(deleva1996_table(sex).size(), 21u);
    double sum = deleva1996_row(sex, "head").mass_pct + deleva1996_row(sex, "trunk").mass_pct;
    for (const char* s : {"upper_arm", "forearm", "hand", "thigh", "shank", "foot"})
      sum += 2 * deleva1996_row(sex, s).mass_pct;
    EXPECT_NEAR(sum, sex == Sex::Male ? 100.00 : 99.99, 1e-9);
    const double parts = deleva1996_row(sex, "upper_trunk").mass_pct + deleva1996_row(sex, "middle_trunk").mass_pct +
                         deleva1996_row(sex, "lower_trunk").mass_pct;
    EXPECT_NEAR(parts, deleva1996_row(sex, "trunk").mass_pct, 1e-9);
  }
  // Spot checks against the paper's Table 4 (and the two typos seen in public copies).
  EXPECT_DOUBLE_EQ(deleva1996_row(Sex::Female, "head").mass_pct, 6.68);
  EXPECT_DOUBLE_EQ(deleva1996_row(Sex::Female, "foot").r_long_pct, 13.9);
  EXPECT_DOUBLE_EQ(deleva1996_row(Sex::Male, "shank", "KJC-SPHY").length_mm, 427.7);
  EXPECT_THROW(deleva1996_row(Sex::Male, "tail"), InputError);
  EXPECT_THROW(deleva1996_row(Sex::Male, "shank", "KJC-XYZ"), InputError);
}

// De Leva's reference subjects (male 1.741 m / 73.0 kg, female 1.735 m / 61.9 kg) built with the
// generic dimensions must reproduce Table 4: every segment's length, mass, CM position and radii.
TEST(DeLeva1996, ReferenceSubjectsReproduceTable4) {
  struct Check {
    const char* segment;  // model segment
    const char* row;      // De Leva row
    double first_end_z;   // z of the first-named endpoint in the segment frame, in segment lengths
    double direction;     // +1: the second endpoint lies above the first, -1 below
  };
  // Trunk parts have their frame at the lower end (first endpoint one length above); limbs at the
  // proximal end (first endpoint = origin).
  const std::vector<Check> checks = {{"pelvis", "lower_trunk", 1, -1},      {"middle_trunk", "middle_trunk", 1, -1},
                                     {"upper_trunk", "upper_trunk", 1, -1}, {"upper_arm_l", "upper_arm", 0, -1},
                                     {"forearm_r", "forearm", 0, -1},       {"hand_l", "hand", 0, -1},
                                     {"thigh_r", "thigh", 0, -1},           {"shank_l", "shank", 0, -1}};
  for (Sex sex : {Sex::Male, Sex::Female}) {
    const auto ref = deleva1996_reference(sex);
    const auto dims = generic_dimensions(ref.stature_m, ref.mass_kg, sex);
    const double norm = sex == Sex::Male ? 1.0 : 100.0 / 99.99;  // female percentages sum to 99.99 %
    const std::map<std::string, double> lengths = {
        {"pelvis", dims.lower_trunk},       {"middle_trunk", dims.middle_trunk}, {"upper_trunk", dims.upper_trunk},
        {"upper_arm_l", dims.upper_arm[0]}, {"forearm_r", dims.forearm[1]},      {"hand_l", dims.hand[0]},
        {"thigh_r", dims.thigh[1]},         {"shank_l", dims.shank[0]}};
    for (const auto& c : checks) {
      SCOPED_TRACE(std::string(to_string(sex)) + " " + c.segment);
      const auto& row = deleva1996_row(sex, c.row);
      const double L = lengths.at(c.segment);
      EXPECT_NEAR(L * 1000, row.length_mm, 1e-9);
      const auto& s = dims.inertial.at(c.segment);
      EXPECT_NEAR(s.mass, row.mass_pct / 100 * ref.mass_kg * norm, 1e-12);
      const double com_from_first = (s.com.z() - c.first_end_z * L) * c.direction;
      EXPECT_NEAR(com_from_first / L * 100, row.com_pct, 1e-9);
      EXPECT_NEAR(s.com.head<2>().norm(), 0.0, 1e-15);
      EXPECT_NEAR(std::sqrt(s.inertia_com(0, 0) / s.mass) / L * 100, row.r_sag_pct, 1e-9);
      EXPECT_NEAR(std::sqrt(s.inertia_com(1, 1) / s.mass) / L * 100, row.r_trans_pct, 1e-9);
      EXPECT_NEAR(std::sqrt(s.inertia_com(2, 2) / s.mass) / L * 100, row.r_long_pct, 1e-9);
    }
    // Foot: HEEL -> TTIP along +x; radii about x (long), y (transverse), z (sagittal).
    const auto& foot = dims.inertial.at("foot_r");
    const auto& fr = deleva1996_row(sex, "foot");
    EXPECT_NEAR(dims.foot_length[1] * 1000, fr.length_mm, 1e-9);
    EXPECT_NEAR((foot.com.x() + dims.heel_offset[1]) / dims.foot_length[1] * 100, fr.com_pct, 1e-9);
    EXPECT_NEAR(std::sqrt(foot.inertia_com(0, 0) / foot.mass) / dims.foot_length[1] * 100, fr.r_long_pct, 1e-9);
    EXPECT_NEAR(std::sqrt(foot.inertia_com(2, 2) / foot.mass) / dims.foot_length[1] * 100, fr.r_sag_pct, 1e-9);
    // Head: VERT -> MIDG, VERT at neck + head above the neck joint.
    const auto& head = dims.inertial.at("head");
    const auto& hr = deleva1996_row(sex, "head");
    EXPECT_NEAR(((dims.neck + dims.head) - head.com.z()) / dims.head * 100, hr.com_pct, 1e-9);
    EXPECT_NEAR(dims.head * 1000, hr.length_mm, 1e-9);
  }
}

TEST(DeLeva1996, AlternativeEndpointRowsAreUsedWhenNamed) {
  auto dims = generic_dimensions(1.80, 80.0, Sex::Male);
  dims.deleva_endpoints["shank"] = "KJC-AJC";
  apply_deleva_inertia(dims);
  const auto& row = deleva1996_row(Sex::Male, "shank", "KJC-AJC");
  const auto& s = dims.inertial.at("shank_r");
  EXPECT_NEAR(-s.com.z() / dims.shank[1] * 100, row.com_pct, 1e-9);
  EXPECT_NEAR(std::sqrt(s.inertia_com(0, 0) / s.mass) / dims.shank[1] * 100, row.r_sag_pct, 1e-9);
  dims.deleva_endpoints["shank"] = "KJC-XYZ";
  EXPECT_THROW(apply_deleva_inertia(dims), InputError);
}

TEST(Template, MeasuredHipAndShoulderCentresPlaceTheJoints) {
  auto dims = generic_dimensions();
  dims.hip_centres = std::array<Vector3d, 2>{Vector3d(-0.01, 0.09, -0.02), Vector3d(0.005, -0.085, -0.01)};
  dims.shoulder_centres = std::array<Vector3d, 2>{Vector3d(-0.02, 0.19, 0.15), Vector3d(-0.03, -0.18, 0.14)};
  const Model m = build_fullbody_model(dims);
  Data d(m);
  forward_kinematics(m, d, Eigen::VectorXd::Zero(m.nv()));
  const Vector3d pelvis = origin_of(m, d, "pelvis"), upper = origin_of(m, d, "upper_trunk");
  EXPECT_TRUE((origin_of(m, d, "thigh_l") - pelvis).isApprox((*dims.hip_centres)[0], 1e-12));
  EXPECT_TRUE((origin_of(m, d, "thigh_r") - pelvis).isApprox((*dims.hip_centres)[1], 1e-12));
  EXPECT_TRUE((origin_of(m, d, "upper_arm_r") - upper).isApprox((*dims.shoulder_centres)[1], 1e-12));
  // The right sole still touches the ground.
  EXPECT_NEAR(marker_pos(m, d, "RHEEL_CONTACT").z(), 0.0, 1e-12);
  dims.hip_centres->at(0).x() = std::nan("");
  EXPECT_THROW(build_fullbody_model(dims), ModelError);
}
