"""The worked optimal-control examples: their known optima, and the C++
library's solve of the same problem."""

import numpy as np
import pytest

import bodytwin as bt
from conftest import reference


def test_catalogue():
    names = bt.ocp_examples()
    assert {"cartpole", "double-integrator", "bryson-denham", "pendulum-spring", "squat"} <= set(names)
    assert "J* = 12" in names["double-integrator"]


def test_double_integrator_reaches_the_analytic_optimum():
    lines = []
    r = bt.ocp_example("double-integrator", progress=lines.append)
    assert r["converged"] and r["status"] == "optimal" and r["usable"]
    assert r["objective"] == pytest.approx(12.0, rel=1e-6)  # J* = 12
    stage = r["stages"][0]
    t, u = stage["time"], stage["controls"][:, 0]
    np.testing.assert_allclose(u[:-1], 6 - 12 * t[:-1], atol=1e-5)  # u*(t) = 6 - 12 t, m/s^2
    assert stage["states"].shape == (len(t), 2) and r["state_names"] and r["control_names"]
    np.testing.assert_allclose(stage["states"][-1], [1.0, 0.0], atol=1e-8)  # at rest 1 m further
    assert len(lines) >= r["iterations"]  # one progress line per IPOPT iteration


def test_pendulum_spring_finds_the_free_oscillation():
    r = bt.ocp_example("pendulum-spring")
    assert r["converged"]
    k_star = 0.5 * (2 * np.pi / 1.0) ** 2  # k* = I (2 pi / P)^2 [N*m/rad]
    assert r["parameters"]["stiffness"] == pytest.approx(k_star, rel=1e-4)


def test_equals_cpp():
    ref = reference("ocp", "cartpole")
    r = bt.ocp_example("cartpole")
    assert r["status"] == ref["status"] and r["iterations"] == ref["iterations"]
    assert r["objective"] == pytest.approx(ref["objective"], rel=1e-12)
    np.testing.assert_allclose(r["stages"][0]["states"], ref["first_stage_states"], rtol=1e-12, atol=1e-12)
    assert r["diagnosis"] == ref["diagnosis"]


def test_failure_is_reported_not_raised_and_bad_options_raise():
    r = bt.ocp_example("cartpole", max_iterations=2)
    assert not r["converged"] and r["status"] == "max_iterations" and r["iterations"] == 2
    with pytest.raises(bt.InputError, match=r"^ocp example: unknown example 'pendulum'; choose one of "):
        bt.ocp_example("pendulum")
    with pytest.raises(bt.InputError, match=r"^hessian: 'newton' is not one of auto, lbfgs, exact"):
        bt.ocp_example("cartpole", hessian="newton")
