"""A flight that fails in the middle must fail as an exception, never crash the process.

Before the fix, a failing closed-loop test made the whole pytest run die with SIGSEGV (exit 139)
in a later garbage collection. The cause: PythonFMU 0.7.0 (the other-plant tests' FMUs, which
run Python inside this interpreter) releases a reference it does not own to its slave module's
globals at each fmi2Instantiate, which frees them while the module is alive; the next full
collection (likelier after a failure, whose traceback allocates) walks into the freed dict.
uav_track.master now gives that reference back (``_PythonFmuGuard``). The flights run in a
child process, so a crash is seen as its exit code instead of taking this run down.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def test_flights_failing_mid_run_end_the_process_normally(plant_fmu, controller_fmu, tmp_path):
    pytest.importorskip("pythonfmu")
    run = subprocess.run(
        [sys.executable, str(HERE / "failing_flight.py"), plant_fmu, controller_fmu, str(tmp_path)],
        capture_output=True, text=True, timeout=300,
    )
    assert run.returncode == 0, f"exit {run.returncode}\n{run.stdout}\n{run.stderr[-3000:]}"
    lines = run.stdout.splitlines()
    for prefix in ("assertion, UavPlant: planted failure at t = ",
                   "assertion, PythonFMU plant: planted failure at t = ",
                   "FMU error: ", "NaN plant: "):
        assert any(line.startswith(prefix) for line in lines), run.stdout
    assert lines[-1] == "finished normally", run.stdout
    assert "Fatal Python error" not in run.stderr, run.stderr

