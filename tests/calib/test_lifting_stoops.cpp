// Inverse kinematics and dynamics of the three real stoop lifts of Millard,
// Sreenivasa & Mombaur 2017 (Front Robot AI 4:41; data/lifting2017/mocap,
// see its PROVENANCE.md): the person is scaled from the trial itself, the
// 2-D markers are fitted in the sagittal plane, the plates come from the
// study's table and the 15 kg box from its own trajectory file as a load on
// the hands. bodytwin's peak lumbar extension moment is compared with the
// study's L5/S1 moments (bottom-up and top-down) and with its own inverse
// dynamics.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "calib/carried_load.hpp"
#include "calib/inverse_dynamics.hpp"
#include "calib/inverse_kinematics.hpp"
#include "calib/plate_table.hpp"
#include "calib/recording.hpp"
#include "calib/trial_anthropometry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/fullbody_template.hpp"
#include "model/rnea.hpp"
#include "tests/support/cli_run.hpp"

namespace bodytwin::calib {
namespace {

std::string mocap(const std::string& file) { return std::string(BODYTWIN_DATA_DIR) + "/lifting2017/mocap/" + file; }

/// Largest of sign × column `c` of a headerless CSV.
double peak(const std::string& path, size_t c, double sign) {
  const NumberTable t = parse_number_table(read_file(path), path);
  double best = -HUGE_VAL;
  for (const auto& row : t.rows) best = std::max(best, sign * row.at(c));
  return best;
}

struct Stoop {
  int k;
  const char* c3d;
  double study_id;  // N·m: data/lifting2017/PROVENANCE.md, −min of tau column 12
};

struct Result {
  double stature = 0, mass = 0, median_rms = 0, worst_rms = 0, peak = 0, peak_time = 0, residual = 0;
  double at_study_joint = 0;  // N·m: the same moment about the study's lumbar joint
};

/// The sagittal moment the pelvis passes to the upper body at sample `r`,
/// about the lumbar joint (first) and about the point `p` of the pelvis frame
/// (second): M_P = M_O − P × F of RNEA's of[lumbar] after the backward pass
/// (world frame, about the origin), with the box on the hands as in ID.
std::pair<double, double> moments_about(const Model& m, const IdSummary& id, const CarriedLoad& box, Eigen::Index r,
                                        const Eigen::Vector3d& p) {
  const LoadSamples load = sample_load(box, {id.time[static_cast<size_t>(r)]}, m.gravity, 6.0, 4);
  std::vector<Vec6<double>> f_ext(static_cast<size_t>(m.nv()), Vec6<double>::Zero());
  for (const char* hand : {"hand_l", "hand_r"}) {
    const Eigen::Vector3d F = load.force.col(0) / 2;
    f_ext[static_cast<size_t>(m.require_body(hand))] << load.point.col(0).cross(F), F;
  }
  Data d(m);
  rnea(m, d, Eigen::VectorXd(id.q.row(r).transpose()), Eigen::VectorXd(id.qd.row(r).transpose()),
       Eigen::VectorXd(id.qdd.row(r).transpose()), f_ext);
  const size_t lumbar = static_cast<size_t>(m.require_dof("lumbar_flexion"));
  const Vec6<double>& f = d.of[lumbar];
  const auto about = [&](const Eigen::Vector3d& P) { return (f.head<3>() - P.cross(f.tail<3>())).y(); };
  return {about(d.X_0[lumbar].r), about(d.X_0[static_cast<size_t>(m.require_body("pelvis"))].point_from_local(p))};
}

Result run_stoop(const Stoop& s) {
  const std::string k = std::to_string(s.k);
  const Recording trial = read_recording(mocap(s.c3d));
  Recording plates = read_plate_table(mocap("stoop" + k + "_F1Cop1F2Cop2_2D.csv"));
  // The tables count from the capture's start, the cut C3D from 0; their
  // first rows are the same frame (181, 196, 200 rows and frames alike).
  EXPECT_EQ(plates.time.size(), trial.time.size()) << s.c3d;
  plates.time.array() += trial.time[0] - plates.time[0];
  Result r;
  // Scaled from the trial: stature from the head markers in the first frame
  // (the subject stands upright before bending; floor at the lab's z = 0),
  // mass from the plates over the first 0.2 s of quiet standing, and the
  // markers placed on the model in that frame (OpenSim's marker placer).
  r.stature = stature_from_head_markers(trial, 0);
  r.mass = mass_from_plates(plates, plates.time[0], plates.time[0] + 0.2);
  IkOptions io;
  io.sagittal = true;
  const Model model = place_markers(build_fullbody_model(generic_dimensions(r.stature, r.mass)), trial, 0, io).model;
  const IkSummary ik = inverse_kinematics(model, trial, io);
  r.median_rms = ik.median_rms;
  r.worst_rms = ik.worst_rms;
  EXPECT_EQ(ik.solved, static_cast<int>(ik.frames.size())) << s.c3d;
  std::vector<double> time;
  for (const auto& f : ik.frames) time.push_back(f.time);
  const std::vector<CarriedLoad> box = read_carried_loads(mocap("stoop" + k + "_box.yaml"));
  const IdSummary id = inverse_dynamics(model, time, ik.q, plates, IdOptions{}, box);
  EXPECT_EQ(id.loads.size(), 1u);
  // The box rises at 2.18, 2.22 and 2.36 s (PROVENANCE.md) and is held to the end.
  EXPECT_GT(id.loads.at(0).samples, 50) << s.c3d;
  EXPECT_EQ(id.contacts.at(1).samples, static_cast<int>(time.size())) << "plate 2 carries the subject throughout";
  EXPECT_EQ(id.contacts.at(0).samples, 0) << "plate 1, zeroed under the box, never pushes on the subject";
  const int lumbar = model.require_dof("lumbar_flexion");
  // lumbar_flexion is positive forward: the extensors' moment is negative.
  Eigen::Index at = 0;
  r.peak = -id.tau.col(lumbar).minCoeff(&at);
  r.peak_time = time[static_cast<size_t>(at)];
  r.residual = id.supported_force_rms;
  // The study's lumbar joint (vuaHuman2d.lua: MiddleTrunk 0.097 m above and
  // 0.029 m behind the hip centres, for its 1.73 m subject), scaled by stature.
  const Eigen::Vector3d study_joint = r.stature / 1.73 * Eigen::Vector3d(-0.029122, 0, 0.097331);
  const auto [at_joint, at_study] = moments_about(model, id, box.at(0), at, study_joint);
  r.at_study_joint = -at_study;
  // Recomputed like ID (same state, same box load): equal to rounding.
  EXPECT_NEAR(-at_joint, r.peak, 1e-6 * r.peak) << "the moment about the lumbar joint is ID's lumbar torque";
  return r;
}

// The criterion of the validation: 10 % of each of the study's peaks. The
// three references themselves differ by up to 5.5 % (stoop 3: 210.5, 205.7
// and 199.1 N·m), the spread of two segment models and two directions of
// integration on the same data.
TEST(LiftingStoops, PeakLumbarExtensionMatchesTheStudy) {
  const Stoop stoops[] = {{1, "stoop1_t169_f620f800_2D.c3d", 199.58},
                          {2, "stoop2_t169_f1395f1590_2D.c3d", 199.51},
                          {3, "stoop3_t169_f2101f2300_2D.c3d", 199.11}};
  for (const Stoop& s : stoops) {
    const std::string k = std::to_string(s.k);
    const double bottom_up = peak(mocap("stoop" + k + "_l5s1Bu.csv"), 2, +1);
    const double top_down = peak(mocap("stoop" + k + "_l5s1Td.csv"), 2, -1);
    const Result r = run_stoop(s);
    std::printf(
        "stoop %d: stature %.3f m, mass %.2f kg, IK marker RMS median %.1f mm worst %.1f mm; peak lumbar "
        "extension %.1f N·m at %.2f s (L5/S1 bottom-up %.1f, top-down %.1f, study ID %.1f: %+.1f %%, %+.1f %%, "
        "%+.1f %%); about the study's lumbar joint %.1f N·m; supported root residual force RMS %.1f N\n",
        s.k, r.stature, r.mass, 1e3 * r.median_rms, 1e3 * r.worst_rms, r.peak, r.peak_time, bottom_up, top_down,
        s.study_id, 100 * (r.peak / bottom_up - 1), 100 * (r.peak / top_down - 1), 100 * (r.peak / s.study_id - 1),
        r.at_study_joint, r.residual);
    // Scaling from the trial: the subject is 1.73 m and 81.68 kg (the study's
    // model); 3 % covers the head-marker estimate of stature (a head tilted by
    // 10° moves the markers by ~1 cm) and the plates' drift in quiet stance.
    EXPECT_NEAR(r.stature, 1.73, 0.03 * 1.73) << s.c3d;
    EXPECT_NEAR(r.mass, 81.68, 0.03 * 81.68) << s.c3d;
    // 25 mm: the study's own 2-D fit of these markers has errors of 13.4 ±
    // 6.6 mm, up to 68 mm, because the arm and shoulder markers leave the
    // plane when the wrists turn (data/lifting2017 ik/README.txt).
    EXPECT_LT(r.worst_rms, 0.025) << s.c3d;
    EXPECT_NEAR(r.peak, bottom_up, 0.10 * bottom_up) << s.c3d;
    EXPECT_NEAR(r.peak, top_down, 0.10 * top_down) << s.c3d;
    EXPECT_NEAR(r.peak, s.study_id, 0.10 * s.study_id) << s.c3d;
    // The study's lumbar joint sits lower and further back than the
    // template's (which is at the omphalion, De Leva's lower-trunk top): a
    // longer lever for the upper body's weight and the box.
    EXPECT_GT(r.at_study_joint, r.peak) << s.c3d;
  }
}

// The load a carried box puts on the hands: none while it rests, m (g − a)
// while it rises at a constant acceleration (exact for a parabola: central
// differences of a quadratic are exact; no filter), shared by both hands.
TEST(LiftingStoops, CarriedLoadIsWeightPlusInertiaOnlyWhileLifted) {
  CarriedLoad box;
  box.mass = 10;
  const int n = 101;
  box.time = Eigen::VectorXd::LinSpaced(n, 0, 1);
  box.position = Eigen::Matrix3Xd::Zero(3, n);
  for (int i = 0; i < n; ++i) {
    const double t = box.time[i], rise = std::max(0.0, t - 0.5);
    box.position.col(i) << 0.4, 0, 0.1 + 0.5 * 2.0 * rise * rise;  // 2 m/s² upward from 0.5 s
  }
  const LoadSamples s = sample_load(box, {0.2, 0.8, 0.9, 1.5}, Eigen::Vector3d(0, 0, -9.81), 0, 4);
  EXPECT_FALSE(s.carried[0]);  // on the floor
  EXPECT_EQ(s.force.col(0).norm(), 0);
  ASSERT_TRUE(s.carried[1] && s.carried[2]);
  EXPECT_NEAR(s.force(2, 1), -10 * (9.81 + 2.0), 1e-9);  // the box pulls the hands down
  EXPECT_NEAR(s.point(0, 2), 0.4, 1e-12);
  EXPECT_FALSE(s.carried[3]) << "outside the trajectory: no load";
  // A load held by a body the model lacks is refused by name.
  const Model m = fullbody_template();
  box.source = "box.yaml: carried_loads.0";
  box.bodies = {"hand_l", "gripper"};
  const std::vector<double> t = {0.6, 0.61, 0.62, 0.63, 0.64};
  try {
    inverse_dynamics(m, t, Eigen::MatrixXd::Zero(5, m.nv()), Recording{}, IdOptions{}, {box});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("box.yaml: carried_loads.0.bodies: the model has no body 'gripper'"),
              std::string::npos)
        << e.what();
  }
}

TEST(LiftingStoops, BadTablesAndLoadFilesAreRefusedByLine) {
  EXPECT_THROW(parse_plate_table("0,1,2,3,4,5,6\n0.02,1,2,x,4,5,6\n", "p.csv"), ParseError);
  EXPECT_THROW(parse_plate_table("0,1,2,3,4,5\n0.02,1,2,3,4,5\n", "p.csv"), ParseError);  // not 1 + 6 k
  EXPECT_THROW(parse_plate_table("0,1,2,3,4,5,6\n0.02,1,2,3,4,5,6\n0.05,1,2,3,4,5,6\n", "p.csv"), ParseError);
  const Recording r = parse_plate_table("# comment\n0,0,0,800,0.1,0,0\n0.02,0,0,5,0.7,0,0\n", "p.csv");
  ASSERT_EQ(r.force_plates.size(), 1u);
  EXPECT_DOUBLE_EQ(r.analog_rate, 50);
  EXPECT_DOUBLE_EQ(r.force_plates[0].cop(0, 0), 0.1);
  EXPECT_TRUE(std::isnan(r.force_plates[0].cop(0, 1))) << "an unloaded plate has no centre of pressure";
  const std::string dir = bodytwin::testing::scratch_dir("carried_load");
  std::ofstream(dir + "/typo.yaml") << "carried_loads:\n  - mass_kg: 15\n    trajectory: b.csv\n    mas: 3\n";
  try {
    read_carried_loads(dir + "/typo.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("typo.yaml: carried_loads.0.mas: unknown key"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace bodytwin::calib
