"""The README's commands meet bad arguments with one clear line and a non-zero exit."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAIN_JOB = os.path.join(ROOT, "examples", "fly_paper_scenario.py")


@pytest.mark.parametrize(
    "arguments, says",
    [
        (["--step", "-1"], "--step: '-1' must be > 0"),
        (["--step", "0"], "--step: '0' must be > 0"),
        (["--step", "abc"], "--step: 'abc' is not a number"),
        (["--duration", "nan"], "--duration: 'nan' is not finite"),
        (["--wind", "-3"], "--wind: '-3' must be >= 0"),
        (["--ell", "inf"], "--ell: 'inf' is not finite"),
        (["--step", "400"], "--step 400 is longer than --duration 300"),
        (["--fmu-dir", "/nonexistent"], "/nonexistent/UavPlant.fmu not found"),
        (["--no-such-option"], "unrecognized arguments: --no-such-option"),
    ],
)
def test_main_job_refuses_bad_arguments_in_one_line(arguments, says):
    run = subprocess.run([sys.executable, MAIN_JOB, *arguments], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1, run.stderr
    assert says in lines[0]
    assert run.stdout == ""
