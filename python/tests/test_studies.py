"""The lifting and walking studies of `bodytwin optimize-exo` from Python.

A converged study takes minutes under the sanitizers (the C++ tests solve
them: CliOptimizeExo.*); here two IPOPT iterations show the binding reaches
the solver with the options given, reports the unconverged solve as such (not
as a design), stops after the failed no-exo solve and writes its files; bad
options raise InputError with the CLI's kind of message."""

import json
import os

import pytest

import bodytwin as bt


@pytest.fixture(scope="module")
def subject():
    return bt.fullbody_template(1.73, 81.68), bt.fullbody_muscle_set(81.68, 1.73)


@pytest.mark.parametrize("study", ["lifting", "walking"])
def test_an_unconverged_solve_is_reported_and_stops_the_study(subject, scratch, study):
    model, muscles = subject
    lines = []
    if study == "lifting":
        r = bt.lifting_study(model, muscles, str(scratch / "out"), intervals=(6, 5, 6), max_iterations=2,
                             progress=lines.append)
    else:
        r = bt.walking_study(model, muscles, str(scratch / "out"), intervals=(6, 2), max_iterations=2,
                             progress=lines.append)
    assert r["converged"] is False
    assert r["failure"].startswith("without exo: max_iterations (IPOPT Maximum_Iterations_Exceeded): 2 iterations")
    assert "not attempted" in r["design"]["stopped"]
    assert r["design"]["task"] == study
    assert r["design"]["report"]["no_exo"]["iterations"] == 2
    with open(scratch / "out" / "solver_no_exo.json") as f:
        assert json.load(f)["status"] == "max_iterations"
    assert not os.path.exists(scratch / "out" / "solver_exo.json")
    # The solved case's trajectories as arrays, the CSV's columns after stage and time.
    assert list(r["trajectories"]) == ["no_exo"]
    t = r["trajectories"]["no_exo"]
    assert t["values"].shape == (len(t["time"]), len(t["columns"]))
    assert t["time"][0] == 0 and all(b >= a for a, b in zip(t["time"], t["time"][1:]))
    assert set(t["stage"]) >= ({"bend", "lift"} if study == "lifting" else set())
    assert any("solving " + study in line for line in lines)


def test_bad_options_raise_input_error(subject, scratch):
    model, muscles = subject
    out = str(scratch / "bad")
    with pytest.raises(bt.InputError, match="device: 'hip-spring' does not fit the lifting task's joints; use back-spring"):
        bt.lifting_study(model, muscles, out, device="hip-spring")
    with pytest.raises(bt.InputError, match="intervals: "):
        bt.lifting_study(model, muscles, out, intervals=(0, 5, 6))
    with pytest.raises(bt.InputError, match="box_mass"):
        bt.lifting_study(model, muscles, out, box_mass=-2)
    with pytest.raises(bt.InputError, match="speed: give the walking speed in m/s"):
        bt.walking_study(model, muscles, out, speed=9)
    with pytest.raises(bt.InputError, match="walking needs 2 whole numbers"):
        bt.walking_study(model, muscles, out, intervals=(6, 5, 6))
    assert not os.path.exists(out)
