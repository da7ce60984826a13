# The sample subject for `bodytwin scale` (format: calib/subject.hpp).
# Units: kg and metres; frame numbers 0-based, inclusive. Relative paths are
# relative to this file.
#
# The person is the one recorded in data/functional/ (BTKData, BSD-3): a
# Plug-in-Gait static trial (lower body recorded) with 5-marker
# thigh and shank clusters, and a left-hip "star" functional trial. Mass,
# stature, knee/ankle widths and marker diameter are the values stored in the
# static trial's C3D PROCESSING group (Bodymass 60, Height 1680 mm, KneeWidth
# 99 mm, AnkleWidth 65 mm, Marker Diameter 14 mm). The files do not record the
# person's sex: the male De Leva table is an assumption; change it if known.
subject:
  id: sample01
  mass_kg: 60.0
  stature_m: 1.68
  sex: male

# Optional anthropometry [m]. Without it the scaler uses stature-proportional
# joint widths (calib/scaling.hpp) and reports that it did.
measurements:
  marker_diameter_m: 0.014
  knee_width_m: 0.099
  ankle_width_m: 0.065

# Plug-in-Gait lower body plus this lab's technical clusters LF01-05 (thigh)
# and LT01-05 (shank), used by the functional trial. The static trial holds
# the upper-body markers, SACR and the medial LKNEin/LANKin only as (0, 0, 0)
# in every frame (not recorded), so they are excluded; the knee and ankle
# centres then come from LKNE/LANK and the measured widths above.
marker_set:
  extends: ../marker_sets/plug_in_gait.yaml
  exclude: [LFHD, RFHD, LBHD, RBHD, C7, T10, CLAV, STRN, RBAK, LSHO, RSHO, LUPA, LELB, LFRA, LWRA, LWRB, LFIN,
            RUPA, RELB, RFRA, RWRA, RWRB, RFIN]
  segments:
    thigh_l: [LF01, LF02, LF03, LF04, LF05]
    thigh_r: [RF01, RF02, RF03, RF04, RF05]
    shank_l: [LT01, LT02, LT03, LT04, LT05]
    shank_r: [RT01, RT02, RT03, RT04, RT05]

# Marker means over these frames give the static landmark positions.
static_trial:
  file: ../functional/FunctionalStatic.c3d

# Functional calibration: the left hip centre from a star movement (SCoRE).
# The fitted centre replaces the Harrington regression for hip_l.
functional_trials:
  - file: ../functional/FunctionalLHip.c3d
    joint: hip_l
    method: score
    parent_markers: [LASI, RASI, LPSI, RPSI]
    child_markers: [LF01, LF02, LF03, LF04, LF05]

# Segmented scan (`bodytwin run`'s mri_inertia step): replaces the De Leva
# inertia of the segments it covers (here the pelvis; see mri/label_map.yaml
# and PROVENANCE.md).
mri:
  labels: mri/labels.nii.gz
  label_map: mri/label_map.yaml
  provenance: "DEMONSTRATION ONLY: another person's CT (TotalSegmentator example), not this subject's"

# Muscle identification (`bodytwin run`'s muscle_identification step,
# apps/pipeline/step_identify.cpp): the right knee extensor/flexor pair fitted
# to an isokinetic dynamometer test. DEMONSTRATION ONLY: this person was not
# tested on a dynamometer; the session is c3d.org's sample 35 of another,
# unrecorded person (../dynamometer/PROVENANCE.md, which also explains the
# angle/torque signs and offset). With motion data instead:
#   inverse_dynamics: [lift.csv]   # columns time, q_knee_flexion_r, qdot_..., tau_... (s, rad, rad/s, N*m)
muscle_identification:
  provenance: "DEMONSTRATION ONLY: c3d.org sample 35, another person's isokinetic test, not this subject's"
  joint: knee
  side: right
  dynamometer:
    - file: ../dynamometer/s35_MegaIsokinetic_EMG_Angle_Torque.c3d
      kind: isokinetic
  angle_channel: Angle
  torque_channel: Torque
  angle_unit: deg
  angle_sign: -1
  angle_offset_deg: -90
  torque_sign: -1
  fix: [omega_max]

# Exoskeleton design (`bodytwin run`'s exoskeleton step, ocp/lifting_study.hpp):
# a stoop lift of a 15 kg box predicted on the exported model without and
# with a back-support spring whose stiffness and rest angle are optimised for
# this person. A coarse grid so the demo takes seconds; the published study
# used [15, 12, 15] (bend, pause, lift).
exoskeleton:
  task: lifting
  device: back-spring
  box_mass_kg: 15
  intervals: [6, 5, 6]

# Optional inputs of other steps:
#   dynamometer:  [{file: FILE.c3d, joint: knee_r, angle_channel: Angle, torque_channel: Torque}]
