"""Shared fixtures of the Python module's tests: where the sources, the CLI and the module are.

ctest sets TWISTBENCH_SOURCE_DIR, TWISTBENCH_CLI and PYTHONPATH (python/CMakeLists.txt); run by
hand, the defaults are the source tree around this file and its build/ folder.
"""
import os
import pathlib
import subprocess
import sys

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("TWISTBENCH_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("TWISTBENCH_BUILD_DIR", SOURCE_DIR / "build"))
CLI = pathlib.Path(os.environ.get("TWISTBENCH_CLI", BUILD_DIR / "tools" / "twistbench"))
if str(BUILD_DIR / "python") not in sys.path and "PYTHONPATH" not in os.environ:
    sys.path.insert(0, str(BUILD_DIR / "python"))

SCENARIOS = SOURCE_DIR / "scenarios"
DATA = pathlib.Path(__file__).resolve().parent / "data"


def run_cli(*args, check=True):
    """Runs the CLI; returns the CompletedProcess (text)."""
    done = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"twistbench {' '.join(map(str, args))} exited {done.returncode}:\n"
                             f"{done.stdout}\n{done.stderr}")
    return done


@pytest.fixture
def cli():
    return run_cli
