"""Shared fixtures of the Python package's tests: the default rig (built once), the C++
reference program (python_reference) and a scratch folder."""

import os
import subprocess

import numpy as np
import pytest

import facies


@pytest.fixture(scope="session")
def rig():
    return facies.default_rig()


@pytest.fixture(scope="session")
def reference():
    """Runs python_reference (tests/python/reference.cc): the same calls from C++ alone."""
    program = os.environ.get("FACIES_PY_REFERENCE")
    if not program or not os.path.exists(program):
        pytest.skip("FACIES_PY_REFERENCE is not set (run through ctest)")

    def run(*args):
        return subprocess.run([program, *map(str, args)], check=True, capture_output=True,
                              text=True).stdout

    return run


def read_f32(path):
    return np.fromfile(path, dtype="<f4")


def pose_params(rig):
    """Every parameter at 0.4 of its maximum, the jaw half open: a pose that moves everything."""
    limits = rig.limits
    params = (0.4 * limits[:, 1]).astype(np.float32)
    params[rig.find_param("jaw_open")] = 0.5
    return params
