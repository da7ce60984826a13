# A subject file for OpenSim's walking5.c3d (data/c3d/, see its PROVENANCE.md):
# a lower-body + trunk marker set with thigh/shank clusters, femoral condyle
# and malleolus markers, and virtual hip/knee/ankle joint-centre markers
# (LHJC, LKJC, LAJC, ...) computed by the lab. No arm or head markers: those
# segments get stature-proportional defaults (the scaling report lists them).
#
# Mass and stature are not recorded in the file. Stature 1.77 m is an estimate:
# the C7 marker is 1.53 m high in mid-stance, and cervicale height is about
# 0.86 of stature in adult anthropometric surveys. Mass 75 kg is assumed (`bodytwin id`
# on the trial says its plates imply about 54 kg: bench/results/ik.md).
subject:
  id: walking5
  mass_kg: 75.0
  stature_m: 1.77
  sex: male

marker_set:
  name: opensim_walking5
  landmarks:
    asis_l: LASI
    asis_r: RASI
    psis_l: LPSI
    psis_r: RPSI
    c7: C7
    t10: T10
    suprasternale: CLAV
    xiphoid: STRN
    hip_center_l: LHJC
    hip_center_r: RHJC
    knee_center_l: LKJC
    knee_center_r: RKJC
    ankle_center_l: LAJC
    ankle_center_r: RAJC
    knee_lateral_l: LLFC
    knee_medial_l: LMFC
    knee_lateral_r: RLFC
    knee_medial_r: RMFC
    ankle_lateral_l: LLMAL
    ankle_medial_l: LMMAL
    ankle_lateral_r: RLMAL
    ankle_medial_r: RMMAL
    heel_l: LCAL
    toe_l: LMT2
    heel_r: RCAL
    toe_r: RMT2
  segments:
    pelvis: [LASI, RASI, LPSI, RPSI]
    middle_trunk: [T10]
    upper_trunk: [C7, CLAV, STRN]
    thigh_l: [LTH1, LTH2, LTH3, LLFC, LMFC]
    shank_l: [LTB1, LTB2, LTB3, LLMAL, LMMAL]
    foot_l: [LCAL, LMT1, LMT2]
    thigh_r: [RTH1, RTH2, RTH3, RLFC, RMFC]
    shank_r: [RTB1, RTB2, RTB3, RLMAL, RMMAL]
    foot_r: [RCAL, RMT1, RMT2]

# A walking trial, not a standing one: a short window in which every marker is
# visible (segment frames come from the anatomy, so the pose does not matter).
static_trial:
  file: ../c3d/walking5.c3d
  frames: [590, 594]
