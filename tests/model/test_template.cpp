// The 39-DoF full-body template: structure, mass, geometry and DoF signs.
#include <gtest/gtest.h>

#include <set>

#include "model/error.hpp"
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
  for (const char* dof : {"lumbar_flexion", "thoracic_bending", "neck_rotation", "shoulder_adduction_l",
                          "elbow_flexion_r", "pronation_l", "wrist_flexion_r", "hip_rotation_l", "knee_flexion_r",
                          "ankle_inversion_l"})
    EXPECT_GE(m.dof_index(dof), 0) << dof;
  // Per-group DoF counts from the issue: lumbar 3, thoracic 3, neck 3; shoulder 3, elbow 1,
  // pronation 1, wrist 1, hip 3, knee 1, ankle 2.
  std::map<std::string, size_t> expected = {{"root", 6},       {"lumbar", 3},  {"thoracic", 3},   {"neck", 3},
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
  EXPECT_GT(moved("root_tilt", 0.3, "C7").x(), 0.1);           // whole body leans forward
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
