// bodytwin's DoFs under OpenSim's gait-model names (calib/opensim_names.hpp),
// checked on OpenSim's own gait2392 results of a walk
// (data/opensim/subject01_walk1_ik.mot and _InverseDynamics.sto): mapped to
// bodytwin's conventions the walk must look like one — the knee flexes
// positive, the trunk leans forward (positive lumbar flexion), the hip
// flexes at heel strike and the pelvis is about 1 m up.
#include "calib/opensim_names.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace bc = bodytwin::calib;

namespace {

bc::OpenSimTable opensim_file(const std::string& name) {
  return bc::read_opensim_table(std::string(BODYTWIN_DATA_DIR) + "/opensim/" + name);
}

double column_max(const bc::OpenSimTable& t, const std::string& label) {
  const int c = t.column(label);
  EXPECT_GE(c, 0) << label;
  return c < 0 ? NAN : t.values.col(c).maxCoeff();
}
double column_min(const bc::OpenSimTable& t, const std::string& label) {
  const int c = t.column(label);
  EXPECT_GE(c, 0) << label;
  return c < 0 ? NAN : t.values.col(c).minCoeff();
}

}  // namespace

// Bounds are the file's own ranges (degrees, m) rounded outwards: the test
// checks directions and names, not the walk's exact values.
TEST(OpenSimNames, Gait2392WalkInBodytwinsConventions) {
  const bc::OpenSimTable os = opensim_file("subject01_walk1_ik.mot");
  const bc::OpenSimTable bt = bc::from_opensim_names(os, bc::OpenSimGaitModel::Gait2392);
  EXPECT_GT(column_max(bt, "knee_flexion_r"), 60.0);  // gait2392: knee_angle_r down to -69.7
  EXPECT_GT(column_min(bt, "knee_flexion_r"), -2.0);
  EXPECT_GT(column_min(bt, "lumbar_flexion"), 14.0);  // lumbar_extension -17.3 .. -15.0
  EXPECT_LT(column_max(bt, "lumbar_flexion"), 18.0);
  EXPECT_GT(column_max(bt, "hip_flexion_r"), 20.0);
  EXPECT_GT(column_min(bt, "root_tz"), 0.95);  // pelvis_ty: height
  EXPECT_LT(column_max(bt, "root_tz"), 1.10);
  EXPECT_EQ(bt.column("pelvis_tilt"), -1);
  EXPECT_GE(bt.column("mtp_angle_r"), 0);  // no bodytwin DoF: kept as it is
  // The round trip is exact (negation only).
  const bc::OpenSimTable back = bc::to_opensim_names(bt, bc::OpenSimGaitModel::Gait2392);
  EXPECT_EQ(back.labels, os.labels);
  EXPECT_EQ(back.values, os.values);
}

TEST(OpenSimNames, MomentsTakeTheirCoordinatesSign) {
  const bc::OpenSimTable os = opensim_file("subject01_walk1_InverseDynamics.sto");
  const int knee = os.column("knee_angle_r_moment"), lumbar = os.column("lumbar_extension_moment");
  ASSERT_GE(knee, 0);
  ASSERT_GE(lumbar, 0);
  const bc::OpenSimTable bt = bc::from_opensim_names(os, bc::OpenSimGaitModel::Gait2392);
  EXPECT_EQ(bt.values.col(bt.column("knee_flexion_r_moment")), -os.values.col(knee));
  EXPECT_EQ(bt.values.col(bt.column("lumbar_flexion_moment")), -os.values.col(lumbar));
  EXPECT_EQ(bt.values.col(bt.column("hip_flexion_r_moment")), os.values.col(os.column("hip_flexion_r_moment")));
}

TEST(OpenSimNames, RajagopalKneeFlexesPositiveAndNamesTheArms) {
  bc::OpenSimTable t;
  t.labels = {"knee_flexion_l", "shoulder_flexion_r", "thoracic_flexion"};
  t.time = {0.0};
  t.values = Eigen::MatrixXd::Constant(1, 3, 0.5);
  const bc::OpenSimTable r = bc::to_opensim_names(t, bc::OpenSimGaitModel::Rajagopal2015);
  EXPECT_EQ(r.labels, (std::vector<std::string>{"knee_angle_l", "arm_flex_r", "thoracic_flexion"}));
  EXPECT_EQ(r.values, t.values);
  const bc::OpenSimTable g = bc::to_opensim_names(t, bc::OpenSimGaitModel::Gait2392);
  EXPECT_EQ(g.labels, (std::vector<std::string>{"knee_angle_l", "shoulder_flexion_r", "thoracic_flexion"}));
  EXPECT_EQ(g.values(0, 0), -0.5);
}

TEST(OpenSimNames, AnUnknownModelIsAOneLineError) {
  try {
    bc::parse_opensim_gait_model("gait2354", "--opensim-names");
    FAIL() << "no error";
  } catch (const bodytwin::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--opensim-names: 'gait2354': choose gait2392 or rajagopal2015 (the OpenSim model whose "
                 "names to use)");
  }
}
