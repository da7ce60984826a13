# The 15 kg box of stoop 1 as a load on the hands (calib/carried_load.hpp,
# bodytwin id --loads): its centre's path in stoop1_15kgBox_2D.csv (no header:
# time [s], x [m], z [m], angle [rad]; see PROVENANCE.md). The table's clock
# counts from the capture's start (its first row is the C3D's first frame, at
# 12.4 s); the C3D counts from 0, hence the offset.
carried_loads:
  - name: box
    mass_kg: 15
    trajectory: stoop1_15kgBox_2D.csv
    columns: [time, x, z, angle]
    bodies: [hand_l, hand_r]
    time_offset_s: -12.4
