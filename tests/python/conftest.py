"""Shared fixtures of the Python module's tests: the ugvr executable, the bundled meshes, a CLI runner."""
import os
import subprocess
import sys

import pytest

SOURCE = os.environ.get("UGVR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
ONERA = os.path.join(SOURCE, "data", "onera-m6-small.vtu")
ONERA_SCENE = os.path.join(SOURCE, "data", "onera-small-default.json")
MIXED = os.path.join(SOURCE, "tests", "fixtures", "mesh-io", "mixed-ascii.vtu")


@pytest.fixture(scope="session")
def ugvr_exe():
    exe = os.environ.get("UGVR_EXE")
    if not exe or not os.access(exe, os.X_OK):
        pytest.fail("UGVR_EXE must name the built ugvr executable (ctest sets it)")
    return exe


@pytest.fixture
def cli(ugvr_exe, tmp_path):
    """cli(args...) -> the command's stdout; fails the test with its stderr when it exits with an error."""

    def run(*args):
        done = subprocess.run([ugvr_exe, *map(str, args)], capture_output=True, text=True, cwd=tmp_path)
        assert done.returncode == 0, f"ugvr {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run


def run_python(code, *args):
    """Runs `code` in a fresh interpreter with this one's path: (exit status, stdout, stderr)."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    done = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, timeout=300)
    return done.returncode, done.stdout, done.stderr
