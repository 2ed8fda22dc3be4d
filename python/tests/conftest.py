"""pytest setup: the package comes from the build tree (GAITGEN_PYTHON_DIR, default
build/release/python) and the command from beside it, so the tests compare the module with the
very binary built from the same sources."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PYTHON_DIR = Path(os.environ.get("GAITGEN_PYTHON_DIR", REPO / "build" / "release" / "python"))
sys.path.insert(0, str(PYTHON_DIR))

import gaitgen  # noqa: E402
from gaitgen._paths import gaitgen_binary  # noqa: E402


@pytest.fixture(scope="session")
def binary():
    """The gaitgen executable built beside the module."""
    return gaitgen_binary()


@pytest.fixture(scope="session")
def cli(binary):
    """Runs ``gaitgen ARGS...`` (an argument vector) and returns the CompletedProcess."""
    def run(*args):
        return subprocess.run([binary, *args], capture_output=True, text=True, check=False)
    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """Runs ``gaitgen ARGS... --json -`` and returns the parsed document."""
    def run(*args):
        done = cli(*args, "--json", "-")
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)
    return run


def cli_message(done):
    """The message line the CLI printed for bad input (exit 2)."""
    assert done.returncode == 2, (done.returncode, done.stderr)
    return done.stderr.strip().splitlines()[-1]
