"""The identify command on a plant that is not ours: PointMassPlant (PythonFMU, other names, a
course that follows its command through a first-order lag, i.e. the course form), through a
name map. It must find the course form, its time constant and no latency."""

import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[2] / "examples"))

#: our name -> PointMassPlant's (no heading output: the command derives it from velocity - wind).
NAME_MAP = {
    "command.airspeed": "cmd_airspeed", "command.course": "cmd_course", "command.altitude": "cmd_alt",
    "altitude": "alt", "velocity.north": "vel_n", "velocity.east": "vel_e",
    "wind.north": "wind_n", "wind.east": "wind_e",
}


@pytest.fixture(scope="module")
def point_mass_plant(tmp_path_factory):
    pytest.importorskip("pythonfmu")
    from build_plants import build

    return str(build(tmp_path_factory.mktemp("identify_other_plant"))["point_mass_plant"])


def test_identifies_a_course_form_plant_through_a_name_map(point_mass_plant):
    import identify_autopilot as ident

    r = ident.identify(point_mass_plant, NAME_MAP, {"wind_east": 3.0, "tau_course": 4.0, "tau_airspeed": 2.0},
                       step=0.05, turn_rates=(0.1,), step_duration=20.0, ramp_duration=20.0)
    p = r.controller_parameters()
    print("identified:", p, {k: (f.time_constant, f.residual) for k, f in r.course_forms.items()})
    assert p["link.latency"] <= 0.05
    assert p["autopilot.headingRateForm"] is False
    assert r.course_forms["course"].residual < 0.1 * r.course_forms["heading-rate"].residual
    assert p["autopilot.courseTimeConstant"] == pytest.approx(4.0, rel=0.02)
    assert p["autopilot.airspeedTimeConstant"] == pytest.approx(2.0, rel=0.02)
    assert p["autopilot.altitudeTimeConstant"] == pytest.approx(1.0, rel=0.05)
    assert r.steps["course"].time_constant == pytest.approx(4.0, rel=0.02)
