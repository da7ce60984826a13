"""MRI inertia from Python: the sample subject's label volume gives the same
segments as `bodytwin mri-inertia` (the same library, to the printed digits
of segments.json), importing bodytwin loads neither OpenCV nor PCL, and bad
inputs raise the package's errors."""

import json
import os
import subprocess
import sys

import pytest

import bodytwin as bt
from conftest import data

LABELS = data("sample_subject", "mri", "labels.nii.gz")
LABEL_MAP = data("sample_subject", "mri", "label_map.yaml")


def test_import_bodytwin_loads_no_opencv_or_pcl():
    code = "import bodytwin; print(open('/proc/self/maps').read())"
    maps = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout
    assert "libopencv" not in maps and "libpcl" not in maps


def test_segments_equal_the_command_line(scratch):
    cli = os.environ.get("BODYTWIN_CLI")
    if not cli:
        pytest.skip("BODYTWIN_CLI is not set (run through ctest)")
    lines = []
    got = bt.mri_inertia(LABELS, LABEL_MAP, progress=lines.append)
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    subprocess.run([cli, "mri-inertia", "--labels", LABELS, "--map", LABEL_MAP, "-q", "-o", str(scratch / "cli")],
                   check=True, capture_output=True, env=env)
    with open(scratch / "cli" / "segments.json") as f:
        want = json.load(f)
    assert [s["name"] for s in got["segments"]] == [s["name"] for s in want["segments"]]
    for g, w in zip(got["segments"], want["segments"]):
        assert g["mass_kg"] == pytest.approx(w["mass_kg"], rel=1e-12)
        assert g["com_scanner_m"] == pytest.approx(w["com_scanner_m"], rel=1e-12, abs=1e-15)
        for gr, wr in zip(g["inertia_com_scanner_kgm2"], w["inertia_com_scanner_kgm2"]):
            assert gr == pytest.approx(wr, rel=1e-9, abs=1e-15)
    assert got["segments"] and all(s["mass_kg"] > 0 for s in got["segments"])
    assert lines, "no progress line reached the callable"


def test_bad_inputs_raise_the_packages_errors(scratch):
    with pytest.raises(bt.InputError):
        bt.mri_inertia(str(scratch / "missing.nii.gz"), LABEL_MAP)
    broken = scratch / "broken.nii"
    broken.write_bytes(b"\x5c\x01\x00\x00" + b"\x00" * 40)
    with pytest.raises(bt.ParseError, match="broken.nii"):
        bt.mri_inertia(str(broken), LABEL_MAP)
