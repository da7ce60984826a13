"""The exception hierarchy and the one-line messages of the C++ library."""

import numpy as np
import pytest

import bodytwin as bt
from conftest import data


def test_hierarchy():
    assert issubclass(bt.Error, Exception)
    assert issubclass(bt.InputError, bt.Error)
    assert issubclass(bt.ParseError, bt.InputError)
    assert issubclass(bt.ModelError, bt.Error)
    assert issubclass(bt.NumericalError, bt.Error)
    assert not issubclass(bt.ModelError, bt.InputError)
    assert bt.ParseError.__module__ == "bodytwin"


def test_missing_file_is_an_input_error_with_the_cli_message(scratch):
    path = str(scratch / "missing.urdf")
    with pytest.raises(bt.InputError) as e:
        bt.load_urdf(path)
    assert str(e.value) == path + ": cannot open file (does it exist and is it readable?)"
    assert type(e.value) is bt.InputError


def test_malformed_urdf_is_a_parse_error_naming_the_source():
    with pytest.raises(bt.ParseError) as e:
        bt.parse_urdf("<robot name='x'><link name='a'>", "broken.urdf")
    assert str(e.value).startswith("broken.urdf: ")
    assert "\n" not in str(e.value)


def test_bad_arguments_are_input_errors():
    m = bt.fullbody_template()
    with pytest.raises(bt.InputError, match=r"^rnea: q: has 3 entries but the model has 39 DoFs"):
        m.rnea(np.zeros(3), np.zeros(39), np.zeros(39))
    with pytest.raises(bt.InputError, match=r"^f_ext: has shape \(2, 6\)"):
        m.rnea(np.zeros(39), np.zeros(39), np.zeros(39), np.zeros((2, 6)))
    with pytest.raises(bt.InputError, match=r"^stature 3 m is outside"):
        bt.fullbody_template(stature=3.0)
    with pytest.raises(bt.InputError, match="base: 'sideways' is not one of auto, fixed, floating"):
        bt.load_urdf(data("urdf", "two_link_arm.urdf"), base="sideways")


def test_unknown_name_is_a_model_error():
    with pytest.raises(bt.ModelError, match=r"unknown DoF 'elbow_flexion_x'"):
        bt.fullbody_template().dof_index("elbow_flexion_x")


def test_singular_mass_matrix_is_a_numerical_error():
    # A chain of massless links: M(q) = 0, so forward dynamics has no answer.
    urdf = """<robot name="massless">
      <link name="base"/><link name="a"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""
    m = bt.parse_urdf(urdf, "massless.urdf", base="fixed")
    message = "aba: joint 'j' moves no mass (articulated inertia D = 0); the mass matrix is singular"
    for call in (m.aba, m.aba_derivatives):
        with pytest.raises(bt.NumericalError) as e:
            call(np.zeros(1), np.zeros(1), np.zeros(1))
        assert str(e.value) == message


def test_recording_errors(scratch):
    with pytest.raises(bt.InputError):
        bt.read_recording(str(scratch / "trial.xyz"))
    truncated = scratch / "truncated.c3d"
    truncated.write_bytes(open(data("c3d", "walking5.c3d"), "rb").read()[:300])
    with pytest.raises(bt.ParseError) as e:
        bt.read_recording(str(truncated))
    assert str(e.value).startswith(str(truncated) + ":")
