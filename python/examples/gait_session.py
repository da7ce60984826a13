"""A gait-lab session in Python, on the sample subject shipped in data/ (BTKData):
a functional hip trial, the subject's scaling, a walking trial's inverse
kinematics and dynamics, and the knee's torque muscles. SI units throughout.

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/gait_session.py [DATA_DIR] [PLOT.png]

Plots the knee angle and moment with matplotlib when it is installed.
"""

import sys
from pathlib import Path

import numpy as np

import bodytwin as bt

data = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[2] / "data")

# 1. The left hip centre from a functional trial (SCoRE, robust refinement, bootstrap 95 % region).
hip_trial = bt.read_recording(str(data / "functional" / "FunctionalLHip.c3d"))
print(f"{hip_trial.source}: {hip_trial.frames} frames at {hip_trial.point_rate:g} Hz")
hip = bt.joint_centre(hip_trial, parent=["LASI", "RASI", "LPSI", "RPSI"], child=["LF01", "LF02", "LF03", "LF04", "LF05"])
print(f"left hip centre (pelvis cluster frame): {np.round(hip['centre_parent'] * 1e3, 1)} mm, "
      f"RMS residual {hip['rms_residual'] * 1e3:.2f} mm, 95 % radius {hip['ci95']['radius'] * 1e3:.2f} mm")

# 2. The person's model: the subject file names the static trial and that functional trial.
scaled = bt.scale(str(data / "sample_subject" / "subject.yaml"))
model = scaled["model"]
print(f"scaled model: {model.nv} DoFs, {model.total_mass:.1f} kg; hip_l from "
      + next(j["source"] for j in scaled["joint_centres"] if j["joint"] == "hip_l").split(" (")[0])

# 3. A walking trial: inverse kinematics, then inverse dynamics with its three force plates.
walk = bt.read_recording(str(data / "functional" / "FunctionalWalk.c3d"))
ik = bt.inverse_kinematics(model, walk)
print(f"inverse kinematics: {sum(ik['solved'])} of {len(ik['solved'])} frames, "
      f"median marker RMS {ik['median_rms'] * 1e3:.1f} mm")
dyn = bt.inverse_dynamics(model, ik["time"], ik["q"], walk)
for c in dyn["contacts"]:
    print(f"  plate {c['plate']} -> {c['body'] or 'no foot'} ({c['samples']} samples)")
print(f"root residual force while the plates carry the body: {dyn['supported_force_rms']:.0f} N "
      f"({100 * dyn['supported_force_rms'] / dyn['body_weight']:.0f} % of body weight)")

# 4. The right knee: its moment against the strength of its torque muscles.
knee = model.dof_index("knee_flexion_r")
moment = dyn["tau"][:, knee]
muscles = bt.fullbody_muscle_set(mass=model.total_mass, height=1.68)
extensor = muscles["knee_flexion_r.extensor"]
print(f"right knee moment {moment.min():.1f} .. {moment.max():.1f} N*m; "
      f"the extensor's isometric strength is {extensor.tau_iso:.0f} N*m")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no plot")
else:
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    ax1.plot(dyn["time"], np.degrees(dyn["q"][:, knee]))
    ax1.set(ylabel="right knee flexion [deg]", title=walk.source)
    ax2.plot(dyn["time"], moment)
    ax2.set(xlabel="time [s]", ylabel="right knee moment [N*m]")
    out = sys.argv[2] if len(sys.argv) > 2 else "gait_session.png"
    fig.savefig(out, dpi=100)
    print("wrote", out)
