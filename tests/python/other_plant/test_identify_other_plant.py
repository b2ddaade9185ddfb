"""The identify command on a plant that is not ours: PointMassPlant (PythonFMU, other names, a
course that follows its command through a first-order lag, i.e. the course form), through a
name map. It must find the course form, its time constant and no latency.

The plant is built and identified in processes of their own: building the PythonFMU plant a
second time in the pytest process (test_other_plant.py builds it too) made a later garbage
collection crash (SIGSEGV, in test_campaign's or test_closed_loop's setup)."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent

#: our name -> PointMassPlant's (no heading output: the command derives it from velocity - wind).
NAME_MAP = {
    "command.airspeed": "cmd_airspeed", "command.course": "cmd_course", "command.altitude": "cmd_alt",
    "altitude": "alt", "velocity.north": "vel_n", "velocity.east": "vel_e",
    "wind.north": "wind_n", "wind.east": "wind_e",
}


@pytest.fixture(scope="module")
def point_mass_plant(tmp_path_factory):
    pytest.importorskip("pythonfmu")
    out = tmp_path_factory.mktemp("identify_other_plant")
    built = subprocess.run([sys.executable, str(HERE / "build_plants.py"), str(out)],
                           capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stderr
    return str(out / "PointMassPlant.fmu")


def test_identifies_a_course_form_plant_through_a_name_map(point_mass_plant, tmp_path, controller_fmu):
    out = tmp_path / "identified.json"
    args = [sys.executable, "-m", "uav_track", "identify", "--fmu", point_mass_plant,
            "--plant", "wind_east=3", "--plant", "tau_course=4", "--plant", "tau_airspeed=2",
            "--step", "0.05", "--turn-rates", "0.1", "--step-duration", "20", "--ramp-duration", "20",
            "--out", str(out), "--plot", str(tmp_path / "identified.png")]
    for ours, theirs in NAME_MAP.items():
        args += ["--map", f"{ours}={theirs}"]
    done = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    print(done.stdout)
    p = json.loads(out.read_text())["controller"]
    assert p["link.latency"] <= 0.05
    assert p["autopilot.headingRateForm"] is False
    assert p["autopilot.courseTimeConstant"] == pytest.approx(4.0, rel=0.02)
    assert p["autopilot.airspeedTimeConstant"] == pytest.approx(2.0, rel=0.02)
    assert p["autopilot.altitudeTimeConstant"] == pytest.approx(1.0, rel=0.05)
    # The course form fits the turns far better than the heading-rate form.
    residual = {line.split()[0]: float(line.split("residual")[1].split()[0])
                for line in done.stdout.splitlines() if line.startswith("  ") and " form " in line and "residual" in line}
    course, heading = residual["course"], residual["heading-rate"]
    assert course < 0.1 * heading, done.stdout
    # Its 4 m/s climb limit, at 80 %, tightens the design model's 15 deg flight path; the set is
    # accepted by the controller.
    assert p["envelope.maxFlightPathAngle"] == pytest.approx(math.asin(0.8 * 4.0 / 15.0), abs=0.005)
    from uav_track.master import Slave

    with Slave(controller_fmu) as c:
        c.initialize(p)
        assert c.errors() == []
