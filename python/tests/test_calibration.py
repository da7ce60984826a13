"""Functional joint centres against a commercial system's estimates of the same
subject, and scaling against the C++ library's model."""

import numpy as np
import pytest

import bodytwin as bt
from conftest import data, reference

PELVIS = ["LASI", "RASI", "LPSI", "RPSI"]
THIGH = ["LF01", "LF02", "LF03", "LF04", "LF05"]
# The left hip centre FunctionalWalk.c3d stores for this subject, in the pelvis
# frame below [mm] (data/functional/PROVENANCE.md): Gamage and SCoRE estimates.
STORED_GAMAGE = np.array([-67.1, 100.7, -79.5])
STORED_SCORE = np.array([-64.1, 92.0, -74.2])


@pytest.fixture(scope="module")
def hip_trial():
    return bt.read_recording(data("functional", "FunctionalLHip.c3d"))


def pelvis_frame(lasi, rasi, lpsi, rpsi):
    """Origin mid-ASIS; y from RASI to LASI; z normal to the ASIS/mid-PSIS plane, up; x = y x z."""
    origin = 0.5 * (lasi + rasi)
    y = (lasi - rasi) / np.linalg.norm(lasi - rasi)
    z = np.cross(origin - 0.5 * (lpsi + rpsi), y)
    z /= np.linalg.norm(z)
    return np.column_stack([np.cross(y, z), y, z]), origin


# SCoRE refined (the CLI's default) and the closed-form sphere fit; the
# refined sphere fit follows the thigh cluster's slide further (README).
@pytest.mark.parametrize("method,refine", [("score", True), ("sphere", False)])
def test_hip_centre_agrees_with_the_stored_estimates(hip_trial, method, refine):
    r = bt.joint_centre(hip_trial, PELVIS, THIGH, method=method, refine=refine, bootstrap_samples=50)
    assert r["method"] == method and r["warnings"] == []
    assert r["frames"] == r["frames_used"] == 1577
    R, o = pelvis_frame(*r["parent_geometry"])
    mine = R.T @ (r["centre_parent"] - o) * 1e3
    assert np.linalg.norm(mine - STORED_GAMAGE) < 10.0
    if method == "score":
        assert np.linalg.norm(mine - STORED_SCORE) < 10.0
    assert 0 < r["rms_residual"] < 0.01  # m
    assert r["ci95"]["samples"] == 50 and 0 < r["ci95"]["radius"] < 0.01
    assert r["residual"].shape == (1577,)
    assert np.degrees(r["range_of_motion"]).max() > 20


def test_bootstrap_is_reproducible_and_sara_gives_an_axis(hip_trial):
    a = bt.joint_centre(hip_trial, PELVIS, THIGH, refine=False, bootstrap_samples=20, seed=3)
    b = bt.joint_centre(hip_trial, PELVIS, THIGH, refine=False, bootstrap_samples=20, seed=3)
    assert a["ci95"]["radius"] == b["ci95"]["radius"] and a["refinement"] is None
    axis = bt.joint_centre(hip_trial, PELVIS, THIGH, method="sara", refine=False, bootstrap_samples=0)
    assert np.linalg.norm(axis["axis_parent"]) == pytest.approx(1.0)


def test_joint_centre_errors(hip_trial):
    with pytest.raises(bt.InputError, match=r"^child: marker 'LF09' is not in .*FunctionalLHip.c3d"):
        bt.joint_centre(hip_trial, PELVIS, ["LF01", "LF02", "LF09"])
    with pytest.raises(bt.InputError, match="method"):
        bt.joint_centre(hip_trial, PELVIS, THIGH, method="cylinder")


def test_scale_equals_cpp():
    subject = data("subjects", "walking5.yaml")
    ref = reference("motion", subject, data("c3d", "walking5.c3d"), "590", "600")
    lines = []
    s = bt.scale(subject, progress=lines.append)
    assert s["model"].to_urdf() == ref["urdf"]
    assert s["model"].nv == 39 and s["model"].total_mass == pytest.approx(75.0, rel=1e-12)
    assert lines and all(isinstance(line, str) for line in lines)
    assert {m["name"] for m in s["markers"]} <= set(s["model"].marker_names)
    hip = next(j for j in s["joint_centres"] if j["joint"] == "hip_l")
    assert hip["lab"].shape == (3,) and hip["source"]
    assert sum(g["mass"] for g in s["segments"]) == pytest.approx(75.0, rel=1e-12)


def test_scale_from_a_dict_equals_the_file():
    # data/sample_subject/subject.yaml's scaling keys, as a dict.
    subject = {
        "subject": {"id": "sample01", "mass_kg": 60.0, "stature_m": 1.68, "sex": "male"},
        "measurements": {"marker_diameter_m": 0.014, "knee_width_m": 0.099, "ankle_width_m": 0.065},
        "marker_set": {
            "extends": "../marker_sets/plug_in_gait.yaml",
            "exclude": "LFHD RFHD LBHD RBHD C7 T10 CLAV STRN RBAK LSHO RSHO LUPA LELB LFRA LWRA LWRB LFIN "
            "RUPA RELB RFRA RWRA RWRB RFIN".split(),
            "segments": {
                f"{segment}_{side}": [f"{side.upper()}{prefix}0{k}" for k in range(1, 6)]
                for segment, prefix in (("thigh", "F"), ("shank", "T"))
                for side in ("l", "r")
            },
        },
        "static_trial": {"file": "../functional/FunctionalStatic.c3d"},
        "functional_trials": [
            {
                "file": "../functional/FunctionalLHip.c3d",
                "joint": "hip_l",
                "method": "score",
                "parent_markers": PELVIS,
                "child_markers": THIGH,
            }
        ],
    }
    from_dict = bt.scale(subject, base_dir=data("sample_subject"))
    from_file = bt.scale(data("sample_subject", "subject.yaml"))
    assert from_dict["model"].to_urdf() == from_file["model"].to_urdf()
    hip = next(j for j in from_dict["joint_centres"] if j["joint"] == "hip_l")
    assert hip["source"].startswith("functional score from")
    without = bt.scale(subject, functional=False, base_dir=data("sample_subject"))
    assert not next(j for j in without["joint_centres"] if j["joint"] == "hip_l")["source"].startswith("functional")
    with pytest.raises(bt.InputError) as e:
        bt.scale({**subject, "static_trial": {"file": "missing.c3d"}}, base_dir=data("sample_subject"))
    assert "missing.c3d" in str(e.value)


def test_scale_errors(scratch):
    bad = scratch / "subject.yaml"
    bad.write_text("subject: {id: x, mass_kg: -3, stature_m: 1.7, sex: male}\n")
    with pytest.raises(bt.InputError, match=r"subject.mass_kg: -3 is not a physical mass"):
        bt.scale(str(bad))


def test_an_exception_in_the_progress_callable_stops_the_call():
    def stop(line):
        raise ValueError("stopped at: " + line)

    with pytest.raises(ValueError, match="^stopped at: "):
        bt.scale(data("sample_subject", "subject.yaml"), progress=stop)
