"""conftest.py: what the module's tests share: the source tree, the program `sabot` of the same
build (SABOT_CLI, set by ctest; else build/sabot), and running it. The module is the build's
(PYTHONPATH=BUILD/python, set by ctest)."""

import os
import subprocess

import pytest

SOURCE = os.environ.get("SABOT_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("SABOT_CLI") or os.path.join(SOURCE, "build", "sabot")
DESIGNS = sorted(os.path.join(SOURCE, "designs", f)
                 for f in os.listdir(os.path.join(SOURCE, "designs")) if f.endswith(".yaml"))
MODES = ("cg", "heel", "contact")


def cli(*args, check=True, cwd=None):
    """Runs `sabot ARGS`: (exit status, stdout, stderr)."""
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd,
                       timeout=300)
    if check and p.returncode != 0:
        raise AssertionError("sabot %s: exit %d: %s" % (" ".join(map(str, args)), p.returncode,
                                                        p.stderr))
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="session")
def source():
    return SOURCE


def design_path(name):
    return os.path.join(SOURCE, "designs", name + ".yaml")
