"""Helpers of the hostile-master tests (a module of its own, so as not to import a conftest)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
FMU_DIR = ROOT / "target" / "fmu"
NAMES = ("UavPlant", "TrackingController", "UavPlant6Dof", "TrajectoryGenerator")


def run_child(env, args, timeout):
    """Runs a child Python; a crash (signal) or a hang (timeout) is a failure of this test only."""
    try:
        p = subprocess.run([sys.executable, *map(str, args)], env=env, capture_output=True,
                           text=True, timeout=timeout, cwd=ROOT)
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"hang: {args} did not finish in {timeout} s\n{(e.stdout or '')[-3000:]}")
    if p.returncode != 0:
        how = f"killed by signal {-p.returncode}" if p.returncode < 0 else f"exit {p.returncode}"
        pytest.fail(f"{args}: {how}\nstdout:\n{p.stdout[-3000:]}\nstderr:\n{p.stderr[-6000:]}")
    return p
