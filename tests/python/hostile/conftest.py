"""Shared fixture of the hostile-master tests: the packaged FMUs, extracted once per session into
a directory the child processes are pointed to ($HOSTILE_FMU_DIR)."""

import os
import tempfile
import zipfile
from pathlib import Path

import pytest

from hostile_util import FMU_DIR, NAMES


@pytest.fixture(scope="session")
def fmu_env():
    files = {sub: FMU_DIR / f"{sub}.fmu" for n in NAMES for sub in (n, f"fmi3/{n}")}
    missing = [str(f) for f in files.values() if not f.is_file()]
    if missing:
        pytest.fail(f"build the FMUs first (cargo run --release -p fmu-build): missing {missing}")
    d = Path(tempfile.mkdtemp(prefix="hostile-fmus-"))
    for sub, f in files.items():  # FMI 2.0 units in d/<name>, FMI 3.0 units in d/fmi3/<name>
        with zipfile.ZipFile(f) as z:
            z.extractall(d / sub)
    return dict(os.environ, HOSTILE_FMU_DIR=str(d), RUST_BACKTRACE="0")
