"""Shared fixture of the hostile-master tests: the packaged FMUs, extracted once per session into
a directory the child processes are pointed to ($HOSTILE_FMU_DIR)."""

import os
import sys
import tempfile
import zipfile
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from hostile_util import FMU_DIR, NAMES  # noqa: E402


@pytest.fixture(scope="session")
def fmu_env():
    missing = [n for n in NAMES if not (FMU_DIR / f"{n}.fmu").is_file()]
    if missing:
        pytest.fail(f"build the FMUs first (cargo run --release -p fmu-build): missing {missing}")
    d = Path(tempfile.mkdtemp(prefix="hostile-fmus-"))
    for n in NAMES:
        with zipfile.ZipFile(FMU_DIR / f"{n}.fmu") as z:
            z.extractall(d / n)
    return dict(os.environ, HOSTILE_FMU_DIR=str(d), RUST_BACKTRACE="0")
