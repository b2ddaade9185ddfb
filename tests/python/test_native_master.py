"""The native master (crate master/, ``uav-track-master --serve``, uav_track.native_master)
against the fmpy master: the same metrics and recorded signals, bit for bit (``==``), on the
point mass and the 6-DOF plant, FMI 2.0 and FMI 3.0, with a link latency and turbulence; the
same rows through ``campaign_run.fly``'s opt-in hook; clear failed rows for a name map naming a
missing variable, a bad path and an FMU whose doStep fails; a crashed server is a failed row and
the next flight starts a new one."""

from __future__ import annotations

import os
import signal
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

from uav_track import native_master
from uav_track.campaign import run as campaign_run
from uav_track.campaign import runner as campaign
from uav_track.campaign import spec as campaign_spec
from uav_track.campaign.run import AXES, COMMANDS, FmuBlob
from uav_track.master import connect_by_name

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


# ---- FMI 2.0 and 3.0: the campaign's fmpy master (campaign_run.fly over connect_by_name) ----


@pytest.mark.parametrize("folder", [".", "fmi3"], ids=["fmi2", "fmi3"])
@pytest.mark.parametrize("plant_name", ["UavPlant", "UavPlant6Dof"])
def test_rows_and_series_are_bit_identical(master, plant_name, folder):
    plant, controller = str(FMU_DIR / folder / f"{plant_name}.fmu"), str(FMU_DIR / folder / "TrackingController.fmu")
    plant_start = PLANT if plant_name == "UavPlant" else {"environment.windEast": 3.0}
    runs = [_run(1, plant_start), _run(2, {**plant_start, "environment.windEast": -2.0}, {"k1": 0.3})]
    try:
        with native_master.Master(master) as server:
            for run in runs:  # the second flight reuses the server's pair (fmi2Reset/fmi3Reset), as fmpy's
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
