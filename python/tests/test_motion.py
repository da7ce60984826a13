"""Inverse kinematics and dynamics of walking5.c3d against the C++ library's
results, and inverse dynamics against the model's own RNEA."""

import numpy as np
import pytest

import bodytwin as bt
from conftest import data, reference

SUBJECT, TRIAL = data("subjects", "walking5.yaml"), data("c3d", "walking5.c3d")
FIRST, LAST = 500, 600  # 0.4 s: the left foot on plate 1, the right one reaching plate 2


@pytest.fixture(scope="module")
def walk():
    model = bt.scale(SUBJECT)["model"]
    trial = bt.read_recording(TRIAL)
    ik = bt.inverse_kinematics(model, trial, first_frame=FIRST, last_frame=LAST)
    return model, trial, ik


def test_ik_and_id_equal_cpp(walk):
    model, trial, ik = walk
    ref = reference("motion", SUBJECT, TRIAL, str(FIRST), str(LAST))
    np.testing.assert_allclose(ik["q"], ref["ik_q"], rtol=1e-12, atol=1e-12)
    assert ik["median_rms"] == pytest.approx(ref["ik_median_rms"], rel=1e-12)
    idyn = bt.inverse_dynamics(model, ik["time"], ik["q"], trial)
    np.testing.assert_allclose(idyn["tau"], ref["id_tau"], rtol=1e-10, atol=1e-9)
    assert idyn["residual_force_rms"] == pytest.approx(ref["id_residual_force_rms"], rel=1e-10)


def test_ik_result(walk):
    model, _, ik = walk
    frames = LAST - FIRST + 1
    assert ik["dofs"] == model.dof_names
    assert ik["q"].shape == (frames, 39) and ik["time"].shape == (frames,)
    assert all(ik["solved"]) and ik["rms"].shape == (frames,)
    assert 0.005 < ik["median_rms"] < 0.02  # README: 10-15 mm per frame on walking5
    assert np.all(ik["max"] >= ik["rms"])
    assert set(ik["worst"]) <= set(ik["markers"])


def test_id_without_plates_is_the_rnea_of_the_filtered_motion(walk):
    model, _, ik = walk
    idyn = bt.inverse_dynamics(model, ik["time"], ik["q"])
    assert idyn["contacts"] == []
    for k in (0, 50, 100):
        expected = model.rnea(idyn["q"][k], idyn["qdot"][k], idyn["qddot"][k])
        np.testing.assert_allclose(idyn["tau"][k], expected, rtol=1e-12, atol=1e-9)
    # Without the floor's reaction the root holds the whole body up.
    assert idyn["residual_force_rms"] == pytest.approx(idyn["body_weight"], rel=0.2)


def test_id_applies_the_plate_to_a_foot(walk):
    model, trial, ik = walk
    idyn = bt.inverse_dynamics(model, ik["time"], ik["q"], trial)
    plate1 = idyn["contacts"][0]
    assert plate1 == {"plate": 1, "body": "foot_l", "samples": LAST - FIRST + 1, "unassigned": 0}
    # The plates carry the body: the root's residual is a fraction of the weight.
    assert idyn["residual_force_rms"] < 0.5 * idyn["body_weight"]
    assert idyn["supported_samples"] > 0 and idyn["supported_force_rms"] < 0.5 * idyn["body_weight"]
    # The mass the plates imply where they see every foot: a person's, whatever the model assumes.
    assert idyn["plate_mass_samples"] > 0 and 30 < idyn["plate_mass"] < 120
    assert idyn["model_mass"] == pytest.approx(model.total_mass, rel=1e-12)
    with pytest.raises(bt.InputError):
        bt.inverse_dynamics(model, ik["time"][:3], ik["q"][:3])
