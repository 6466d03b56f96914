"""Shared fixtures of the Python package's tests (ctest python/package and python/dask_batch set
PYTHONPATH to the build tree's package, FLIGHTID_CLI to the command line it was built with and
FLIGHTID_SOURCE_DIR to the checkout)."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("FLIGHTID_SOURCE_DIR",
                                     pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def source():
    return SOURCE


@pytest.fixture
def cli():
    path = os.environ.get("FLIGHTID_CLI")
    if not path:
        pytest.skip("FLIGHTID_CLI is not set (run through ctest)")

    def run(*args, check=True, cwd=SOURCE):
        result = subprocess.run([path, *map(str, args)], cwd=cwd, capture_output=True,
                                text=True)
        if check and result.returncode != 0:
            raise AssertionError(f"flightid {' '.join(map(str, args))} exited "
                                 f"{result.returncode}: {result.stderr}")
        return result

    return run
