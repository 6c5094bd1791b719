"""Shared fixtures of the Python package's tests (run by ctest, label `python`).

ctest sets SOFTSERVO_SOURCE_DIR and puts the build tree's package first on
PYTHONPATH (tests/python/CMakeLists.txt)."""
import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("SOFTSERVO_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def configs():
    return SOURCE / "configs"


@pytest.fixture
def default_task(configs):
    return configs / "sim_point_2dof.toml"


@pytest.fixture
def fast_task(configs):
    """A short run: the linear plant, a few seconds of loop time."""
    return configs / "linear_point_2dof.toml"
