"""UavPlant's command link (`link.latency`) through fmpy on the packaged FMU: a command step
reaches the aircraft tau later (to the 0.01 s internal step), an FMU state with a full link rolls
back and serializes bit for bit, and an out-of-range latency is refused naming it."""

from __future__ import annotations

import numpy as np
import pytest

from uav_track.master import Slave
from support import assert_state_restores_bit_for_bit, expect_error, expect_parameter_refused, initialized

H = 0.2
INTERNAL = 0.01


def course_step(plant_fmu: str, latency: float, step: float = H, seconds: float = 8.0):
    """Time and roll after a 30 deg course step commanded at t = 1 s, sampled every ``step``."""
    with initialized(plant_fmu, {"link.latency": latency}) as s:
        t, roll = [], []
        while s.time < seconds - 1e-9:
            s.set("command.course", np.radians(30.0) if s.time >= 1.0 - 1e-9 else 0.0)
            s.step(step)
            t.append(s.time)
            roll.append(s.get("roll"))
        assert s.errors() == []
    return np.array(t), np.array(roll)


def onset(t: np.ndarray, roll: np.ndarray) -> float:
    """First time the aircraft has banked (|roll| > 1e-9 rad): the command has arrived."""
    return float(t[np.nonzero(np.abs(roll) > 1e-9)[0][0]])


@pytest.mark.parametrize("latency", [0.8, 1.6, 0.37])
def test_a_command_step_reaches_the_aircraft_latency_later(plant_fmu, latency):
    # Sampled at the internal step, so the arrival is resolved to 0.01 s.
    t0, r0 = course_step(plant_fmu, 0.0, step=INTERNAL, seconds=4.0)
    t1, r1 = course_step(plant_fmu, latency, step=INTERNAL, seconds=4.0)
    assert onset(t1, r1) - onset(t0, r0) == pytest.approx(latency, abs=INTERNAL / 2 + 1e-9)
    # The delayed response is the undelayed one shifted by tau.
    shift = round(latency / INTERNAL)
    np.testing.assert_allclose(r1[shift:], r0[: len(r0) - shift], atol=1e-9)


def test_zero_latency_is_the_default(plant_fmu):
    t0, r0 = course_step(plant_fmu, 0.0)
    with initialized(plant_fmu) as s:
        assert s.get("link.latency") == 0.0
        roll = []
        while s.time < 8.0 - 1e-9:
            s.set("command.course", np.radians(30.0) if s.time >= 1.0 - 1e-9 else 0.0)
            s.step(H)
            roll.append(s.get("roll"))
    assert list(r0) == roll


def drive(s: Slave, k: int) -> None:
    s.set_many({"command.course": 0.03 * k, "command.altitude": 100.0 + 0.2 * k,
                "command.airspeed": 15.0 + np.sin(0.1 * k)})


def run(s: Slave, k0: int, n: int) -> list[list]:
    outputs = s.names("output")
    rows = []
    for k in range(k0, k0 + n):
        drive(s, k)
        s.step(H)
        rows.append(s.get_many(outputs))
    return rows


def test_a_state_with_a_full_link_restores_and_serializes_bit_for_bit(plant_fmu):
    start = {"link.latency": 1.6, "environment.windEast": 3.0}
    with initialized(plant_fmu, start, name="first") as first:
        run(first, 0, 15)  # 3 s > 1.6 s: the link holds 160 distinct samples
        assert_state_restores_bit_for_bit(first, plant_fmu, lambda s: run(s, 15, 30))


@pytest.mark.parametrize("value", [5.5, -0.2, 1e6])
def test_an_out_of_range_latency_is_refused_naming_it(plant_fmu, value):
    with Slave(plant_fmu) as s:
        s.instantiate()
        message = expect_parameter_refused(s, "link.latency", value)
        assert "declared range [0.0, 5.0] s" in message


def test_with_a_latency_the_step_must_be_a_multiple_of_the_internal_step(plant_fmu):
    with initialized(plant_fmu, {"link.latency": 1.0}) as s:
        s.step(0.2)
        t = s.time
        expect_error(s, s.step, 0.215, match=r"link\.latency.*multiple of the plant's internal step")
        assert s.time == t
