"""Shared fixtures of the packaged-FMU tests (fmpy and libcosimpy).

The FMUs are (re)built once per session with ``cargo run --release -q -p fmu-build`` when they
are missing or older than any Rust source, manifest or the lock file. The tests import the
project's package ``uav_track`` (installed in editable mode by scripts/python-env.sh) and, as
plain modules, the helpers beside them (``support``, ``reference``, ...): pytest's default import
mode puts this folder on the path.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"
PLANT_FMU = FMU_DIR / "UavPlant.fmu"
CONTROLLER_FMU = FMU_DIR / "TrackingController.fmu"
PLANT_6DOF_FMU = FMU_DIR / "UavPlant6Dof.fmu"


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: long co-simulations (still part of the default run)")


def _inputs_of_the_build() -> list[Path]:
    """Everything fmu-build's output depends on: Rust sources, manifests, the lock file, the
    kept model descriptions and the files packed into the FMUs' resources/."""
    files = [ROOT / "Cargo.toml", ROOT / "Cargo.lock"]
    for folder in ("src", "fmus", "fmu-build", "modelDescription"):
        for path in (ROOT / folder).rglob("*"):
            if path.is_file() and (path.suffix in (".rs", ".toml", ".xml") or "resources" in path.parts):
                files.append(path)
    return [f for f in files if f.exists()]


def _fmus_are_stale() -> bool:
    fmus = (PLANT_FMU, CONTROLLER_FMU, PLANT_6DOF_FMU)
    if not all(f.exists() for f in fmus):
        return True
    built = min(f.stat().st_mtime for f in fmus)
    return any(f.stat().st_mtime > built for f in _inputs_of_the_build())


@pytest.fixture(scope="session")
def built_fmus() -> tuple[str, str]:
    """Paths of (UavPlant.fmu, TrackingController.fmu), built first if stale."""
    if _fmus_are_stale():
        run = subprocess.run(
            ["cargo", "run", "--release", "-q", "-p", "fmu-build"],
            cwd=ROOT,
            capture_output=True,
            text=True,
        )
        if run.returncode != 0:
            pytest.exit(
                f"fmu-build failed ({run.returncode}):\n{run.stdout}\n{run.stderr}", returncode=2
            )
    for fmu in (PLANT_FMU, CONTROLLER_FMU, PLANT_6DOF_FMU):
        assert fmu.is_file(), f"fmu-build did not write {fmu}"
    return str(PLANT_FMU), str(CONTROLLER_FMU)


@pytest.fixture(scope="session")
def plant_fmu(built_fmus) -> str:
    """Path of target/fmu/UavPlant.fmu."""
    return built_fmus[0]


@pytest.fixture(scope="session")
def plant_6dof_fmu(built_fmus) -> str:
    """Path of target/fmu/UavPlant6Dof.fmu."""
    return str(PLANT_6DOF_FMU)


@pytest.fixture(scope="session")
def controller_fmu(built_fmus) -> str:
    """Path of target/fmu/TrackingController.fmu."""
    return built_fmus[1]


# ---- measured figures ----------------------------------------------------------------------
# Tests report what they measured (settling times, errors) through the `figures` fixture; the
# figures are printed in the terminal summary, so a run documents the FMUs' performance and a
# failing threshold shows how far off it is.

_FIGURES: list[tuple[str, str, str]] = []


@pytest.fixture
def figures(request):
    """``figures(name, value, fmt="{:.6g}")`` records one measured figure of this test."""

    def record(name: str, value, fmt: str = "{:.6g}") -> None:
        # Numbers (also numpy scalars and 0-d arrays) are formatted; anything else is text.
        text = str(value) if isinstance(value, str) else fmt.format(float(value))
        _FIGURES.append((request.node.nodeid.split("::", 1)[-1], name, text))

    return record


def pytest_terminal_summary(terminalreporter):
    if not _FIGURES:
        return
    terminalreporter.section("measured figures")
    for test, name, text in _FIGURES:
        terminalreporter.write_line(f"{test}: {name} = {text}")
