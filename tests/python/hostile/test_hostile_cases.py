"""Every hostile-master case of cases.py, each in its own process (see cases.py)."""

import subprocess
import sys
from pathlib import Path

import pytest

from hostile_util import HERE, run_child

CASES = subprocess.run([sys.executable, str(HERE / "cases.py"), "--list"], capture_output=True,
                       text=True, check=True).stdout.split()


@pytest.mark.parametrize("case", CASES)
def test_case(fmu_env, case):
    p = run_child(fmu_env, [HERE / "cases.py", case], timeout=120)
    assert f"PASS {case}" in p.stdout
