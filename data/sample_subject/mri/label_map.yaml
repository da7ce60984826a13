# Label map of the sample subject's scan (mri/labels.nii.gz, TotalSegmentator
# v1 classes; see PROVENANCE.md). The field of view covers the pelvis and the
# proximal femurs only, so only the pelvis segment is taken from the scan:
# pelvic bones, the gluteal and iliopsoas muscles and the bladder (no fat or
# skin is segmented, so its mass is below De Leva's whole-segment value; the
# report shows the difference). The femurs are left out: a partial thigh
# would replace a whole segment.
labels:
  90: {segment: pelvis, tissue: whole_bone}    # hip_left
  91: {segment: pelvis, tissue: whole_bone}    # hip_right
  92: {segment: pelvis, tissue: whole_bone}    # sacrum
  94: {segment: pelvis, tissue: muscle}        # gluteus_maximus_left
  95: {segment: pelvis, tissue: muscle}        # gluteus_maximus_right
  96: {segment: pelvis, tissue: muscle}        # gluteus_medius_left
  97: {segment: pelvis, tissue: muscle}        # gluteus_medius_right
  98: {segment: pelvis, tissue: muscle}        # gluteus_minimus_left
  99: {segment: pelvis, tissue: muscle}        # gluteus_minimus_right
  102: {segment: pelvis, tissue: muscle}       # iliopsoas_left
  103: {segment: pelvis, tissue: muscle}       # iliopsoas_right
  104: {segment: pelvis, tissue: soft_tissue}  # urinary_bladder
# Registration into the model's pelvis frame (origin mid-hip joint centres,
# x anterior, y left, z up). Scanner points: the centroids of the left and
# right hip bones and of the sacrum (labels 90, 91, 92; NIfTI RAS frame, m).
# Model points: the same three points placed with the scan's axes mapped to
# the model's (x = scanner y, y = -scanner x, z = scanner z) and the mid-point
# of the hip-bone centroids 1 cm behind and 5 cm above the frame origin.
landmarks:
  pelvis:
    - {scanner_m: [-0.0761, 0.1301, 0.1755], model_m: [-0.01075, 0.07575, 0.0498]}
    - {scanner_m: [0.0754, 0.1316, 0.1759], model_m: [-0.00925, -0.07575, 0.0502]}
    - {scanner_m: [0.0006, 0.0881, 0.2090], model_m: [-0.05275, -0.00095, 0.0833]}
