"""Torque muscles and muscle sets against the C++ library's values and their own
definitions (curve derivatives, the activation inverse)."""

import numpy as np
import pytest

import bodytwin as bt


@pytest.fixture(scope="module")
def hip():
    return bt.muscle_from_data_set("anderson2007", "hip_extension", mass=80.0, height=1.8)


def test_set_on_the_template_equals_cpp(dynamics_reference):
    ref = dynamics_reference
    model = bt.fullbody_template(stature=1.8, mass=80.0, sex="female")
    muscles = bt.fullbody_muscle_set(mass=80.0, height=1.8)
    assert len(muscles) == 66
    assert muscles.names[0] == "lumbar_flexion.extensor"
    tau, dq, dqd, da = muscles.evaluate(model, np.array(ref["q"]), np.array(ref["qdot"]), np.array(ref["activation"]))
    for got, key in ((tau, "muscle_tau"), (dq, "muscle_dtau_dq"), (dqd, "muscle_dtau_dqdot"), (da, "muscle_dtau_da")):
        np.testing.assert_allclose(got, ref[key], rtol=1e-12, atol=1e-12)
    assert tau.shape == (39,) and da.shape == (66,)
    assert np.all(tau[:6] == 0)  # the floating root has no muscles


def test_evaluate_is_consistent(hip):
    e = hip.evaluate(0.4, qdot=-0.8, activation=0.6)
    assert e["joint_torque"] == pytest.approx(hip.torque_sign * e["fiber_torque"], rel=1e-15)
    assert e["joint_torque"] == pytest.approx(hip.joint_torque(0.4, -0.8, 0.6), rel=1e-12)
    assert e["fiber_angle"] == pytest.approx(0.4)
    assert e["omega_norm"] == pytest.approx(hip.torque_sign * -0.8 / hip.omega_max)
    h = 1e-6
    for key, f in (
        ("dtau_dq", lambda d: hip.joint_torque(0.4 + d, -0.8, 0.6)),
        ("dtau_dqdot", lambda d: hip.joint_torque(0.4, -0.8 + d, 0.6)),
        ("dtau_da", lambda d: hip.joint_torque(0.4, -0.8, 0.6 + d)),
    ):
        assert e[key] == pytest.approx((f(h) - f(-h)) / (2 * h), rel=1e-6)


def test_anderson_scaling(hip):
    # tau_iso = c1 * m * h * g (Anderson 2007 Table 3), so it scales with mass x height.
    other = bt.muscle_from_data_set("anderson2007", "hip_extension", mass=40.0, height=1.8)
    assert hip.tau_iso == pytest.approx(2 * other.tau_iso, rel=1e-12)
    assert hip.omega_max == other.omega_max
    assert hip.to_dict()["tau_iso_Nm"] == hip.tau_iso


def test_joint_torque_broadcasts(hip):
    q = np.linspace(-0.5, 1.5, 7)
    tau = hip.joint_torque(q, 0.0, np.array([[0.0], [1.0]]))
    assert tau.shape == (2, 7)
    assert tau[1, 3] == hip.joint_torque(q[3], 0.0, 1.0)
    assert np.all(np.abs(tau[1]) > np.abs(tau[0]))  # activation adds torque


def test_activation_for_torque_inverts(hip):
    tau = hip.joint_torque(0.3, 0.5, 0.7)
    inv = hip.activation_for_torque(tau, 0.3, 0.5)
    assert inv["valid"] and inv["feasible"]
    assert inv["activation"] == pytest.approx(0.7, rel=1e-12)
    assert not hip.activation_for_torque(100 * tau, 0.3, 0.5)["feasible"]


def test_curves(hip):
    active = hip.active_curve
    x = np.linspace(active.x_min, active.x_max, 5)
    y = active(x)
    assert y.shape == (5,)
    assert isinstance(float(active(0.2)), float)
    h = 1e-6
    np.testing.assert_allclose(
        active.derivative(x[1:4]), (active(x[1:4] + h) - active(x[1:4] - h)) / (2 * h), rtol=1e-6, atol=1e-8
    )
    assert hip.velocity_curve(0.0) == pytest.approx(1.0)  # isometric
    c = hip.curves(np.array([0.0, 0.5]))
    assert set(c) == {"fiber_angle", "ta", "tv", "tp"}
    assert c["ta"][1] == pytest.approx(hip.evaluate(0.5)["ta"])
    assert hip.curves_svg().startswith("<svg")
    unit = bt.muscle_from_data_set("unit", "extensor")
    assert unit.tau_iso == 1.0 and unit.passive_curve is not None


def test_set_round_trip(scratch):
    muscles = bt.fullbody_muscle_set(mass=70.0, height=1.7, leg_set="gymnast")
    path = str(scratch / "model.muscles.json")
    muscles.save(path)
    again = bt.load_muscle_set(path)
    assert again.names == muscles.names
    assert again.subject_mass == 70.0 and again.subject_height == 1.7
    assert bt.MuscleSet.from_dict(muscles.to_dict()).to_dict() == muscles.to_dict()
    knee = again["knee_flexion_r.extensor"]
    assert knee.dof == "knee_flexion_r" and knee.torque_sign == -1
    assert again[-1].name == muscles.names[-1]


def test_muscle_errors():
    assert "anderson2007" in bt.muscle_data_sets()
    assert "hip_extension" in bt.muscle_data_set_muscles("anderson2007")
    with pytest.raises(bt.InputError):
        bt.muscle_from_data_set("anderson2008", "hip_extension")
    with pytest.raises(bt.InputError):
        bt.fullbody_muscle_set(leg_set="nope")
    with pytest.raises(bt.ParseError, match=r"^settings.json: "):
        bt.MuscleSet.from_dict({"format": "other"}, "settings.json")
    with pytest.raises(KeyError):
        bt.fullbody_muscle_set()["no_such.muscle"]
    # A model without the set's DoFs.
    arm = bt.parse_urdf(bt.fullbody_template().to_urdf().replace("knee_flexion_r", "knee_r"), "renamed.urdf")
    with pytest.raises(bt.ModelError, match="knee_flexion_r"):
        bt.fullbody_muscle_set().evaluate(arm, np.zeros(39), np.zeros(39), np.zeros(66))
