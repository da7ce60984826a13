// URDF import/export: template round trip, a third-party floating-base URDF,
// malformed files rejected with a clear message.
#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"
#include "model/urdf.hpp"

using namespace bodytwin;

namespace {
const std::string kData = BODYTWIN_DATA_DIR;

void expect_same_model(const Model& a, const Model& b) {
  ASSERT_EQ(a.nv(), b.nv());
  for (int i = 0; i < a.nv(); ++i) {
    SCOPED_TRACE(a.dof_name[i]);
    EXPECT_EQ(a.dof_name[i], b.dof_name[i]);
    EXPECT_EQ(a.body_name[i], b.body_name[i]);
    EXPECT_EQ(a.parent[i], b.parent[i]);
    EXPECT_EQ(a.joint_type[i], b.joint_type[i]);
    EXPECT_LE((a.axis[i] - b.axis[i]).norm(), 1e-15);
    EXPECT_LE((a.X_tree[i].E - b.X_tree[i].E).norm(), 1e-14);
    EXPECT_LE((a.X_tree[i].r - b.X_tree[i].r).norm(), 1e-15);
    EXPECT_NEAR(a.body_inertia[i].m, b.body_inertia[i].m, 1e-15);
    EXPECT_LE((a.body_inertia[i].h - b.body_inertia[i].h).norm(), 1e-14);
    EXPECT_LE((a.body_inertia[i].I - b.body_inertia[i].I).norm(), 1e-14);
    EXPECT_EQ(a.q_min[i], b.q_min[i]);
    EXPECT_EQ(a.q_max[i], b.q_max[i]);
  }
  ASSERT_EQ(a.markers.size(), b.markers.size());
  for (size_t k = 0; k < a.markers.size(); ++k) {
    EXPECT_EQ(a.markers[k].name, b.markers[k].name);
    EXPECT_EQ(a.markers[k].body, b.markers[k].body);
    EXPECT_LE((a.markers[k].position - b.markers[k].position).norm(), 1e-15);
  }
  ASSERT_EQ(a.groups.size(), b.groups.size());
  for (size_t k = 0; k < a.groups.size(); ++k) {
    EXPECT_EQ(a.groups[k].name, b.groups[k].name);
    EXPECT_EQ(a.groups[k].dofs, b.groups[k].dofs);
    EXPECT_EQ(a.groups[k].rotation_order, b.groups[k].rotation_order);
  }
  ASSERT_EQ(a.segments.size(), b.segments.size());
  for (size_t k = 0; k < a.segments.size(); ++k) EXPECT_EQ(a.segments[k].body, b.segments[k].body);
}

std::string error_of(const std::string& xml) {
  try {
    parse_urdf(xml, "broken.urdf");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

const char* kHeader = "<?xml version=\"1.0\"?>\n";
}  // namespace

TEST(Urdf, TemplateRoundTripReproducesEverything) {
  const Model m = fullbody_template();
  const std::string xml = to_urdf(m);
  const Model back = parse_urdf(xml, "template.urdf");
  expect_same_model(m, back);
  EXPECT_NEAR(back.total_mass(), 75.0, 1e-12);
}

TEST(Urdf, RpyConversionIsExactAwayFromAndAtGimbalLock) {
  for (const Eigen::Vector3d& rpy :
       {Eigen::Vector3d(0.3, -0.4, 2.9), Eigen::Vector3d(-2.0, 1.2, -0.1), Eigen::Vector3d(0.0, M_PI / 2, 0.4)}) {
    const Eigen::Matrix3d R = rotation_from_rpy(rpy);
    EXPECT_LE((rotation_from_rpy(rpy_from_rotation(R)) - R).norm(), 1e-12);
  }
}

TEST(Urdf, ThirdPartyFloatingBaseRobotLoads) {
  std::vector<std::string> warnings;
  const Model m = load_urdf(kData + "/urdf/r2d2.urdf", {}, &warnings);
  // Root link base_link has mass: a 6-DoF floating root is added, then 8 movable joints.
  EXPECT_EQ(m.nv(), 14);
  EXPECT_EQ(m.dof_name[0], "root_tx");
  EXPECT_EQ(m.body_name[5], "base_link");
  EXPECT_NEAR(m.total_mass(), 65.25, 1e-12);  // fixed links (legs, bases, box, tips) merged
  const int grip = m.require_dof("gripper_extension");
  EXPECT_EQ(m.joint_type[grip], JointType::Prismatic);
  EXPECT_DOUBLE_EQ(m.q_min[grip], -0.38);
  EXPECT_DOUBLE_EQ(m.q_max[grip], 0.0);
  EXPECT_DOUBLE_EQ(m.qd_max[grip], 0.5);
  EXPECT_TRUE(std::isinf(m.q_max[m.require_dof("head_swivel")]));
  EXPECT_DOUBLE_EQ(m.q_max[m.require_dof("left_gripper_joint")], 0.548);
  // The right gripper axis is (0, 0, -1) in the file.
  EXPECT_LE((m.axis[m.require_dof("right_gripper_joint")] - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  // Wheel joints hang from fixed links: their joint origins include the fixed chain
  // base_link -> right_leg (0.22, 0, 0.25) -> right_base (0, 0, -0.6).
  const int w = m.require_dof("right_front_wheel_joint");
  EXPECT_EQ(m.parent[w], 5);
  EXPECT_LE((m.X_tree[w].r - Eigen::Vector3d(0.22, 0.133333333333, 0.25 - 0.6 - 0.085)).norm(), 1e-12);
  // Whole-body centre of mass at q = 0, by hand from the file: sum(m_i c_i) / 65.25.
  Data d(m);
  forward_kinematics(m, d, Eigen::VectorXd::Zero(m.nv()));
  const Eigen::Vector3d com = center_of_mass(m, d);
  const double mz = 10 * 0 + 10 * (0.25 - 0.3) * 2 + 10 * (0.25 - 0.6) * 2 + 4 * (0.25 - 0.6 - 0.085) + 0.25 * 0.2 +
                    10 * 0.3 + 1 * (0.3 + 0.1414);
  EXPECT_NEAR(com.z(), mz / 65.25, 1e-9);
  // Fixed base on request.
  UrdfOptions fixed;
  fixed.base = UrdfOptions::Base::Fixed;
  EXPECT_EQ(load_urdf(kData + "/urdf/r2d2.urdf", fixed).nv(), 8);
}

TEST(Urdf, ThirdPartyRoundTripKeepsDynamicsRelevantData) {
  const Model m = load_urdf(kData + "/urdf/r2d2.urdf");
  const Model back = parse_urdf(to_urdf(m), "r2d2-again.urdf");
  ASSERT_EQ(back.nv(), m.nv());
  for (int i = 0; i < m.nv(); ++i) {
    EXPECT_NEAR(back.I[i].m, m.I[i].m, 1e-12);
    EXPECT_LE((back.I[i].I - m.I[i].I).norm(), 1e-12);
    EXPECT_LE((back.X_tree[i].r - m.X_tree[i].r).norm(), 1e-12);
  }
}

TEST(Urdf, MalformedFilesAreRejectedWithAClearMessage) {
  EXPECT_NE(error_of("<robot name='x'><link name='a'>").find("broken.urdf: not well-formed XML at line"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kHeader) + "<model/>").find("no <robot> element"), std::string::npos);
  // A joint whose child link does not exist: urdfdom's reason is passed on.
  const std::string missing = error_of(std::string(kHeader) +
                                       "<robot name='r'><link name='a'/><joint name='j' type='revolute'>"
                                       "<parent link='a'/><child link='nowhere'/><axis xyz='0 0 1'/>"
                                       "<limit lower='0' upper='1' effort='1' velocity='1'/></joint></robot>");
  EXPECT_NE(missing.find("broken.urdf: invalid URDF"), std::string::npos) << missing;
  EXPECT_NE(missing.find("nowhere"), std::string::npos) << missing;
  const std::string planar = error_of(std::string(kHeader) +
                                      "<robot name='r'><link name='a'/><link name='b'><inertial><mass value='1'/>"
                                      "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>"
                                      "<joint name='p' type='planar'><parent link='a'/><child link='b'/>"
                                      "<axis xyz='0 0 1'/></joint></robot>");
  EXPECT_NE(planar.find("joint 'p'"), std::string::npos) << planar;
  const std::string bad_inertia =
      error_of(std::string(kHeader) +
               "<robot name='r'><link name='a'/><link name='b'><inertial><mass value='1'/>"
               "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='5'/></inertial></link>"
               "<joint name='j' type='continuous'><parent link='a'/><child link='b'/>"
               "<axis xyz='0 0 1'/></joint></robot>");
  EXPECT_NE(bad_inertia.find("link 'b'"), std::string::npos) << bad_inertia;
  EXPECT_NE(bad_inertia.find("triangle"), std::string::npos) << bad_inertia;
  EXPECT_THROW(load_urdf(kData + "/urdf/does-not-exist.urdf"), InputError);
}

// Joints a->b, b->c, c->b: b has two parents and b, c form a loop. The loader
// used to walk the loop forever while its memory grew.
TEST(Urdf, JointLoopsAndTwoParentsAreRejectedNotWalkedForever) {
  const auto joint = [](const char* name, const char* parent, const char* child) {
    return std::string("<joint name='") + name + "' type='continuous'><parent link='" + parent + "'/><child link='" +
           child + "'/><axis xyz='0 0 1'/></joint>";
  };
  const std::string links = "<link name='a'/><link name='b'/><link name='c'/>";
  const std::string loop = error_of(std::string(kHeader) + "<robot name='r'>" + links + joint("ab", "a", "b") +
                                    joint("bc", "b", "c") + joint("cb", "c", "b") + "</robot>");
  EXPECT_NE(loop.find("broken.urdf"), std::string::npos) << loop;
  EXPECT_NE(loop.find("exactly one parent"), std::string::npos) << loop;
  const std::string two_parents = error_of(std::string(kHeader) + "<robot name='r'>" + links + joint("ab", "a", "b") +
                                           joint("ac", "a", "c") + joint("bc", "b", "c") + "</robot>");
  EXPECT_FALSE(two_parents.empty());
  // Found by the URDF fuzzer: a loop with a malformed joint after it. urdfdom
  // had linked the loop when it gave up on that joint, and never freed it (a
  // leak under LeakSanitizer); the loop is now refused before urdfdom reads it.
  const std::string leaky =
      error_of(std::string(kHeader) + "<robot name='r'>" + links + joint("ab", "a", "b") + joint("bc", "b", "c") +
               joint("ca", "c", "a") + "<joint name='z' type='fixed'><parent link='a'/></joint></robot>");
  EXPECT_NE(leaky.find("broken.urdf: joint 'ca' closes a loop of joints through link 'a'"), std::string::npos) << leaky;
}

namespace {
/// r2d2.urdf with `from` (first occurrence, in base_link) replaced by `to`, imported; the error, or "".
std::string r2d2_error(const std::string& from, const std::string& to) {
  std::string xml = bodytwin::read_file(kData + "/urdf/r2d2.urdf");
  const auto at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  try {
    parse_urdf(xml.replace(at, from.size(), to), "r2d2.urdf");
  } catch (const Error& e) {
    EXPECT_NE(dynamic_cast<const ModelError*>(&e), nullptr) << e.what();
    return e.what();
  }
  return "";
}
}  // namespace

// urdfdom reads a mass or inertia it cannot parse as 0 and goes on: r2d2's
// base_link with mass "nan" became massless and the base turned fixed.
TEST(Urdf, NonNumericNegativeAndImplausibleMassesAndInertiasNameTheLink) {
  const std::string mass = "<mass value=\"10\"/>";
  for (const char* bad : {"nan", "inf", "ten", "1e999", ""}) {
    const std::string e = r2d2_error(mass, std::string("<mass value=\"") + bad + "\"/>");
    EXPECT_EQ(e, std::string("r2d2.urdf: link 'base_link': mass value=\"") + bad +
                     "\" is not a finite number; give it in kg");
  }
  EXPECT_EQ(r2d2_error(mass, "<mass value=\"-1\"/>"),
            "r2d2.urdf: link 'base_link': mass -1 is negative; give it in kg");
  EXPECT_EQ(r2d2_error(mass, "<mass value=\"1e12\"/>"),
            "r2d2.urdf: link 'base_link': mass 1e12 kg is more than 10000 kg, implausible for one link; check the "
            "unit (URDF masses are in kg)");
  EXPECT_EQ(r2d2_error(mass, "<mass/>"), "r2d2.urdf: link 'base_link': <mass> has no value attribute; give it in kg");
  const std::string ixx = "ixx=\"1.0\"";
  EXPECT_EQ(r2d2_error(ixx, "ixx=\"nan\""),
            "r2d2.urdf: link 'base_link': inertia ixx=\"nan\" is not a finite number; give it in kg·m²");
  EXPECT_EQ(r2d2_error(ixx, "ixx=\"-1\""),
            "r2d2.urdf: link 'base_link': inertia ixx=-1 is negative; a moment of inertia is >= 0 kg·m²");
  EXPECT_EQ(r2d2_error(ixx, "ixx=\"1e9\""),
            "r2d2.urdf: link 'base_link': inertia ixx=1e9 kg·m² is beyond 1000000, implausible for one link; check "
            "the unit (URDF inertias are in kg·m²)");
  EXPECT_EQ(r2d2_error(ixx, ""), "r2d2.urdf: link 'base_link': <inertia> has no ixx attribute; give it in kg·m²");
  EXPECT_EQ(r2d2_error(mass, "<mass value=\"10000\"/>"), "") << "the limit itself is accepted";
}

// 50 000 nested elements overflowed the stack of TinyXML's recursive parser.
TEST(Urdf, DeeplyNestedXmlIsRefusedBeforeParsing) {
  std::string xml = std::string(kHeader) + "<robot name='r'>\n<link name='a'/>";
  for (int i = 0; i < 50000; ++i) xml += "<a>";
  for (int i = 0; i < 50000; ++i) xml += "</a>";
  xml += "</robot>\n";
  EXPECT_EQ(error_of(xml),
            "broken.urdf: line 3: XML elements nested more than 1000 deep (a URDF needs fewer than 10); the file is "
            "damaged or not a URDF");
  std::string fine = std::string(kHeader) + "<robot name='r'><link name='a'/><!-- <<<<< -->" +
                     "<link name='b' note='<x>'><visual><geometry><box size='1 1 1'/></geometry></visual></link>";
  for (int i = 0; i < 999; ++i) fine += "<a>";  // 1000 with <robot>: the limit itself
  for (int i = 0; i < 999; ++i) fine += "</a>";
  EXPECT_EQ(error_of(fine + "</robot>").find("nested"), std::string::npos);
}

// Found by the URDF fuzzer: TinyXML steps over a UTF-8 lead byte's whole
// sequence, so a document ending in a truncated sequence (here the lead byte
// of a 4-byte one) made it read past the end of the text, wherever the next
// zero byte happened to be. Now a clear error (the elements are not closed).
TEST(Urdf, ATruncatedUtf8SequenceAtTheEndIsAnError) {
  for (const char* tail : {"\xf3", "\xf3 ", "\xe2\x82", "<a\xf3"}) {
    const std::string text = std::string(kHeader) + "<robot name='r'><link name='a'/>" + tail;
    EXPECT_NE(error_of(text).find("broken.urdf: not well-formed XML"), std::string::npos) << text;
  }
}
