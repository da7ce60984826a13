// Label-map YAML and the landmark registration.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "calib/mri/label_map.hpp"
#include "calib/mri/voxel_inertia.hpp"
#include "core/error.hpp"

namespace bodytwin::mri {
namespace {

TEST(MriLabelMap, ParsesLabelsDensitiesCutsAndLandmarks) {
  const LabelMap m = parse_label_map(R"(
labels:
  88: {segment: thigh_l, tissue: whole_bone}
  3: {segment: thigh_l, tissue: muscle}
  7: {segment: leg_r, tissue: my_tissue}
densities: {my_tissue: 1111, muscle: 1060}
cuts:
  - {segment: leg_r, point_m: [0, 0, 0.45], normal: [0, 0, 2], positive: thigh_r, negative: shank_r}
landmarks:
  thigh_l:
    - {scanner_m: [0.1, 0.2, 0.3], model_m: [0, 0, 0]}
    - {scanner_m: [0.1, 0.2, 0.0], marker: LKNE}
)",
                                     "map.yaml");
  ASSERT_EQ(m.labels.size(), 3u);
  EXPECT_EQ(m.labels.at(88).segment, "thigh_l");
  EXPECT_EQ(m.labels.at(88).tissue, "whole_bone");
  EXPECT_DOUBLE_EQ(m.density("my_tissue"), 1111);
  EXPECT_DOUBLE_EQ(m.density("muscle"), 1060);  // override of the literature default
  EXPECT_DOUBLE_EQ(m.density("cortical_bone"), 1920);
  ASSERT_EQ(m.cuts.size(), 1u);
  EXPECT_NEAR(m.cuts[0].normal.z(), 1.0, 1e-15);  // normalised
  EXPECT_EQ(m.cuts[0].negative, "shank_r");
  ASSERT_EQ(m.landmarks.at("thigh_l").size(), 2u);
  EXPECT_TRUE(m.landmarks.at("thigh_l")[0].has_model_point);
  EXPECT_EQ(m.landmarks.at("thigh_l")[1].marker, "LKNE");
  EXPECT_THROW(m.density("unobtainium"), InputError);
}

std::string error_of(const std::string& yaml) {
  try {
    parse_label_map(yaml, "bad.yaml");
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.yaml: ", 0), 0u) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << yaml;
  return "";
}

TEST(MriLabelMap, ErrorsNameTheEntry) {
  EXPECT_NE(error_of("labels: {}").find("non-empty 'labels:'"), std::string::npos);
  EXPECT_NE(error_of("labels: {x: {segment: a, tissue: muscle}}").find("labels/x"), std::string::npos);
  EXPECT_NE(error_of("labels: {0: {segment: a, tissue: muscle}}").find("positive"), std::string::npos);
  EXPECT_NE(error_of("labels: {4: {segment: a}}").find("'tissue: NAME'"), std::string::npos);
  EXPECT_NE(error_of("labels: {4: {segment: a, tissue: bone}}").find("unknown tissue 'bone'"), std::string::npos);
  EXPECT_NE(error_of("labels: {4: {segment: a, tissue: muscle}}\ndensities: {muscle: -3}").find("not physical"),
            std::string::npos);
  EXPECT_NE(error_of("labels: {4: {segment: a, tissue: muscle}}\nlabelz: {}").find("unknown section"),
            std::string::npos);
  EXPECT_NE(error_of("labels: [1, 2").find("line"), std::string::npos);
  EXPECT_NE(error_of("labels: {4: {segment: a, tissue: muscle}}\ncuts: [{segment: a, point_m: [0, 0], normal: [0, 0, "
                     "1], positive: b, negative: c}]")
                .find("point_m: [x, y, z]"),
            std::string::npos);
}

// yaml-cpp threw its own exceptions (not bodytwin errors) out of the parser
// for a key that is a list and for a landmark that is a scalar.
TEST(MriLabelMap, MalformedYamlShapesAreParseErrors) {
  EXPECT_NE(error_of("[a]: 1").find("line 1"), std::string::npos);
  EXPECT_NE(error_of("labels: {[1]: {segment: a, tissue: muscle}}").find("line 1"), std::string::npos);
  EXPECT_NE(error_of("labels: {1: {segment: a, tissue: muscle}}\nlandmarks: {a: [1]}").find("line 2"),
            std::string::npos);
}

TEST(MriRegistration, RecoversRigidMotionAndReportsResidual) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.4).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.2, -0.4, 1.0);
  std::vector<Eigen::Vector3d> s = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.2, 0}, {0.05, 0.05, 0.3}};
  std::vector<Eigen::Vector3d> m;
  for (const auto& p : s) m.push_back(R * p + t);
  RigidFit f = fit_rigid(s, m);
  EXPECT_LT((f.R - R).norm(), 1e-12);
  EXPECT_LT((f.t - t).norm(), 1e-12);
  EXPECT_LT(f.rms_residual, 1e-12);
  // A 3 mm error on one landmark shows in the residual.
  m[3] += Eigen::Vector3d(0.003, 0, 0);
  f = fit_rigid(s, m);
  EXPECT_GT(f.rms_residual, 5e-4);
  EXPECT_LT(f.max_residual, 0.003);
  EXPECT_NEAR(f.R.determinant(), 1.0, 1e-12);
  // Mirror-image points still give a proper rotation (no reflection).
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : s) mirrored.push_back(Eigen::Vector3d(-p.x(), p.y(), p.z()));
  EXPECT_NEAR(fit_rigid(s, mirrored).R.determinant(), 1.0, 1e-12);
  EXPECT_THROW(fit_rigid({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}), InputError);
  EXPECT_THROW(fit_rigid({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}), InputError);
  // Inertia follows the rotation: I' = R I R^T, same principal moments.
  InertialProperties p;
  p.com = Eigen::Vector3d(1, 2, 3);
  p.inertia_com = Eigen::Vector3d(1, 2, 3).asDiagonal();
  const InertialProperties q = transformed(p, fit_rigid(s, [&] {
                                             std::vector<Eigen::Vector3d> o;
                                             for (const auto& x : s) o.push_back(R * x + t);
                                             return o;
                                           }()));
  EXPECT_LT((q.com - (R * p.com + t)).norm(), 1e-12);
  EXPECT_LT((q.inertia_com - R * p.inertia_com * R.transpose()).norm(), 1e-12);
  EXPECT_LT((q.principal_moments - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
}

}  // namespace
}  // namespace bodytwin::mri
