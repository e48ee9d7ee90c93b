"""Shared fixtures of the Python tests: where the source tree and the ipbench program are, and temporary folders.

ctest runs pytest with PYTHONPATH=<build>/python:<source>/examples/python, IPBENCH_SOURCE_DIR and IPBENCH_CLI set
(tests/python/CMakeLists.txt)."""
import json
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("IPBENCH_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("IPBENCH_CLI", os.path.join(SOURCE_DIR, "build", "ipbench"))
IMPULSE = os.path.join(SOURCE_DIR, "scenarios", "impulse_1N.yaml")


@pytest.fixture
def source_dir():
    return SOURCE_DIR


def run_cli(*args, check=True):
    """Runs the ipbench program; returns (exit code, stdout, stderr)."""
    p = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check and p.returncode not in (0, 1):
        raise AssertionError(f"ipbench {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def read_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)
