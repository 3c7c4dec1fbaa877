"""Shared fixtures of the Python tests (tests/python/, docs/python.md).

CTest runs them with PYTHONPATH=<build>/python, AFSIM_BINARY=<build>/afsim (the CLI the module
is compared with) and AFSIM_SOURCE_DIR (python/CMakeLists.txt). By hand:
    PYTHONPATH=build/python AFSIM_BINARY=build/afsim /usr/bin/python3 -m pytest tests/python
"""

import os
import subprocess
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

SOURCE_DIR = Path(os.environ.get("AFSIM_SOURCE_DIR", Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def source_dir() -> Path:
    return SOURCE_DIR


@pytest.fixture(scope="session")
def afsim_cli() -> Path:
    """The afsim program of the same build."""
    path = os.environ.get("AFSIM_BINARY")
    if not path:
        pytest.fail("AFSIM_BINARY is not set (the afsim program to compare with)")
    return Path(path)


def run_cli(cli: Path, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    """Runs the afsim program; check: it must succeed."""
    p = subprocess.run([str(cli), *args], capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"afsim {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


def cli_error(cli: Path, *args: str) -> str:
    """The one-line message of a failing afsim command, without the "afsim: error: " prefix."""
    p = run_cli(cli, *args, check=False)
    assert p.returncode != 0, f"afsim {' '.join(args)} succeeded"
    lines = [l for l in p.stderr.splitlines() if l.startswith("afsim: error: ")]
    assert len(lines) == 1, p.stderr
    return lines[0][len("afsim: error: "):]
