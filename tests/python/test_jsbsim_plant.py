"""JsbsimPlant.fmu (fmus/jsbsim-plant): JSBSim aircraft under their own JSBSim autopilots, through
fmpy. Short flights only (JSBSim flies about 100x faster than real time here)."""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
# The installed pythonfmu, imported before any PythonFMU FMU is instantiated here: an FMU's
# slave module imports the copy inside its resources/ (without the binaries), and an FmuBuilder
# later in the same process (tests/python/other_plant) would then pack FMUs without a library.
import pythonfmu  # noqa: F401
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from uav_track.master import FMICallException, Slave, connect_by_name
from uav_track.parameter_sets import read_parameter_set

pytest.importorskip("jsbsim")

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "fmus" / "jsbsim-plant" / "build.py"


@pytest.fixture(scope="module")
def jsbsim_fmu(tmp_path_factory) -> str:
    """JsbsimPlant.fmu built from the current source into a fresh folder."""
    out = tmp_path_factory.mktemp("jsbsim")
    run = subprocess.run([sys.executable, str(BUILD), "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    path = out / "JsbsimPlant.fmu"
    assert path.is_file()
    return str(path)


def started(fmu, values=None, logging=True) -> Slave:
    slave = Slave(fmu, "plant")
    slave.instantiate(logging_on=logging)
    slave.initialize(values or {})
    return slave


def fly(slave, seconds, command, step=0.2, t=0.0):
    """Holds `command` (name -> value) for `seconds`; returns the time reached."""
    slave.set_many(command)
    for _ in range(int(round(seconds / step))):
        slave.do_step(t, step)
        t += step
    return t


def refusal(fmu, values) -> str:
    """The log of an initialization that must fail at fmi2ExitInitializationMode."""
    slave = Slave(fmu, "plant")
    try:
        slave.instantiate(logging_on=True)
        with pytest.raises(FMICallException, match="ExitInitializationMode"):
            slave.initialize(values)
        return " ".join(m.message for m in slave.log)
    finally:
        slave.free()


def test_validates(jsbsim_fmu):
    assert validate_fmu(jsbsim_fmu) == []


def test_has_uav_plants_interface_names_units_and_causalities(jsbsim_fmu, plant_fmu):
    ours = {v.name: v for v in read_model_description(jsbsim_fmu).modelVariables}
    theirs = {v.name: v for v in read_model_description(plant_fmu).modelVariables}
    interface = [f"command.{c}" for c in ("airspeed", "course", "altitude")]
    interface += [f"{g}.{c}" for g in ("position", "velocity", "wind") for c in ("north", "east", "down")]
    interface += ["airspeed", "course", "heading", "roll", "flightPathAngle", "altitude"]
    interface += [f"environment.wind{c}" for c in ("North", "East", "Down")]
    interface += [f"initial.{c}" for c in ("north", "east", "altitude", "airspeed", "heading")]
    for name in interface:
        assert name in ours, name
        assert ours[name].causality == theirs[name].causality, name
        assert ours[name].unit == theirs[name].unit, name
    for name in ("jsbsim.aircraft", "jsbsim.autopilot"):
        assert ours[name].type == "String" and ours[name].causality == "parameter"


def test_trims_and_starts_where_told(jsbsim_fmu):
    slave = started(jsbsim_fmu, {"initial.north": 120.0, "initial.east": -340.0, "initial.altitude": 900.0,
                                 "initial.airspeed": 40.0, "initial.heading": 1.0})
    try:
        n, e, h, v, psi, climb = slave.get_many(["position.north", "position.east", "altitude", "airspeed",
                                                 "heading", "velocity.down"])
        assert (n, e, h) == pytest.approx((120.0, -340.0, 900.0), abs=0.01)
        assert v == pytest.approx(40.0, abs=0.01) and psi == pytest.approx(1.0, abs=1e-3)
        # Trimmed, and the holds engaged without a kick: 10 s later still level at the same
        # airspeed and heading (with the autopilot's filters charged during the trim by its
        # default setpoints, the aircraft dipped metres and turned degrees here).
        fly(slave, 10.0, {"command.airspeed": 40.0, "command.course": 1.0, "command.altitude": 900.0})
        h, v, psi = slave.get_many(["altitude", "airspeed", "heading"])
        assert abs(h - 900.0) < 0.5 and abs(v - 40.0) < 0.2 and abs(psi - 1.0) < math.radians(0.5)
    finally:
        slave.free()


@pytest.mark.parametrize("values, condition", [
    ({"initial.airspeed": 20.0}, "wdot: lift cannot balance weight"),
    ({"initial.airspeed": 90.0}, "udot: thrust cannot balance drag"),
    ({"jsbsim.aircraft": "c999"}, "jsbsim.aircraft = 'c999': no aircraft/c999/c999.xml"),
    ({"jsbsim.autopilot": "no_such_autopilot"}, "jsbsim.autopilot = 'no_such_autopilot': no such file"),
    ({"jsbsim.aircraft": "ball"}, "has no ap/heading_setpoint"),
    ({"autothrottle.ki": float("nan")}, "autothrottle.ki = nan must be a finite gain >= 0"),
    ({"autothrottle.altitudeIntegralGain": -0.001}, "autothrottle.altitudeIntegralGain = -0.001 must be a finite gain >= 0"),
])
def test_refuses_at_exit_initialization_naming_the_condition(jsbsim_fmu, values, condition):
    message = refusal(jsbsim_fmu, values)
    assert condition in message
    if "initial.airspeed" in values:
        assert f"initial.airspeed = {values['initial.airspeed']:g} m/s" in message


def test_wind_in_is_wind_out_and_the_air_moves_with_it(jsbsim_fmu):
    wind = {"environment.windNorth": -3.0, "environment.windEast": 4.0, "environment.windDown": 0.5}
    downwind = math.atan2(4.0, -3.0)  # the 5 m/s horizontal wind blows towards 126.9 deg
    slave = started(jsbsim_fmu, {**wind, "initial.heading": downwind})
    try:
        fly(slave, 5.0, {"command.airspeed": 45.0, "command.course": downwind, "command.altitude": 1000.0})
        w = slave.get_many(["wind.north", "wind.east", "wind.down"])
        assert w == pytest.approx([-3.0, 4.0, 0.5], abs=1e-12)
        # Ground velocity minus the wind is the air velocity: its length is the airspeed.
        vn, ve, vd, v = slave.get_many(["velocity.north", "velocity.east", "velocity.down", "airspeed"])
        assert math.sqrt((vn + 3.0) ** 2 + (ve - 4.0) ** 2 + (vd - 0.5) ** 2) == pytest.approx(v, rel=2e-3)
        # ... and the ground speed is the airspeed plus the tail wind: the wind is really there.
        assert math.hypot(vn, ve) - v == pytest.approx(5.0, abs=0.3)
    finally:
        slave.free()


def course_after(fmu, course, seconds=40.0, extra=None):
    slave = started(fmu, {"environment.windEast": 5.0, **(extra or {})})
    try:
        fly(slave, seconds, {"command.airspeed": 45.0, "command.course": course, "command.altitude": 1000.0})
        return slave.get_dict(["course", "heading", "roll", "autopilot.headingSetpoint"])
    finally:
        slave.free()


def test_course_command_is_wrapped(jsbsim_fmu):
    # -pi/2 (west) said three ways: the same flight, a turn to the left, and there.
    flights = [course_after(jsbsim_fmu, c) for c in (-math.pi / 2, 3 * math.pi / 2, -math.pi / 2 - 4 * math.pi)]
    for other in flights[1:]:
        assert other["course"] == pytest.approx(flights[0]["course"], abs=1e-9)
    assert abs(flights[0]["course"] + math.pi / 2) < math.radians(2.0)


def test_wind_correction_flies_the_course_not_the_heading(jsbsim_fmu):
    corrected = course_after(jsbsim_fmu, 0.0, 30.0)
    plain = course_after(jsbsim_fmu, 0.0, 30.0, {"autopilot.windCorrection": False})
    crab = math.asin(5.0 / 45.0)  # a 5 m/s cross wind at 45 m/s
    assert abs(corrected["course"]) < math.radians(1.0)
    assert corrected["heading"] == pytest.approx(-crab, abs=math.radians(1.0))
    # The course as heading setpoint: the heading holds it and the track drifts by the crab angle.
    assert abs(plain["heading"]) < math.radians(1.0)
    assert plain["course"] == pytest.approx(crab, abs=math.radians(1.0))


def test_autothrottle_holds_a_commanded_airspeed(jsbsim_fmu):
    slave = started(jsbsim_fmu)
    try:
        t = fly(slave, 40.0, {"command.airspeed": 50.0, "command.course": 0.0, "command.altitude": 1000.0})
        speeds = []
        for _ in range(50):
            t = fly(slave, 0.2, {}, t=t)
            speeds.append(slave.get("airspeed"))
        assert abs(np.mean(speeds) - 50.0) < 1.0
    finally:
        slave.free()


def test_another_autopilot_file_is_flown(jsbsim_fmu, tmp_path):
    # c172ap.xml with its bank clip (the heading error, deg, clipped to +-30) cut to +-10: the
    # plant must fly the file given, so a large turn banks 10 deg, not 30.
    root = Path(__import__("jsbsim").get_default_root_dir())
    text = (root / "aircraft" / "c172x" / "c172ap.xml").read_text()
    clipped = text.replace("<min>-30</min>\n      <max>30</max>", "<min>-10</min>\n      <max>10</max>")
    assert clipped != text
    (tmp_path / "gentle_ap.xml").write_text(clipped)
    banks = {}
    for name, autopilot in (("own", ""), ("gentle", str(tmp_path / "gentle_ap.xml"))):
        slave = started(jsbsim_fmu, {"jsbsim.autopilot": autopilot})
        try:
            t, roll = 0.0, []
            slave.set_many({"command.airspeed": 45.0, "command.course": 2.5, "command.altitude": 1000.0})
            for _ in range(100):
                t = fly(slave, 0.2, {}, t=t)
                roll.append(abs(slave.get("roll")))
            banks[name] = math.degrees(max(roll))
        finally:
            slave.free()
    assert banks["own"] > 25.0 and 8.0 < banks["gentle"] < 12.0, banks


def test_closed_loop_with_the_tracking_controller_converges_on_the_c172(jsbsim_fmu, controller_fmu):
    # The c172x parameter set, nothing told about the autopilot, from 1.7 km off the reference.
    parameters = read_parameter_set(str(ROOT / "scenarios" / "jsbsim_c172x.json"))
    plant = {**parameters.plant, "initial.north": -1000.0, "initial.east": -600.0}
    result = connect_by_name(jsbsim_fmu, controller_fmu, step=0.2, duration=250.0,
                             plant_start=plant, controller_start=parameters.controller,
                             plant_signals=["position.north", "position.east", "altitude"],
                             controller_signals=["error.tracking"])
    error = result.controller["error.tracking"]
    assert np.all(np.isfinite(error))
    assert error[0] > 1700.0
    last = result.time >= 200.0
    # Today's law flies a circle ~130 m outside the orbit on this aircraft (the course lag): a
    # bound that holds with margin, and that a wrong course mapping or sign breaks.
    assert error[last].max() < 250.0, error[last].max()
    radius = np.hypot(result.plant["position.north"][last], result.plant["position.east"][last])
    assert np.all(np.abs(radius - 800.0) < 250.0)
    assert np.all(np.abs(result.plant["altitude"][last] - 1000.0) < 80.0)


def test_estimate_lag_finds_the_c172s_airspeed_to_altitude_coupling_and_flies_better(
        jsbsim_fmu, controller_fmu):
    # docs/autopilot-compensation.md (C14) estimated: in a 5 m/s wind the orbit asks the
    # c172x for +-5 m/s of airspeed, and its altitude follows (its throttle against the
    # c172ap's weak hold). With estimateLag the controller finds that coupling and takes it out
    # of its altitude command; with the coupling estimate switched off it keeps it.
    parameters = read_parameter_set(str(ROOT / "scenarios" / "jsbsim_c172x.json"))
    plant = {**parameters.plant, "environment.windEast": 5.0}
    flights = {}
    for estimate in (True, False):
        controller = {**parameters.controller, "autopilot.estimateLag": True,
                      "autopilot.estimateAirspeedToAltitude": estimate}
        result = connect_by_name(jsbsim_fmu, controller_fmu, step=0.2, duration=500.0,
                                 plant_start=plant, controller_start=controller,
                                 plant_signals=["altitude"],
                                 controller_signals=["error.tracking", "reference.down",
                                                     "estimate.airspeedToAltitudeGain"])
        late = result.time >= 300.0
        vertical = np.abs(result.plant["altitude"] + result.controller["reference.down"])[late]
        flights[estimate] = (result.controller["error.tracking"][late].max(), vertical.max(),
                             result.controller["estimate.airspeedToAltitudeGain"][-1])
    (with_max, with_vertical, gain), (without_max, without_vertical, no_gain) = flights[True], flights[False]
    print(f"c172x 5 m/s, estimateLag: max {with_max:.1f} m (vertical {with_vertical:.1f} m, G_p {gain:.2f} m per m/s); "
          f"lags only: max {without_max:.1f} m (vertical {without_vertical:.1f} m)")
    assert no_gain == 0.0
    # The identify command measured 12-14 m per m/s at the orbit's rate in this wind.
    assert 4.0 < gain < 30.0, gain
    assert with_vertical < 0.5 * without_vertical
    assert with_max < 0.6 * without_max


def test_the_c310_trims_at_its_speed_and_flies_its_own_autopilot(jsbsim_fmu):
    slave = started(jsbsim_fmu, {"jsbsim.aircraft": "c310", "initial.airspeed": 60.0, "environment.windEast": 5.0})
    try:
        t = fly(slave, 10.0, {"command.airspeed": 60.0, "command.course": slave.get("course"), "command.altitude": 1000.0})
        assert abs(slave.get("altitude") - 1000.0) < 0.5 and abs(slave.get("airspeed") - 60.0) < 0.2
        fly(slave, 30.0, {"command.airspeed": 62.0, "command.course": 0.3, "command.altitude": 1020.0}, t=t)
        course, altitude, airspeed = slave.get_many(["course", "altitude", "airspeed"])
        assert abs(course - 0.3) < math.radians(2.0)
        assert abs(altitude - 1020.0) < 5.0 and abs(airspeed - 62.0) < 1.5
    finally:
        slave.free()


MAIN_JOB = ["-m", "uav_track", "fly"]
TABLE = [str(ROOT / "examples" / "real_aircraft.py")]


@pytest.mark.parametrize("command, arguments, says", [
    (MAIN_JOB, ["--aircraft", "c172x"], "--aircraft names a JSBSim aircraft: use it with --plant jsbsim"),
    (MAIN_JOB, ["--plant", "jsbsim", "--aircraft", "c999"], "no parameter set scenarios/jsbsim_c999.json"),
    (MAIN_JOB, ["--plant", "jsbsim", "--turbulence"], "no --turbulence or --latency"),
    (MAIN_JOB, ["--plant", "jsbsim", "--autopilot", "fast"], "the jsbsim plant has its own"),
    (TABLE, ["--aircraft", "c999"], "invalid choice: 'c999'"),
    (TABLE, ["--duration", "100"], "--duration 100 s ends before c172x's judging time 300 s"),
    (TABLE, ["--wind", "50"], "must be a wind speed within +-20 m/s"),
])
def test_the_commands_refuse_bad_arguments_in_one_line(command, arguments, says):
    run = subprocess.run([sys.executable, *command, *arguments], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert says in run.stderr and len(run.stderr.strip().splitlines()) == 1, run.stderr


def fly_the_c310(jsbsim_fmu, controller_fmu, tmp_path, *arguments):
    """The main job flying the JSBSim c310 with the two FMUs copied to a folder of their own,
    writing to tmp_path/out: the finished process."""
    fmus = tmp_path / "fmu"
    fmus.mkdir()
    shutil.copy(jsbsim_fmu, fmus)
    shutil.copy(controller_fmu, fmus)
    return subprocess.run([sys.executable, *MAIN_JOB, "--plant", "jsbsim", "--aircraft", "c310", *arguments,
                           "--fmu-dir", str(fmus), "--out", str(tmp_path / "out")],
                          capture_output=True, text=True, timeout=300)


def test_the_main_job_flies_the_c310(jsbsim_fmu, controller_fmu, tmp_path):
    run = fly_the_c310(jsbsim_fmu, controller_fmu, tmp_path, "--duration", "20")
    assert run.returncode == 0, run.stderr
    assert "parameters from scenarios/jsbsim_c310.json" in run.stdout
    assert "all signals finite: True" in run.stdout
    assert (tmp_path / "out" / "paper_scenario.csv").is_file()


def test_a_flight_that_cannot_trim_says_why_in_one_line(jsbsim_fmu, controller_fmu, tmp_path):
    # The c310 with the c172's parameter set starts at 45 m/s, where JSBSim does not trim it.
    run = fly_the_c310(jsbsim_fmu, controller_fmu, tmp_path, "--duration", "5",
                       "--params", str(ROOT / "scenarios" / "jsbsim_c172x.json"))
    assert run.returncode == 1
    assert "JSBSim does not trim c310 at initial.airspeed = 45 m/s" in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1, run.stderr


def test_libcosim_flies_it_with_the_controller(jsbsim_fmu, controller_fmu):
    # Another master (libcosim, both FMUs stepped in parallel). The execution is freed inside the
    # test: PythonFMU instances released at interpreter shutdown, without the GIL, abort Python.
    import gc

    from test_libcosim import Execution

    parameters = read_parameter_set(str(ROOT / "scenarios" / "jsbsim_c172x.json"))
    ex = Execution()
    try:
        ex.add(jsbsim_fmu, "plant")
        ex.add(controller_fmu, "controller")
        ex.connect_pair()
        for name, value in parameters.controller.items():
            ex.initial("controller", name, float(value))
        for name, value in parameters.plant.items():
            if not isinstance(value, str):
                ex.initial("plant", name, float(value))
        ex.run_until(60.0)
        north, east, altitude, airspeed = ex.values("plant", ["position.north", "position.east", "altitude", "airspeed"])
        commanded = ex.values("controller", ["command.airspeed"])[0]
    finally:
        del ex
        gc.collect()
    assert abs(math.hypot(north, east) - 800.0) < 300.0  # near the orbit after 60 s
    assert abs(altitude - 1000.0) < 80.0 and 35.0 < airspeed < 60.0 and 38.0 <= commanded <= 55.0
