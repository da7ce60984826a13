"""Torque-muscle identification from a dynamometer session against the C++
library's fit of the same session."""

import math

import pytest

import bodytwin as bt
from conftest import data, reference

SUBJECT = data("sample_subject", "subject.yaml")
SESSION = data("dynamometer", "s35_MegaIsokinetic_EMG_Angle_Torque.c3d")


def test_dynamometer_fit_equals_cpp():
    # The sample subject's settings (its muscle_identification section).
    ref = reference("identify", SUBJECT, SESSION)
    lines = []
    out = bt.identify_muscles(SUBJECT, joint="knee", side="right", isokinetic=[SESSION], angle_unit="deg",
                              angle_sign=-1, angle_offset=-math.pi / 2, torque_sign=-1, fix=["omega_max"],
                              progress=lines.append)
    assert out["method"] == "dynamometer" and lines
    assert [(v["muscle"], v["name"], v["source"]) for v in out["values"]] == [
        (v["muscle"], v["name"], v["source"]) for v in ref["values"]]
    for mine, theirs in zip(out["values"], ref["values"]):
        assert mine["value"] == pytest.approx(theirs["value"], rel=1e-9, abs=1e-12)
        assert mine["se"] == pytest.approx(theirs["se"], rel=1e-6, abs=1e-12)
    # The summary lines agree except for the solver's wall time.
    strip = lambda line: line.split(" in ")[0]
    assert [strip(line) for line in out["lines"]] == [strip(line) for line in ref["lines"]]
    tau_iso = next(v for v in out["values"] if v["name"] == "tau_iso" and v["muscle"].endswith("extensor"))
    assert tau_iso["source"] == "fit" and 0 < tau_iso["se"] < 0.1 * tau_iso["value"]  # N*m
    assert out["muscles"]["knee_flexion_r.extensor"].tau_iso == tau_iso["value"]
    assert len(out["muscles"]) == 66
    assert "muscles.json" in out["files"] and out["summary"]


def test_identification_errors():
    with pytest.raises(bt.InputError, match="one of the two"):
        bt.identify_muscles(SUBJECT)
    with pytest.raises(bt.InputError):
        bt.identify_muscles(SUBJECT, isokinetic=[SESSION], torque_channel="NoSuchChannel")
