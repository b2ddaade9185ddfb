"""The FMI 3.0 Co-Simulation files (target/fmu/fmi3/*.fmu): valid, the paper's closed loop through
fmpy's FMU3Slave on the trajectory of the FMI 2.0 files, a mixed pair, and the misbehaving-master
cases that FMI 3.0 shares with FMI 2.0 (call order, NaN, unknown value references, bad
parameters, a wrong instantiation token, state blobs of the other FMU, functions a unit without
events does not provide)."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave, fmi3LogMessageCallback
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from cosim import connect_by_name

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"
FMI3_DIR = FMU_DIR / "fmi3"
NAMES = ("UavPlant", "TrackingController", "UavPlant6Dof")
MEASURED = [f"{g}.{a}" for g in ("position", "velocity", "wind") for a in ("north", "east", "down")]
COMMANDS = ["command.airspeed", "command.course", "command.altitude"]
PAPER_WIND = {"environment.windEast": 3.0}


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
    """The Gauss-Seidel loop of examples/cosim.py connect_by_name, for either FMI version."""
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


# ---- misbehaving masters -------------------------------------------------------------------

def status_of(call) -> int:
    try:
        call()
    except FMICallException as e:
        return e.status
    return 0


ERROR = 3


@pytest.fixture
def controller3(fmi3_files):
    unit = Unit(fmi3_files["TrackingController"], "controller")
    yield unit
    unit.fmu.freeInstance()
    shutil.rmtree(unit.dir, ignore_errors=True)


def test_call_order_is_checked(controller3):
    c = controller3
    assert status_of(lambda: c.fmu.doStep(0.0, 0.2)) == ERROR
    assert any("fmi3DoStep: illegal call sequence" in m for m in c.log)
    assert status_of(lambda: c.fmu.exitInitializationMode()) == ERROR
    # The refused calls changed nothing: initialization still works.
    c.enter(0.0, 10.0)
    c.fmu.exitInitializationMode()
    c.step(0.0, 0.2)


def test_nan_and_unknown_references_are_refused_with_their_names(controller3):
    c = controller3
    c.enter(0.0, 10.0)
    c.fmu.exitInitializationMode()
    vr = c.vrs["position.north"]
    assert status_of(lambda: c.fmu.setFloat64([vr], [float("nan")])) == ERROR
    assert any("position.north" in m and "finite" in m for m in c.log)
    c.log.clear()
    assert status_of(lambda: c.fmu.getFloat64([99999])) == ERROR
    assert any("unknown valueReference 99999" in m for m in c.log)
    c.log.clear()
    assert status_of(lambda: c.fmu.getInt32([vr])) == ERROR
    assert any("is of type Float64, not Int32" in m for m in c.log)
    c.log.clear()
    assert status_of(lambda: c.fmu.getUInt16([vr])) == ERROR
    assert any("is of type Float64, not UInt16" in m for m in c.log)
    # Values stay readable after the errors (FMI 3.0 error state), and reset recovers.
    assert np.isfinite(c.get(["command.airspeed"])[0])
    c.fmu.reset()


def test_bad_parameter_is_named_at_exit_initialization(controller3):
    c = controller3
    c.enter(0.0, 10.0)
    c.set({"k1": -1.0})
    assert status_of(lambda: c.fmu.exitInitializationMode()) == ERROR
    assert any("k1" in m for m in c.log)


def test_wrong_instantiation_token_is_refused(fmi3_files):
    md = read_model_description(str(fmi3_files["UavPlant"]))
    d = extract(str(fmi3_files["UavPlant"]))
    try:
        fmu = FMU3Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=d,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="plant")
        messages = []
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(logMessage=lambda env, status, cat, msg: messages.append(msg.decode()))
        assert any("instantiationToken" in m and "does not match" in m for m in messages)
        # Event mode is refused too: the FMU declares hasEventMode="false".
        messages.clear()
        fmu.guid = md.instantiationToken
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(eventModeUsed=True,
                            logMessage=lambda env, status, cat, msg: messages.append(msg.decode()))
        assert any("eventModeUsed" in m for m in messages)
    finally:
        shutil.rmtree(d, ignore_errors=True)


def test_state_round_trip_and_blobs_of_the_other_fmu(fmi3_files):
    plant, controller = Unit(fmi3_files["UavPlant"], "plant"), Unit(fmi3_files["TrackingController"], "c")
    try:
        for u in (plant, controller):
            u.enter(0.0, 100.0)
            u.fmu.exitInitializationMode()
        plant.step(0.0, 0.2)
        state = plant.fmu.getFMUState()
        blob = plant.fmu.serializeFMUState(state)
        before = plant.get(MEASURED)
        plant.step(0.2, 0.2)
        restored = plant.fmu.deserializeFMUState(blob)
        plant.fmu.setFMUState(restored)
        assert plant.get(MEASURED) == before
        plant.step(0.2, 0.2)  # the clock was restored too
        # The plant's blob and state handle are refused by the controller, naming why.
        assert status_of(lambda: controller.fmu.deserializeFMUState(blob)) == ERROR
        assert any("written by FMU" in m for m in controller.log)
        assert status_of(lambda: controller.fmu.setFMUState(state)) == ERROR
        assert any("not created by this FMU" in m for m in controller.log)
        plant.fmu.freeFMUState(state)
        plant.fmu.freeFMUState(restored)
    finally:
        plant.close()
        controller.fmu.freeInstance()


def test_functions_of_event_mode_and_model_exchange_return_error_with_a_message(controller3):
    c = controller3
    c.enter(0.0, 10.0)
    c.fmu.exitInitializationMode()
    assert status_of(lambda: c.fmu.enterEventMode()) == ERROR
    assert status_of(lambda: c.fmu.enterStepMode()) == ERROR
    assert status_of(lambda: c.fmu.getOutputDerivatives([c.vrs["command.course"]], [1])) == ERROR
    assert all("not supported" in m for m in c.log[-3:]) and len(c.log) >= 3
    # Dependencies are answered from the declaration: error.tracking depends on the position.
    from ctypes import byref, c_size_t
    n = c_size_t()
    c.fmu.fmi3GetNumberOfVariableDependencies(c.fmu.component, c.vrs["error.tracking"], byref(n))
    assert n.value == 3


@pytest.mark.parametrize("seed", [1])
def test_seeded_call_sequences_never_crash_or_give_non_finite_outputs(fmi3_files, seed):
    """A small call-sequence fuzzer on the FMI 3.0 units: random functions in random states with
    random (often bad) arguments. Every call returns OK or an error status with a message; an
    output read with OK is finite; the instance stays usable after reset."""
    import random

    rng = random.Random(seed)
    calls = {"ok": 0, "error": 0}
    for name in ("UavPlant", "TrackingController"):
        u = Unit(fmi3_files[name], name)
        floats = [v for v, t in u.types.items() if t == "Float64" and v != "time"]
        outputs = [v.name for v in u.md.modelVariables if v.causality == "output" and v.type == "Float64"]
        t = 0.0
        try:
            for _ in range(300):
                action = rng.choice(["enter", "exit", "set", "get", "step", "state", "reset", "badvr",
                                     "terminate", "event"])
                values = [rng.choice([0.5, -1.0, 1e300, float("nan"), float("inf"), 15.0, 3.0])]

                def do():
                    nonlocal t
                    if action == "enter":
                        u.fmu.enterInitializationMode(startTime=0.0)
                        t = 0.0
                    elif action == "exit":
                        u.fmu.exitInitializationMode()
                    elif action == "set":
                        u.fmu.setFloat64([u.vrs[rng.choice(floats)]], values)
                    elif action == "get":
                        names = rng.sample(outputs, 3)
                        got = u.fmu.getFloat64([u.vrs[n] for n in names])
                        assert all(np.isfinite(got)), (names, got)
                    elif action == "step":
                        h = rng.choice([0.2, 0.05, -0.1, 1e9, float("nan")])
                        u.fmu.doStep(t, h)
                        t += h
                    elif action == "state":
                        s = u.fmu.getFMUState()
                        u.fmu.setFMUState(u.fmu.deserializeFMUState(u.fmu.serializeFMUState(s)))
                        u.fmu.freeFMUState(s)
                    elif action == "reset":
                        u.fmu.reset()
                        t = 0.0
                    elif action == "badvr":
                        u.fmu.getFloat64([rng.randrange(10**6, 10**7)])
                    elif action == "terminate":
                        u.fmu.terminate()
                    else:
                        u.fmu.enterEventMode()

                calls["error" if status_of(do) else "ok"] += 1
            u.fmu.reset()
            u.enter(0.0, 10.0)
            u.fmu.exitInitializationMode()
            u.step(0.0, 0.2)
        finally:
            u.fmu.freeInstance()
            shutil.rmtree(u.dir, ignore_errors=True)
    assert calls["ok"] > 50 and calls["error"] > 50, calls
