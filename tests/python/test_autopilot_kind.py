"""UavPlant's `autopilot.kind` through fmpy on the packaged FMU: the general-aviation autopilot
(1) has the course time constant T = V/(g K) of its parameters and lags a steady turn by about
T*omega; the default (0) is unchanged; bad values are refused naming the parameter."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uav_track.master import Slave
from support import expect_parameter_refused, initialized

G = 9.80665


def turn(plant_fmu: str, start: dict, rate: float = 0.075, seconds: float = 40.0) -> float:
    """Mean course lag (rad) behind a course ramp of ``rate`` over the last 10 s, 0.2 s steps."""
    with initialized(plant_fmu, start) as s:
        lags = []
        while s.time < seconds - 1e-9:
            s.set("command.course", rate * (s.time + 0.1))  # the ramp at mid-step
            s.step(0.2)
            if s.time > seconds - 10.0:
                lags.append(math.remainder(rate * s.time - s.get("course"), 2 * math.pi))
        assert s.errors() == []
    return float(np.mean(lags))


def rise_time(plant_fmu: str, start: dict) -> float:
    """Time for a 30 deg course step to reach 63 %."""
    with initialized(plant_fmu, start) as s:
        s.set("command.course", math.radians(30.0))
        while s.time < 20.0:
            s.step(0.1)
            if s.get("course") >= (1 - math.exp(-1)) * math.radians(30.0):
                return s.time
    return math.inf


@pytest.mark.parametrize("time_constant", [5.0, 8.0])
def test_general_aviation_course_time_constant_follows_its_gain(plant_fmu, time_constant):
    k = 15.0 / (G * time_constant)
    start = {"autopilot.kind": 1, "autopilot.generalAviation.bankPerCourseError": k}
    assert rise_time(plant_fmu, start) == pytest.approx(time_constant, rel=0.05)
    # The steady-turn lag: atan(V omega / g) / K, within 1 % of T omega at 6.5 deg of bank.
    assert turn(plant_fmu, start) == pytest.approx(time_constant * 0.075, rel=0.02)


def test_the_default_autopilot_is_kind_0_and_has_no_steady_turn_lag(plant_fmu):
    with initialized(plant_fmu) as s:
        assert s.get("autopilot.kind") == 0
    assert abs(turn(plant_fmu, {})) < math.radians(0.5)
    assert rise_time(plant_fmu, {}) < 2.0


@pytest.mark.parametrize("name,value", [
    ("autopilot.kind", 2),
    ("autopilot.kind", -1),
    ("autopilot.generalAviation.maxBank", 1.2),
    ("autopilot.generalAviation.bankPerCourseError", 0.0),
    ("autopilot.generalAviation.maxClimbRate", 0.0),
])
def test_bad_autopilot_parameters_are_refused_naming_them(plant_fmu, name, value):
    with Slave(plant_fmu) as s:
        s.instantiate()
        expect_parameter_refused(s, name, value)
