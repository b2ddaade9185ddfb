"""The FMI 3.0 Co-Simulation files (target/fmu/fmi3/*.fmu): valid, the paper's closed loop through
fmpy's FMU3Slave on the trajectory of the FMI 2.0 files, and mixed pairs. The misbehaving-importer
cases of the FMI 3.0 units are in tests/python/hostile/."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from uav_track.master import connect_by_name

from support import PAPER_WIND  # scenarios/paper.json

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"
FMI3_DIR = FMU_DIR / "fmi3"
NAMES = ("UavPlant", "TrackingController", "UavPlant6Dof")
MEASURED = [f"{g}.{a}" for g in ("position", "velocity", "wind") for a in ("north", "east", "down")]
COMMANDS = ["command.airspeed", "command.course", "command.altitude"]


@pytest.fixture(scope="module")
def fmi3_files(built_fmus) -> dict[str, Path]:
    files = {n: FMI3_DIR / f"{n}.fmu" for n in NAMES}
    for f in files.values():
        assert f.is_file(), f"fmu-build did not write {f}"
    return files


class Unit:
    """One FMU of either version behind the few calls a co-simulation master makes."""

    def __init__(self, path: Path, name: str):
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.version = self.md.fmiVersion
        self.vrs = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.log: list[str] = []
        kw = dict(unzipDirectory=self.dir, modelIdentifier=self.md.coSimulation.modelIdentifier,
                  instanceName=name)
        if self.version == "3.0":
            self.fmu = FMU3Slave(guid=self.md.instantiationToken, **kw)

            def on_log(env, status, category, message):
                self.log.append(message.decode())

            self.fmu.instantiate(logMessage=on_log)
        else:
            self.fmu = FMU2Slave(guid=self.md.guid, **kw)
            self.fmu.instantiate()

    def set(self, values: dict) -> None:
        for name, value in values.items():
            vr = [self.vrs[name]]
            kind = self.types[name]
            if kind in ("Real", "Float64"):
                (self.fmu.setFloat64 if self.version == "3.0" else self.fmu.setReal)(vr, [float(value)])
            elif kind in ("Integer", "Int32"):
                (self.fmu.setInt32 if self.version == "3.0" else self.fmu.setInteger)(vr, [int(value)])
            else:
                self.fmu.setBoolean(vr, [bool(value)])

    def get(self, names: list[str]) -> list[float]:
        vrs = [self.vrs[n] for n in names]
        return list(self.fmu.getFloat64(vrs) if self.version == "3.0" else self.fmu.getReal(vrs))

    def enter(self, start: float, stop: float) -> None:
        if self.version == "3.0":
            self.fmu.enterInitializationMode(startTime=start, stopTime=stop)
        else:
            self.fmu.setupExperiment(startTime=start, stopTime=stop)
            self.fmu.enterInitializationMode()

    def step(self, t: float, h: float) -> None:
        if self.version == "3.0":
            event, terminate, early, last = self.fmu.doStep(t, h)
            # A unit without events never asks for event handling or returns early.
            assert (event, terminate, early) == (False, False, False) and last == pytest.approx(t + h)
        else:
            self.fmu.doStep(t, h)

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def fly(plant_path: Path, controller_path: Path, step=0.2, duration=300.0):
    """The Gauss-Seidel loop of uav_track.master connect_by_name, for either FMI version."""
    plant, controller = Unit(plant_path, "plant"), Unit(controller_path, "controller")
    n = int(round(duration / step))
    try:
        plant.set(PAPER_WIND)
        plant.enter(0.0, n * step)
        plant.fmu.exitInitializationMode()
        controller.enter(0.0, n * step)
        controller.set(dict(zip(MEASURED, plant.get(MEASURED))))
        controller.fmu.exitInitializationMode()
        plant.set(dict(zip(COMMANDS, controller.get(COMMANDS))))
        rows = [plant.get(MEASURED[:3])]
        t = 0.0
        for k in range(n):
            controller.step(t, step)
            plant.set(dict(zip(COMMANDS, controller.get(COMMANDS))))
            plant.step(t, step)
            t = t + step
            controller.set(dict(zip(MEASURED, plant.get(MEASURED))))
            rows.append(plant.get(MEASURED[:3]))
        return np.asarray(rows)
    finally:
        plant.close()
        controller.close()


def test_fmi3_files_validate(fmi3_files):
    for name, path in fmi3_files.items():
        assert validate_fmu(str(path)) == [], name
        md = read_model_description(str(path))
        assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == name
        # The same variables, in FMI 3.0 type names, with the FMI 2.0 GUID as the token.
        fmi2 = read_model_description(str(FMU_DIR / f"{name}.fmu"))
        assert md.instantiationToken == fmi2.guid
        # FMI 3.0 adds the independent variable time; the rest are the FMI 2.0 variables.
        time, *rest = md.modelVariables
        assert (time.name, time.causality, time.valueReference) == ("time", "independent", len(rest))
        assert [v.name for v in rest] == [v.name for v in fmi2.modelVariables]
        assert [v.valueReference for v in rest] == [v.valueReference for v in fmi2.modelVariables]
        kinds = {("Real", "Float64"), ("Integer", "Int32"), ("Boolean", "Boolean"), ("String", "String")}
        for a, b in zip(fmi2.modelVariables, rest):
            assert (a.type, b.type) in kinds and a.unit == b.unit and a.causality == b.causality
        assert f"binaries/x86_64-linux/{name}.so" in set(__import__("zipfile").ZipFile(path).namelist())


def test_paper_loop_through_fmu3slave_is_the_fmi2_trajectory(fmi3_files, plant_fmu, controller_fmu):
    fmi3 = fly(fmi3_files["UavPlant"], fmi3_files["TrackingController"])
    fmi2 = fly(Path(plant_fmu), Path(controller_fmu))
    main = connect_by_name(plant_fmu, controller_fmu, step=0.2, duration=300.0, plant_start=PAPER_WIND)
    main_positions = np.column_stack([main.plant[f"position.{a}"] for a in ("north", "east", "down")])
    assert fmi3.shape == (1501, 3)
    assert np.abs(fmi3 - fmi2).max() <= 1e-9
    assert np.abs(fmi3 - main_positions).max() <= 1e-9


def test_6dof_plant_in_fmi3_flies_its_fmi2_trajectory(fmi3_files, controller_fmu):
    fmi2_6dof = FMU_DIR / "UavPlant6Dof.fmu"
    a = fly(fmi3_files["UavPlant6Dof"], fmi3_files["TrackingController"], duration=60.0)
    b = fly(fmi2_6dof, Path(controller_fmu), duration=60.0)
    assert np.all(np.isfinite(a)) and np.abs(a - b).max() <= 1e-9


def test_mixed_pair_fmi3_controller_fmi2_plant_flies(fmi3_files, plant_fmu, controller_fmu):
    mixed = fly(Path(plant_fmu), fmi3_files["TrackingController"])
    fmi2 = fly(Path(plant_fmu), Path(controller_fmu))
    assert np.abs(mixed - fmi2).max() <= 1e-9
    mixed_other = fly(fmi3_files["UavPlant"], Path(controller_fmu))
    assert np.abs(mixed_other - fmi2).max() <= 1e-9

# The misbehaving-importer cases (call order, NaN, unknown value references and wrong types,
# bad parameters, wrong instantiation token, state blobs of the other FMU and version, functions a
# unit without events does not provide) and the seeded call-sequence fuzzer run against the
# FMI 3.0 units in tests/python/hostile/ (cases.py, cases_fmi3.py, fuzz_fmi3.py), each in its
# own process.
