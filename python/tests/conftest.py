"""Shared fixtures: the shipped data, a scratch folder, and the values the C++
library computes alone (python_reference) for the bindings to match."""

import json
import os
import subprocess
from pathlib import Path

import pytest

DATA = Path(os.environ.get("BODYTWIN_DATA_DIR", Path(__file__).resolve().parents[2] / "data"))


def data(*parts):
    return str(DATA.joinpath(*parts))


def reference(*args):
    """JSON printed by the C++ reference program (python/tests/reference.cpp)."""
    exe = os.environ.get("BODYTWIN_PYTHON_REFERENCE")
    if not exe:
        pytest.skip("BODYTWIN_PYTHON_REFERENCE is not set (run through ctest)")
    # The reference program carries its own sanitizer runtime: not the one preloaded into python.
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    out = subprocess.run([exe, *args], check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out)


@pytest.fixture(scope="session")
def dynamics_reference():
    return reference("dynamics")


@pytest.fixture
def scratch(tmp_path):
    """A fresh folder for files a test writes (under the build's test-tmp when run by ctest)."""
    base = os.environ.get("BODYTWIN_TEST_TMP")
    if not base:
        return tmp_path
    path = Path(base) / "python" / tmp_path.name
    path.mkdir(parents=True, exist_ok=True)
    return path
