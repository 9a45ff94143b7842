"""pytest set-up for the Python module's tests: the package from the build tree (MPS_PYTHON_DIR,
set by CTest to <build>/python) and the C++ runner (MPS_RUN) for the checkpoint round trip."""

import os
import sys

import pytest

_python_dir = os.environ.get("MPS_PYTHON_DIR")
if _python_dir:
    sys.path.insert(0, _python_dir)


@pytest.fixture
def mps_run():
    path = os.environ.get("MPS_RUN")
    if not path or not os.path.exists(path):
        pytest.fail("MPS_RUN must name the built mps_run (CTest sets it)")
    return path


@pytest.fixture
def scenes_dir():
    return os.path.join(os.path.dirname(__file__), "..", "..", "samples", "scenes")
