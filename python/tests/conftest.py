"""Shared fixtures: the built `retractbench` executable and the source tree (set by CTest)."""

import os
import pathlib
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("RETRACTBENCH_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
sys.path.insert(0, str(SOURCE_DIR / "examples"))


@pytest.fixture(scope="session")
def exe():
    path = os.environ.get("RETRACTBENCH_EXE", str(SOURCE_DIR / "build" / "suite" / "retractbench"))
    assert os.access(path, os.X_OK), f"{path}: the retractbench executable is not built"
    return path


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


def run(args, timeout=120, **kwargs):
    """Runs a command, returns the CompletedProcess (text); never hangs past `timeout`."""
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kwargs)
