"""Every trajectory kind flown through the packaged FMUs (issue 9, section 5): UavPlant at 5 Hz
in 3 m/s of wind from the west; after the approach (170 s) the aircraft stays within 3 m of
the true curve, computed here from each curve's own formula (uav_track.trajectory_curves),
never from the controller's outputs. Plus waypoint files and infeasible trajectories refused at
fmi2ExitInitializationMode with messages naming what is wrong, and the `input` kind fed by
TrajectoryGenerator.fmu in one master with the controller and the plant.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from uav_track import trajectory_curves as curves
from uav_track.master import CoSimulationError, Slave, connect_by_name, fly_generated

from support import PAPER_WIND as WIND  # scenarios/paper.json

CONVERGED = 170.0
DURATION = 300.0
STEP = 0.2
BOUND = 3.0


def flown_error(result, truth):
    p = result.plant
    eta = np.column_stack([p["position.north"], p["position.east"], p["position.down"]])
    d = np.linalg.norm(eta - truth(result.time), axis=1)
    return d[result.time >= CONVERGED].max()


def fly(plant_fmu, controller_fmu, controller_start, duration=DURATION):
    return connect_by_name(plant_fmu, controller_fmu, step=STEP, duration=duration,
                           plant_start=WIND, controller_start=controller_start)


KINDS = {
    "inclinedOrbit": ({}, curves.inclined_orbit),
    "inclinedOrbit-clockwise": ({"trajectory.clockwise": True}, lambda t: curves.orbit(t, clockwise=True)),
    "line": ({"trajectory.kind": "line", "trajectory.course": 0.3, "trajectory.climbRate": 0.5},
             lambda t: curves.line(t, course=0.3, climb_rate=0.5)),
    "racetrack": ({"trajectory.kind": "racetrack"}, curves.racetrack),
    "racetrack-clockwise": ({"trajectory.kind": "racetrack", "trajectory.clockwise": True, "trajectory.course": 1.0},
                            lambda t: curves.racetrack(t, clockwise=True, course=1.0)),
    "figureEight": ({"trajectory.kind": "figureEight"}, curves.figure_eight),
}


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_converges_and_stays_within_3_m(plant_fmu, controller_fmu, figures, kind):
    start, truth = KINDS[kind]
    result = fly(plant_fmu, controller_fmu, start)
    error = flown_error(result, truth)
    figures(f"{kind}: max |eta - eta_d| 170-300 s (m)", error)
    assert error <= BOUND
    assert result.controller["trajectory.feasibilityMargin"][0] > 0


def test_the_paper_orbit_still_gives_its_1_01_m(plant_fmu, controller_fmu):
    error = flown_error(fly(plant_fmu, controller_fmu, {}), curves.inclined_orbit)
    assert error == pytest.approx(1.0102, abs=0.005)


@pytest.mark.parametrize("loop", [False, True], ids=["open", "loop"])
def test_a_waypoint_file_sampled_every_second_is_flown_within_3_m(plant_fmu, controller_fmu, figures, tmp_path, loop):
    if loop:
        # One closed figure-eight (230 s) sampled every 1 s, repeated.
        times = np.arange(0.0, 230.0 + 0.5, 1.0)
        truth = curves.figure_eight
    else:
        times = np.arange(0.0, DURATION + 0.5, 1.0)
        truth = curves.weave
    path = tmp_path / "waypoints file.csv"
    curves.write_csv(path, times, truth(times))
    start = {"trajectory.kind": "file", "trajectory.loop": loop,
             "trajectory.file": path.as_uri() if loop else str(path)}
    result = fly(plant_fmu, controller_fmu, start)
    error = flown_error(result, truth)
    figures(f"file ({'loop' if loop else 'open'}): max |eta - eta_d| 170-300 s (m)", error)
    assert error <= BOUND


def refusal(controller_fmu, start, stop=DURATION) -> str:
    """The error fmi2ExitInitializationMode logs for these start values."""
    with Slave(controller_fmu) as s:
        s.instantiate()
        s.setup_experiment(0.0, stop)
        s.set_many(start)
        s.enter_initialization_mode()
        with pytest.raises(FMICallException):
            s.exit_initialization_mode()
        errors = s.errors()
    assert errors, "refused without a message"
    return errors[-1]


GOOD = "time,north,east,altitude\n0,0,0,100\n1,15,0,100\n2,30,0,100\n"
BAD_FILES = {
    "wrong header": ("t,n,e,h\n0,0,0,100\n1,15,0,100\n", r"line 1: the header is \"t,n,e,h\", expected \"time,north,east,altitude\""),
    "too few rows": ("time,north,east,altitude\n0,0,0,100\n", r": 1 data row; at least 2 are needed"),
    "time not increasing": (GOOD + "2,45,0,100\n", r"line 5: time 2 s is not after 2 s \(line 4\): times must increase strictly"),
    "NaN": ("time,north,east,altitude\n0,0,0,100\n1,NaN,0,100\n", r"line 3: north = NaN is not finite"),
    "Inf": ("time,north,east,altitude\n0,0,0,100\n1,0,-inf,100\n", r"line 3: east = -inf is not finite"),
    "not a number": ("time,north,east,altitude\n0,0,0,100\n1,0,0,high\n", r"line 3: altitude = \"high\" is not a number"),
    "missing column": ("time,north,east,altitude\n0,0,0,100\n1,0,0\n", r"line 3: 3 values, expected 4"),
    "empty": ("", r": is empty"),
}


@pytest.mark.parametrize("case", BAD_FILES)
def test_every_bad_file_is_refused_naming_the_file_the_line_and_the_problem(controller_fmu, tmp_path, case):
    text, message = BAD_FILES[case]
    path = tmp_path / f"{case}.csv"
    path.write_text(text)
    error = refusal(controller_fmu, {"trajectory.kind": "file", "trajectory.file": str(path)})
    assert f"trajectory.file {path}" in error
    assert __import__("re").search(message, error), error


def test_missing_and_unreadable_files_are_refused(controller_fmu, tmp_path):
    error = refusal(controller_fmu, {"trajectory.kind": "file", "trajectory.file": "no/such/waypoints.csv"})
    assert 'trajectory.file "no/such/waypoints.csv" not found: looked for' in error
    assert "resources/no/such/waypoints.csv" in error, "the FMU's resources folder is looked in first"
    latin1 = tmp_path / "latin1.csv"
    latin1.write_bytes(b"time,north,east,altitude\n0,0,0,100\n1,15,0,\xe9\n")
    error = refusal(controller_fmu, {"trajectory.kind": "file", "trajectory.file": str(latin1)})
    assert f"trajectory.file {latin1}: unreadable: not UTF-8" in error
    error = refusal(controller_fmu, {"trajectory.kind": "file", "trajectory.file": str(tmp_path)})
    assert "is a directory" in error
    error = refusal(controller_fmu, {"trajectory.kind": "file", "trajectory.file": ""})
    assert "trajectory.file is empty" in error
    error = refusal(controller_fmu, {"trajectory.kind": "spiral"})
    assert 'trajectory.kind = "spiral" is not a trajectory kind; the kinds are inclinedOrbit, line, racetrack, figureEight, file, input' in error


INFEASIBLE = {
    "too fast": ({"trajectory.kind": "line", "trajectory.groundSpeed": 24.0, "trajectory.course": -math.pi / 2},
                 r"trajectory needs 27\.00 m/s airspeed at t = 0\.0 s; envelope\.maxAirspeed = 25 \(2\.00 m/s over\)"),
    "too slow": ({"trajectory.kind": "line", "trajectory.groundSpeed": 8.0},
                 r"trajectory needs 8\.54 m/s airspeed at t = 0\.0 s; envelope\.minAirspeed = 10 \(1\.46 m/s under\)"),
    "too steep": ({"trajectory.kind": "line", "trajectory.climbRate": 5.0},
                  r"trajectory needs a flight-path angle of 18\.1 deg at t = 0\.0 s; envelope\.maxFlightPathAngle = 15\.0 deg \(3\.1 deg over\)"),
    "too tight": ({"trajectory.radius": 20.0},
                  r"trajectory needs a \d+\.\d deg bank at t = [\d.]+ s; envelope\.maxRoll = 45\.0 deg \(\d+\.\d deg over\)"),
    "racetrack too fast for its turns": ({"trajectory.kind": "racetrack", "trajectory.width": 60.0, "trajectory.groundSpeed": 20.0},
                                         r"trajectory needs a \d+\.\d deg bank"),
    "file too fast": (None, r"trajectory needs \d+\.\d\d m/s airspeed at t = [\d.]+ s; envelope\.maxAirspeed = 25"),
}


@pytest.mark.parametrize("case", INFEASIBLE)
def test_infeasible_trajectories_are_refused_naming_when_which_limit_and_by_how_much(controller_fmu, tmp_path, case):
    start, message = INFEASIBLE[case]
    if start is None:
        times = np.arange(0.0, 61.0)
        path = tmp_path / "fast.csv"
        curves.write_csv(path, times, curves.line(times, ground_speed=30.0))
        start = {"trajectory.kind": "file", "trajectory.file": str(path)}
    start = {**start, "wind.east": 3.0}
    error = refusal(controller_fmu, start)
    assert __import__("re").search(message, error), error
    assert "set trajectory.allowInfeasible = true to fly it anyway" in error
    # Allowed: a warning, and the margin output says how far outside.
    with Slave(controller_fmu) as s:
        s.instantiate(logging_on=True)
        s.setup_experiment(0.0, DURATION)
        s.set_many({**start, "trajectory.allowInfeasible": True})
        s.enter_initialization_mode()
        s.exit_initialization_mode()
        assert any("flying it because trajectory.allowInfeasible = true" in m for m in s.messages()), s.messages()
        assert s.get("trajectory.feasibilityMargin") < 0


def test_the_input_kind_flies_a_generator_fmu_in_one_master(plant_fmu, controller_fmu, figures):
    """TrajectoryGenerator.fmu emits a figure-eight on outputs named like the controller's
    trajectory.* inputs; the three FMUs are stepped by one master loop at 5 Hz."""
    generator_fmu = str(Path(controller_fmu).with_name("TrajectoryGenerator.fmu"))
    times, eta = fly_generated(plant_fmu, controller_fmu, generator_fmu, STEP, DURATION, WIND)
    truth = curves.figure_eight(times, amplitude=0.0)
    d = np.linalg.norm(eta - truth, axis=1)[times >= CONVERGED].max()
    figures("input (TrajectoryGenerator figure-eight): max |eta - eta_d| 170-300 s (m)", d)
    assert d <= BOUND


SAMPLE = Path(__file__).resolve().parents[2] / "fmus" / "tracking-controller" / "resources" / "survey-racetrack.csv"


def test_the_sample_waypoint_file_is_the_racetrack_sampled(figures):
    # The file fmu-build packs into resources/ is one lap of the racetrack curve, to the mm.
    rows = np.loadtxt(SAMPLE, delimiter=",", skiprows=1)
    assert open(SAMPLE).readline().strip() == "time,north,east,altitude"
    t, eta = rows[:, 0], np.column_stack([rows[:, 1], rows[:, 2], -rows[:, 3]])
    assert len(t) > 300 and np.all(np.diff(t) > 0.9) and np.all(np.diff(t) < 1.1)
    gap = np.abs(eta - curves.racetrack(t)).max()
    figures("sample file vs racetrack curve: max |difference| (m)", gap)
    assert gap <= 0.01  # ms and mm in the file: 0.5 ms at 15 m/s is 7.5 mm
    assert np.array_equal(eta[-1], eta[0]), "the lap closes, as trajectory.loop requires"


@pytest.mark.parametrize("fmi", ["fmi2", "fmi3"])
def test_the_packaged_sample_waypoint_file_is_found_by_a_relative_name(controller_fmu, fmi, tmp_path, monkeypatch):
    import zipfile

    fmu = Path(controller_fmu) if fmi == "fmi2" else Path(controller_fmu).parent / "fmi3" / "TrackingController.fmu"
    with zipfile.ZipFile(fmu) as z:
        assert z.read("resources/survey-racetrack.csv") == SAMPLE.read_bytes()
    # Nothing of that name in the working directory: only the FMU's resources/ can give it.
    monkeypatch.chdir(tmp_path)
    assert not (tmp_path / "survey-racetrack.csv").exists()
    from fmpy import simulate_fmu

    r = simulate_fmu(str(fmu), stop_time=2.0, output_interval=0.2, output=["reference.north", "reference.east"],
                     start_values={"trajectory.kind": "file", "trajectory.file": "survey-racetrack.csv",
                                   "trajectory.loop": True, "position.north": 0.0, "position.east": 300.0,
                                   "velocity.north": 15.0})
    expected = curves.racetrack(r["time"])
    assert np.abs(r["reference.north"] - expected[:, 0]).max() <= 0.05
    assert np.abs(r["reference.east"] - expected[:, 1]).max() <= 0.05


def test_the_packaged_sample_racetrack_is_flown_looped_within_3_m(plant_fmu, controller_fmu, figures, tmp_path,
                                                                 monkeypatch):
    monkeypatch.chdir(tmp_path)
    start = {"trajectory.kind": "file", "trajectory.file": "survey-racetrack.csv", "trajectory.loop": True}
    # Past the end of the first lap (323 s), into the second: the looped spline across its join.
    result = fly(plant_fmu, controller_fmu, start, duration=420.0)
    error = flown_error(result, curves.racetrack)
    figures("packaged survey-racetrack.csv, looped: max |eta - eta_d| 170-420 s (m)", error)
    assert error <= BOUND
