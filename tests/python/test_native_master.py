"""The native master (crate master/, ``uav-track-master --serve``, uav_track.native_master)
against the fmpy master: the same metrics and recorded signals, bit for bit (``==``), on the
point mass and the 6-DOF plant, FMI 2.0 and FMI 3.0, with a link latency and turbulence; the
same rows through ``campaign_run.fly``'s opt-in hook; clear failed rows for a name map naming a
missing variable, a bad path and an FMU whose doStep fails; a crashed server is a failed row and
the next flight starts a new one."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave

from uav_track import native_master
from uav_track.campaign import run as campaign_run
from uav_track.campaign import runner as campaign
from uav_track.campaign import spec as campaign_spec
from uav_track.campaign.run import AXES, COMMANDS, FmuBlob, measure
from uav_track.master import connect_by_name, inclined_orbit

ROOT = Path(__file__).resolve().parents[2]
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
FMU_DIR = TARGET / "fmu"
BINARY = TARGET / "release" / "uav-track-master"
SCENARIO = {"step": 0.2, "duration": 60.0, "settle": 20.0, "bound": 10.0}
PLANT = {"environment.windEast": 3.0, "environment.windNorth": -1.0, "environment.turbulence": True,
         "environment.turbulenceSeed": 7, "link.latency": 0.4}
CONTROLLER = {"link.latency": 0.4, "k1": 0.25}
METRIC_KEYS = ("run", "status", "message", "reference") + campaign_run.METRICS


@pytest.fixture(scope="module")
def master(built_fmus) -> str:
    """The release binary, built if needed (cargo is quick when it is up to date)."""
    run = subprocess.run(["cargo", "build", "--release", "-q", "-p", "uav-track-master"], cwd=ROOT,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert BINARY.is_file()
    return str(BINARY)


def _run(number: int, plant=None, controller=None, scenario=None, name_map=None) -> dict:
    return {"run": number, "scenario": dict(scenario or SCENARIO), "name_map": dict(name_map or {}),
            "plant": dict(PLANT if plant is None else plant), "controller": dict(CONTROLLER if controller is None else controller)}


def _fmpy_row(plant: str, controller: str, run: dict) -> dict:
    row = campaign_run.fly(FmuBlob.of(plant), FmuBlob.of(controller), run)
    row.pop("_process")
    return row


# ---- FMI 2.0: the campaign's fmpy master (campaign_run.fly over cosim.connect_by_name) -------


@pytest.mark.parametrize("plant_name", ["UavPlant", "UavPlant6Dof"])
def test_fmi2_rows_and_series_are_bit_identical(master, plant_name):
    plant, controller = str(FMU_DIR / f"{plant_name}.fmu"), str(FMU_DIR / "TrackingController.fmu")
    plant_start = PLANT if plant_name == "UavPlant" else {"environment.windEast": 3.0}
    runs = [_run(1, plant_start), _run(2, {**plant_start, "environment.windEast": -2.0}, {"k1": 0.3})]
    try:
        with native_master.Master(master) as server:
            for run in runs:  # the second flight reuses the server's pair (fmi2Reset), as fmpy's
                expected = _fmpy_row(plant, controller, run)
                assert expected["status"] == "ok", expected
                row, series = native_master.fly_paths(plant, controller, run, series=True, master=server)
                assert row == expected  # every metric ==, same keys
                assert list(row) == list(expected)
                reference = connect_by_name(
                    plant, controller, step=run["scenario"]["step"], duration=run["scenario"]["duration"],
                    plant_start=run["plant"], controller_start=run["controller"],
                    plant_signals=[f"position.{a}" for a in AXES], controller_signals=[*COMMANDS, "saturated"])
                assert np.array_equal(np.asarray(series["time"]), reference.time)
                for side in ("plant", "controller"):
                    got, want = series[side], getattr(reference, side)
                    assert list(got) == list(want)
                    for name in want:
                        assert np.array_equal(np.asarray(got[name], dtype=want[name].dtype), want[name]), name
    finally:
        campaign_run.forget()


def test_campaign_run_hook_flies_native_with_the_same_rows(master, plant_fmu, controller_fmu):
    blobs = FmuBlob.of(plant_fmu), FmuBlob.of(controller_fmu)
    try:
        for number, wind in enumerate((0.0, 4.0)):
            run = _run(number, {**PLANT, "environment.windEast": wind})
            fmpy = campaign_run.fly(*blobs, run)
            native = campaign_run.fly(*blobs, {**run, "master": "native", "master_binary": master})
            assert native["status"] == "ok"
            assert {k: native[k] for k in METRIC_KEYS} == {k: fmpy[k] for k in METRIC_KEYS}
            assert set(native) == set(fmpy)  # "_process" too
    finally:
        campaign_run.forget()
        native_master.forget()


# ---- FMI 3.0: the same Gauss-Seidel loop through fmpy's FMU3Slave ---------------------------


class _Unit3:
    """An FMI 3.0 instance with cosim.Slave's grouping of gets and sets by type."""

    def __init__(self, path: str, name: str):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU3Slave(guid=self.md.instantiationToken, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(logMessage=lambda *a: None)

    def _groups(self, names):
        groups = {}
        for i, n in enumerate(names):
            groups.setdefault(self.vars[n].type, []).append((i, n))
        return groups

    def set(self, values: dict) -> None:
        for kind, entries in self._groups(list(values)).items():
            vrs = [self.vars[n].valueReference for _, n in entries]
            if kind == "Float64":
                self.fmu.setFloat64(vrs, [float(values[n]) for _, n in entries])
            elif kind == "Int32":
                self.fmu.setInt32(vrs, [int(values[n]) for _, n in entries])
            else:
                self.fmu.setBoolean(vrs, [bool(values[n]) for _, n in entries])

    def get(self, names: list) -> list:
        out = [None] * len(names)
        for kind, entries in self._groups(names).items():
            vrs = [self.vars[n].valueReference for _, n in entries]
            got = {"Float64": self.fmu.getFloat64, "Int32": self.fmu.getInt32, "Boolean": self.fmu.getBoolean}[kind](vrs)
            for (i, _), v in zip(entries, got):
                out[i] = v
        return out

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def _fmpy3_row(plant_path: str, controller_path: str, run: dict) -> tuple[dict, dict]:
    """campaign_run.fly's flight and measure, for an FMI 3.0 pair (cosim.py runs FMI 2.0 only)."""
    s = run["scenario"]
    step, n = s["step"], int(round(s["duration"] / s["step"]))
    plant, controller = _Unit3(plant_path, "plant"), _Unit3(controller_path, "controller")
    try:
        measured = [v.name for v in controller.md.modelVariables
                    if v.causality == "input" and v.name.startswith(("position.", "velocity.", "wind."))
                    and v.name in plant.vars and plant.vars[v.name].causality == "output"]
        commands = [v.name for v in controller.md.modelVariables
                    if v.causality == "output" and v.name.startswith("command.") and v.name in plant.vars]
        positions = [f"position.{a}" for a in AXES]
        wanted = [*COMMANDS, "saturated"]
        plant.set(run["plant"])
        plant.fmu.enterInitializationMode(startTime=0.0, stopTime=n * step)
        plant.fmu.exitInitializationMode()
        controller.set(run["controller"])
        controller.fmu.enterInitializationMode(startTime=0.0, stopTime=n * step)
        controller.set(dict(zip(measured, plant.get(measured))))
        controller.fmu.exitInitializationMode()
        plant.set(dict(zip(commands, controller.get(commands))))
        times, p_rows, c_rows = [0.0], [plant.get(positions)], [controller.get(wanted)]
        t = 0.0
        for k in range(n):
            controller.fmu.doStep(t, step)
            plant.set(dict(zip(commands, controller.get(commands))))
            plant.fmu.doStep(t, step)
            t = t + step
            controller.set(dict(zip(measured, plant.get(measured))))
            times.append((k + 1) * step)
            p_rows.append(plant.get(positions))
            c_rows.append(controller.get(wanted))
        t = np.asarray(times)
        eta = np.asarray(p_rows, dtype=float)
        signals = {name: np.asarray([r[i] for r in c_rows], dtype=bool if name == "saturated" else float)
                   for i, name in enumerate(wanted)}
        start = {name: float(controller.vars[name].start) for name in campaign_run.ORBIT}
        start.update({k: float(v) for k, v in run["controller"].items() if k in start})
        eta_d = inclined_orbit(t, **{arg: start[name] for name, arg in campaign_run.ORBIT.items()})
        eta_d[:, 0] += float(controller.vars["trajectory.centerNorth"].start) or 0.0
        eta_d[:, 1] += float(controller.vars["trajectory.centerEast"].start) or 0.0
        row = {"run": run["run"], "status": "ok", "message": "", "reference": "eq16", **measure(t, eta, eta_d, signals, s)}
        return row, {"time": t, "plant": dict(zip(positions, eta.T)), "controller": signals}
    finally:
        plant.close()
        controller.close()


@pytest.mark.parametrize("plant_name", ["UavPlant", "UavPlant6Dof"])
def test_fmi3_rows_and_series_are_bit_identical(master, plant_name):
    plant, controller = str(FMU_DIR / "fmi3" / f"{plant_name}.fmu"), str(FMU_DIR / "fmi3" / "TrackingController.fmu")
    run = _run(3, PLANT if plant_name == "UavPlant" else {"environment.windEast": 3.0})
    expected, reference = _fmpy3_row(plant, controller, run)
    row, series = native_master.fly_paths(plant, controller, run, series=True, master=native_master.Master(master))
    assert {k: row[k] for k in expected} == expected
    assert set(row) == set(METRIC_KEYS)
    assert np.array_equal(np.asarray(series["time"]), reference["time"])
    for side in ("plant", "controller"):
        for name, want in reference[side].items():
            assert np.array_equal(np.asarray(series[side][name], dtype=want.dtype), want), name


def test_fmi3_controller_with_fmi2_plant_is_the_fmi2_flight(master, plant_fmu, controller_fmu):
    run = _run(4)
    mixed, _ = native_master.fly_paths(plant_fmu, str(FMU_DIR / "fmi3" / "TrackingController.fmu"), run)
    fmi2, _ = native_master.fly_paths(plant_fmu, controller_fmu, run)
    assert mixed == fmi2 and mixed["status"] == "ok"


# ---- failures: rows, not crashes --------------------------------------------------------------


def test_failures_are_failed_rows_with_the_fmpy_message(master, plant_fmu, controller_fmu):
    with native_master.Master(master) as server:
        def both(run, plant=plant_fmu):
            native, _ = native_master.fly_paths(plant, controller_fmu, run, master=server)
            return native, _fmpy_row(plant, controller_fmu, run)

        # A name map naming a variable the plant does not have.
        native, fmpy = both(_run(5, name_map={"position.north": "pos_n"}))
        assert native["status"] == fmpy["status"] == "failed"
        assert native["message"] == fmpy["message"] == \
            "KeyError: \"name_map maps 'position.north' to 'pos_n', which UavPlant does not have\""
        # doStep refuses: a link latency with a step that is not a multiple of 0.01 s.
        native, fmpy = both(_run(6, {"link.latency": 0.1}, {}, {**SCENARIO, "step": 0.015}))
        assert native["status"] == "failed" and native["message"].startswith("fmi2DoStep failed with status 3 (error). at t = 0.0 s: [Error] plant")
        assert native["message"] == fmpy["message"]
        # A parameter out of range: exitInitializationMode refuses.
        native, fmpy = both(_run(7, {"environment.windEast": 1e6}))
        assert native["message"] == fmpy["message"] and "outside the declared range" in native["message"]
        # An unknown start value.
        native, _ = both(_run(8, {"no.such": 1.0}))
        assert native["status"] == "failed" and "no variable" in native["message"] and "no.such" in native["message"]
        # The server flies on after failures (the failed pair was freed and made again).
        ok, _ = native_master.fly_paths(plant_fmu, controller_fmu, _run(9), master=server)
        assert ok["status"] == "ok"
        # A path that is not there.
        bad, _ = native_master.fly_paths("/nonexistent/Plant.fmu", controller_fmu, _run(10), master=server)
        assert bad["status"] == "failed" and "FileNotFoundError" in bad["message"] and "/nonexistent/Plant.fmu" in bad["message"]
        # Not an FMU.
        bad, _ = native_master.fly_paths(__file__, controller_fmu, _run(11), master=server)
        assert bad["status"] == "failed" and "not an FMU archive" in bad["message"]
        assert server.alive()


def test_a_crashed_server_is_a_failed_row_and_the_next_flight_starts_a_new_one(master, plant_fmu, controller_fmu):
    folders = campaign_run._folder(FmuBlob.of(plant_fmu)), campaign_run._folder(FmuBlob.of(controller_fmu))
    run = {**_run(12), "master_binary": master}
    try:
        first = native_master.fly(*folders, run)
        assert first["status"] == "ok"
        # The server dies during a long flight, as it would with a third-party FMU that aborts.
        # (Not SIGSEGV from outside: Rust's stack-overflow handler survives a SIGSEGV that no
        # instruction caused; a real segfault re-faults and ends the process as SIGABRT does.)
        server = native_master._master(master)
        long_run = {**run, "scenario": {**SCENARIO, "duration": 20000.0}}
        killer = threading.Timer(0.3, os.kill, (server.process.pid, signal.SIGABRT))
        killer.start()
        crashed = native_master.fly(*folders, long_run)
        killer.join()
        assert crashed["status"] == "failed"
        assert "uav-track-master was killed by signal 6 (SIGABRT) during the flight" in crashed["message"]
        assert native_master.fly(*folders, run) == first  # a new server
        assert native_master._master(master) is not server
    finally:
        native_master.forget()
        campaign_run.forget()


def test_bad_requests_are_refused_in_one_line(master):
    run = subprocess.run([master, "fly", "-"], input="{not json", capture_output=True, text=True)
    assert run.returncode == 2 and '"error"' in run.stdout and "not a flight request" in run.stdout
    run = subprocess.run([master, "--bogus"], capture_output=True, text=True)
    assert run.returncode == 2 and "usage" in run.stderr


def test_a_campaign_with_master_native_writes_the_fmpy_table_byte_for_byte(master, tmp_path, plant_fmu, controller_fmu):
    """The command with --master native on a 2-worker LocalCluster (the code shipped to the
    workers, a server per worker thread): test_campaign's 48 runs, half of them refused by the
    plant (their failure messages included), shortened to 60 s."""
    from test_campaign import CLI, SMALL, write_spec

    spec = write_spec(tmp_path, plant_fmu, controller_fmu,
                      SMALL.replace("duration = 120.0", "duration = 60.0").replace("settle = 90.0", "settle = 40.0"))
    fmpy = tmp_path / "fmpy.csv"
    campaign.run_campaign(campaign_spec.load(str(spec)), str(fmpy), workers=2, progress=False, log=lambda s: None)
    native = tmp_path / "native.csv"
    run = subprocess.run([*CLI, "run", str(spec), "--out", str(native), "--workers", "2", "--quiet",
                          "--master", "native"], capture_output=True, text=True, timeout=600,
                         env={**os.environ, "UAV_TRACK_MASTER_BIN": master})
    assert run.returncode == 0, run.stderr
    text = native.read_text()
    assert text == fmpy.read_text()
    assert text.count(",failed,") == 24 and text.count(",ok,") == 24


def test_a_third_party_pythonfmu_plant_through_the_name_map_is_bit_identical(master, tmp_path, controller_fmu):
    """A PythonFMU plant (tests/python/other_plant: other variable names, connected through the
    name map; a binary that runs Python, which the server loads for it) flies the rows of the
    fmpy master, twice on one server (fmi2Reset between)."""
    pytest.importorskip("pythonfmu")
    from other_plant.build_plants import build
    from other_plant.test_other_plant import NAME_MAP

    plant = str(build(tmp_path)["point_mass_plant"])
    try:
        with native_master.Master(master) as server:
            for number, wind in enumerate((0.0, 2.0)):
                run = _run(20 + number, {"wind_east": wind} if wind else {}, {}, name_map=NAME_MAP)
                expected = _fmpy_row(plant, controller_fmu, run)
                assert expected["status"] == "ok", expected
                row, _ = native_master.fly_paths(plant, controller_fmu, run, master=server)
                assert row == expected
    finally:
        campaign_run.forget()
