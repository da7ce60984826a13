# A continuous leg label cut at the knee, a density override and both kinds of landmark.
labels:
  1: {segment: leg_r, tissue: muscle}
  2: {segment: leg_r, tissue: cortical_bone}
  7: {segment: pelvis, tissue: marrow}
densities: {marrow: 1010, muscle: 1060}
cuts:
  - {segment: leg_r, point_m: [0.1, 0.0, 0.45], normal: [0, 0, 2], positive: thigh_r, negative: shank_r}
landmarks:
  thigh_r:
    - {scanner_m: [0.10, 0.02, 0.80], model_m: [0, 0, 0]}
    - {scanner_m: [0.11, 0.05, 0.41], marker: RKNE}
    - {scanner_m: [0.14, -0.03, 0.60], model_m: [0.01, -0.05, -0.2]}
