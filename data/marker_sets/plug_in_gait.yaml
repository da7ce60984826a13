# Vicon Plug-in Gait full-body marker set (39 markers) for `bodytwin scale`.
#
# landmarks: which marker sits on which anatomical landmark (ids: see
#   calib/marker_set.hpp / `landmark_ids()`); the scaler derives joint centres
#   and segment lengths from them (calib/scaling.hpp).
# segments: the markers riding on each segment of the 39-DoF body (its cluster);
#   each is placed in that segment's frame in the scaled model.
#
# Placement (Plug-in-Gait conventions): CLAV on the jugular notch, STRN on the
# xiphoid process, LSHO/RSHO on the acromio-clavicular joints, LELB on the
# lateral humeral epicondyle, LWRA/LWRB on the radial/ulnar styloid ends of a
# wrist bar, LFIN just proximal to the head of the 2nd metacarpal, LKNE on the
# lateral femoral epicondyle, LANK on the lateral malleolus, LHEE on the
# calcaneus at the height of LTOE (2nd metatarsal head). Wands LUPA, LFRA,
# LTHI, LTIB only track their segment.
#
# Trials without some of these markers: write the subject's marker_set as
#   marker_set: {extends: ../marker_sets/plug_in_gait.yaml, exclude: [LFIN, RFIN]}
marker_set:
  name: plug_in_gait
  description: Vicon Plug-in Gait full body (upper and lower body, 4 head markers)
  landmarks:
    asis_l: LASI
    asis_r: RASI
    psis_l: LPSI
    psis_r: RPSI
    c7: C7
    t10: T10
    suprasternale: CLAV
    xiphoid: STRN
    acromion_l: LSHO
    acromion_r: RSHO
    elbow_lateral_l: LELB
    elbow_lateral_r: RELB
    wrist_radial_l: LWRA
    wrist_radial_r: RWRA
    wrist_ulnar_l: LWRB
    wrist_ulnar_r: RWRB
    hand_end_l: LFIN
    hand_end_r: RFIN
    knee_lateral_l: LKNE
    knee_lateral_r: RKNE
    ankle_lateral_l: LANK
    ankle_lateral_r: RANK
    heel_l: LHEE
    heel_r: RHEE
    toe_l: LTOE
    toe_r: RTOE
  segments:
    pelvis: [LASI, RASI, LPSI, RPSI]
    middle_trunk: [T10]
    upper_trunk: [C7, CLAV, STRN, RBAK, LSHO, RSHO]
    head: [LFHD, RFHD, LBHD, RBHD]
    upper_arm_l: [LUPA, LELB]
    forearm_l: [LFRA, LWRA, LWRB]
    hand_l: [LFIN]
    upper_arm_r: [RUPA, RELB]
    forearm_r: [RFRA, RWRA, RWRB]
    hand_r: [RFIN]
    thigh_l: [LTHI, LKNE]
    shank_l: [LTIB, LANK]
    foot_l: [LHEE, LTOE]
    thigh_r: [RTHI, RKNE]
    shank_r: [RTIB, RANK]
    foot_r: [RHEE, RTOE]
