#pragma once
// A synthetic static trial: markers and landmarks placed on a known full-body
// model at q = 0, then seen in a rotated and shifted lab frame (y up), so the
// scaler's result can be compared with the model that generated the data.
#include <Eigen/Geometry>
#include <string>

#include "calib/scaling.hpp"
#include "calib/subject.hpp"
#include "model/fullbody_template.hpp"
#include "model/kinematics.hpp"

namespace bodytwin::testing {

/// World -> lab: z-up world turned into a y-up lab, rotated 30 deg about the
/// vertical and shifted, as a camera system might report it.
inline Eigen::Vector3d to_lab(const Eigen::Vector3d& w) {
  const Eigen::Matrix3d yup = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return turn * yup * w + Eigen::Vector3d(1.2, 0.0, -0.4);
}

/// The synthetic person: dimensions (with the scaler's shank row), its model.
struct SyntheticPerson {
  FullBodyDimensions dims;
  Model model;
  calib::StaticMarkers markers;
};

/// Markers of the template (every generic marker except contact points) plus
/// landmarks placed exactly on the joint centres / along the segment axes:
/// SJC/HJC virtual markers, epicondyle and malleolus pairs, a C7 stand-in
/// behind the suprasternale, vertex and mid-gonion.
inline SyntheticPerson synthetic_person(double stature = 1.80, double mass = 80.0, Sex sex = Sex::Male) {
  SyntheticPerson p;
  p.dims = generic_dimensions(stature, mass, sex);
  p.dims.deleva_endpoints["shank"] = "KJC-AJC";
  apply_deleva_inertia(p.dims);
  p.model = build_fullbody_model(p.dims);
  const Model& m = p.model;
  Data d(m);
  forward_kinematics(m, d, Eigen::VectorXd::Zero(m.nv()));
  auto at = [&](const std::string& seg, const Eigen::Vector3d& local) {
    return to_lab(point_position(d, m.segments[m.segment_index(seg)].body, local));
  };
  for (const auto& mk : m.markers)
    if (mk.name.find("_CONTACT") == std::string::npos)
      p.markers[mk.name] = to_lab(point_position(d, mk.body, mk.position));
  const auto& D = p.dims;
  // Mirror image of the template's CLAV (0.07 h in front) so that the trunk axis is vertical.
  p.markers["C7X"] = at("upper_trunk", Eigen::Vector3d(-0.07 * stature / 1.75, 0, D.upper_trunk));
  p.markers["VERT"] = at("head", Eigen::Vector3d(0, 0, D.neck + D.head));
  p.markers["MIDG"] = at("head", Eigen::Vector3d(0, 0, D.neck));
  const char* L[2] = {"L", "R"};
  const char* x[2] = {"_l", "_r"};
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1 : -1;
    const std::string S = L[s];
    p.markers[S + "SJC"] = at(std::string("upper_arm") + x[s], Eigen::Vector3d::Zero());
    p.markers[S + "HJC"] = at(std::string("thigh") + x[s], Eigen::Vector3d::Zero());
    p.markers[S + "ELBL"] = at(std::string("forearm") + x[s], Eigen::Vector3d(0, side * 0.035, 0));
    p.markers[S + "ELBM"] = at(std::string("forearm") + x[s], Eigen::Vector3d(0, -side * 0.035, 0));
    p.markers[S + "KNEL"] = at(std::string("shank") + x[s], Eigen::Vector3d(0, side * 0.05, 0));
    p.markers[S + "KNEM"] = at(std::string("shank") + x[s], Eigen::Vector3d(0, -side * 0.05, 0));
    p.markers[S + "MALL"] = at(std::string("foot") + x[s], Eigen::Vector3d(0, side * 0.035, 0));
    p.markers[S + "MALM"] = at(std::string("foot") + x[s], Eigen::Vector3d(0, -side * 0.035, 0));
  }
  return p;
}

/// A subject file for the synthetic person; `landmarks` and `segments` are the
/// YAML bodies of those maps (indented by 4).
inline std::string synthetic_subject_yaml(double stature, double mass, const std::string& sex,
                                          const std::string& landmarks, const std::string& segments) {
  return "subject:\n  id: synthetic\n  mass_kg: " + std::to_string(mass) + "\n  stature_m: " + std::to_string(stature) +
         "\n  sex: " + sex + "\nmarker_set:\n  landmarks:\n" + landmarks + "  segments:\n" + segments +
         "static_trial:\n  file: static.c3d\n";
}

/// Landmarks that pin every joint centre of the synthetic person exactly.
inline const char* kExactLandmarks =
    "    asis_l: LASI\n    asis_r: RASI\n    psis_l: LPSI\n    psis_r: RPSI\n"
    "    suprasternale: CLAV\n    c7: C7X\n    xiphoid: STRN\n    vertex: VERT\n    mid_gonion: MIDG\n"
    "    shoulder_center_l: LSJC\n    shoulder_center_r: RSJC\n"
    "    elbow_lateral_l: LELBL\n    elbow_medial_l: LELBM\n    elbow_lateral_r: RELBL\n    elbow_medial_r: RELBM\n"
    "    wrist_radial_l: LWRA\n    wrist_ulnar_l: LWRB\n    wrist_radial_r: RWRA\n    wrist_ulnar_r: RWRB\n"
    "    hand_end_l: LFIN\n    hand_end_r: RFIN\n"
    "    hip_center_l: LHJC\n    hip_center_r: RHJC\n"
    "    knee_lateral_l: LKNEL\n    knee_medial_l: LKNEM\n    knee_lateral_r: RKNEL\n    knee_medial_r: RKNEM\n"
    "    ankle_lateral_l: LMALL\n    ankle_medial_l: LMALM\n    ankle_lateral_r: RMALL\n    ankle_medial_r: RMALM\n"
    "    heel_l: LHEE\n    toe_l: LTOE\n    heel_r: RHEE\n    toe_r: RTOE\n";

/// The template's markers on the segments the template puts them on.
inline const char* kTemplateSegments =
    "    pelvis: [LASI, RASI, LPSI, RPSI]\n    middle_trunk: [T10]\n    upper_trunk: [C7, CLAV, STRN]\n"
    "    head: [LFHD, RFHD, LBHD, RBHD]\n"
    "    upper_arm_l: [LSHO]\n    forearm_l: [LELB]\n    hand_l: [LWRA, LWRB, LFIN]\n"
    "    upper_arm_r: [RSHO]\n    forearm_r: [RELB]\n    hand_r: [RWRA, RWRB, RFIN]\n"
    "    thigh_l: [LTHI]\n    shank_l: [LKNE, LTIB]\n    foot_l: [LANK, LHEE, LTOE]\n"
    "    thigh_r: [RTHI]\n    shank_r: [RKNE, RTIB]\n    foot_r: [RANK, RHEE, RTOE]\n";

}  // namespace bodytwin::testing
