"""Models and dynamics: the bindings against the C++ library's own values, and
the algorithms against each other."""

import numpy as np
import pytest

import bodytwin as bt
from conftest import data

# Dynamics must equal the C++ values to rounding (the same code runs on both sides).
TOL = 1e-12


def close(actual, expected, tol=TOL):
    expected = np.asarray(expected, dtype=float)
    np.testing.assert_allclose(actual, expected, rtol=tol, atol=tol * max(1.0, np.abs(expected).max()))


@pytest.fixture(scope="module")
def model():
    # The reference program's model: the template for 1.80 m, 80 kg, female.
    return bt.fullbody_template(stature=1.8, mass=80.0, sex="female")


def state(ref):
    return [np.array(ref[k]) for k in ("q", "qdot", "qddot", "tau_in")]


def test_template_description(model, dynamics_reference):
    assert model.nv == model.nq == 39
    assert model.dof_names[:6] == ["root_tx", "root_ty", "root_tz", "root_tilt", "root_list", "root_rotation"]
    assert "knee_flexion_r" in model.dof_names
    assert len(model.body_names) == 39
    assert model.total_mass == pytest.approx(80.0, abs=1e-9)
    assert model.total_mass == dynamics_reference["total_mass"]
    assert "thigh_r" in model.segment_names
    info = model.info()
    assert set(info) == {"name", "nv", "dof_names", "bodies", "total_mass_kg", "markers", "segments", "groups"}
    assert info["markers"] == model.marker_names
    assert sum(s["mass_kg"] for s in info["segments"]) == pytest.approx(80.0, rel=1e-12)
    hip = next(g for g in info["groups"] if g["name"] == "hip_r")
    assert hip["dofs"] == ["hip_flexion_r", "hip_adduction_r", "hip_rotation_r"]
    assert model.q_min.shape == model.q_max.shape == (39,)
    assert np.all(model.q_min <= model.q_max)
    np.testing.assert_array_equal(model.gravity, [0, 0, -9.81])
    assert model.dof_index("knee_flexion_r") == model.dof_names.index("knee_flexion_r")


def test_dynamics_equal_cpp(model, dynamics_reference):
    ref = dynamics_reference
    q, qd, qdd, tau = state(ref)
    f_ext = np.array(ref["f_ext"])
    close(model.rnea(q, qd, qdd), ref["rnea"])
    close(model.rnea(q, qd, qdd, f_ext), ref["rnea_f_ext"])
    close(model.crba(q), ref["crba"])
    close(model.aba(q, qd, tau), ref["aba"])
    close(model.aba(q, qd, tau, f_ext=f_ext), ref["aba_f_ext"])
    close(model.nonlinear_effects(q, qd), ref["nle"])
    close(model.gravity_torques(q), ref["gravity"])


def test_aba_derivatives_equal_cpp(model, dynamics_reference):
    ref = dynamics_reference
    q, qd, _, tau = state(ref)
    qdd, dq, dqd, dtau = model.aba_derivatives(q, qd, tau)
    close(qdd, ref["aba"])
    close(dq, ref["dqddot_dq"])
    close(dqd, ref["dqddot_dqdot"])
    close(dtau, ref["dqddot_dtau"])


def test_algorithms_agree_with_each_other(model, dynamics_reference):
    q, qd, qdd, tau = state(dynamics_reference)
    M = model.crba(q)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    close(M @ qdd + model.nonlinear_effects(q, qd), model.rnea(q, qd, qdd), 1e-10)
    close(model.aba(q, qd, model.rnea(q, qd, qdd)), qdd, 1e-9)
    close(model.gravity_torques(q), model.rnea(q, np.zeros(39), np.zeros(39)))


def test_aba_derivatives_match_finite_differences(model, dynamics_reference):
    q, qd, _, tau = state(dynamics_reference)
    _, dq, dqd, dtau = model.aba_derivatives(q, qd, tau)
    # Central differences; the hands' accelerations reach 1e4 rad/s^2, so a
    # smaller step loses more to rounding than it gains in truncation.
    h = 1e-4
    for j in (3, 10, 25):
        e = np.zeros(39)
        e[j] = h
        for analytic, fd in (
            (dq[:, j], (model.aba(q + e, qd, tau) - model.aba(q - e, qd, tau)) / (2 * h)),
            (dqd[:, j], (model.aba(q, qd + e, tau) - model.aba(q, qd - e, tau)) / (2 * h)),
            (dtau[:, j], (model.aba(q, qd, tau + e) - model.aba(q, qd, tau - e)) / (2 * h)),
        ):
            assert np.abs(fd - analytic).max() <= 1e-5 * np.abs(analytic).max()


def test_inputs_lists_and_strided_arrays(model):
    z = np.zeros(39)
    tau = model.rnea(z, z, z)
    close(model.rnea([0.0] * 39, [0] * 39, z), tau)  # lists and integers convert
    wide = np.zeros((39, 2))
    close(model.rnea(wide[:, 0], z, z), tau)  # a strided view is copied, not misread
    # Standing still, the root carries the body weight and nothing else moves.
    assert tau[2] == pytest.approx(80.0 * 9.81, rel=1e-12)


def test_gravity_can_be_changed():
    m = bt.fullbody_template()
    z = np.zeros(m.nv)
    m.gravity = [0.0, 0.0, -1.62]
    assert m.rnea(z, z, z)[2] == pytest.approx(75.0 * 1.62, rel=1e-12)


def test_urdf_round_trip(model, dynamics_reference, scratch):
    path = str(scratch / "template.urdf")
    model.save_urdf(path)
    again = bt.load_urdf(path)
    assert again.dof_names == model.dof_names
    assert again.marker_names == model.marker_names
    q, qd, qdd, _ = state(dynamics_reference)
    close(again.rnea(q, qd, qdd), dynamics_reference["rnea"])
    assert bt.parse_urdf(model.to_urdf(), "text").nv == 39


def test_shipped_urdf_fixed_and_floating_base():
    fixed = bt.load_urdf(data("urdf", "two_link_arm.urdf"))
    floating = bt.load_urdf(data("urdf", "two_link_arm.urdf"), base="floating")
    assert floating.nv == fixed.nv + 6
    assert floating.dof_names[6:] == fixed.dof_names
    assert fixed.crba(np.zeros(fixed.nv)).shape == (fixed.nv, fixed.nv)
