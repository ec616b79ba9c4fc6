"""Shared fixtures of the Python module's tests: the built module (PYTHONPATH=build/python, set
by ctest), the CLI beside it (MULTIARM_CLI) and the source tree (MULTIARM_SOURCE_DIR)."""
import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("MULTIARM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("MULTIARM_CLI", os.path.join(SOURCE_DIR, "build", "multiarm"))
SAND_POOL = os.path.join(SOURCE_DIR, "environments", "sand_pool.yaml")


def run_cli(*args, check=True):
    """Runs the multiarm command; returns (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"multiarm {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def cli_error(*args):
    """The one-line message of a CLI refusal (exit 2), without its 'multiarm CMD: error: ' prefix."""
    rc, _, err = run_cli(*args, check=False)
    assert rc == 2, err
    line = err.strip().splitlines()[-1]
    return line.split(": error: ", 1)[1]


@pytest.fixture(scope="session")
def multiarm():
    import multiarm as m
    return m


@pytest.fixture(scope="session")
def sand_pool(multiarm):
    return multiarm.Scene.from_file(SAND_POOL)


def load_json(path):
    with open(path) as f:
        return json.load(f)
