"""Helpers shared by the tests (imported as ``support``: pytest puts this folder on the path)."""

from __future__ import annotations

import math
import re
from typing import Callable

import numpy as np
import pytest

from uav_track.master import FMICallException, Slave
from uav_track.parameter_sets import paper_scenario

#: The paper's scenario (scenarios/paper.json): its gains, orbit, wind and start.
PAPER = paper_scenario()
#: The paper's steady wind, 3 m/s from the west, as the plant's start values.
PAPER_WIND = PAPER.wind()

FMI2_ERROR = 3


def settling_time(t: np.ndarray, error: np.ndarray, band: float) -> float:
    """First time from which |error| stays within band until the end (inf if never)."""
    outside = np.nonzero(np.abs(error) > band)[0]
    if len(outside) == 0:
        return float(t[0])
    last = outside[-1]
    return float(t[last + 1]) if last + 1 < len(t) else math.inf


def wrap(angle):
    """Angle(s) wrapped to (-pi, pi]."""
    return np.angle(np.exp(1j * np.asarray(angle)))


def expect_error(slave: Slave, call: Callable, *args, match: str, status: int = FMI2_ERROR) -> str:
    """Calls ``call(*args)``, asserts that it fails with FMI status ``status`` and that the FMU
    logged a new message with that status matching the regular expression ``match``; returns
    the message."""
    logged = len(slave.log)
    with pytest.raises(FMICallException) as failure:
        call(*args)
    assert failure.value.status == status, f"{failure.value} (expected status {status})"
    new = [m for m in slave.log[logged:] if m.status == status]
    assert new, f"{failure.value.function} failed without logging a message"
    text = " | ".join(m.message for m in new)
    assert re.search(match, text), f"logged {text!r}, expected to match {match!r}"
    return text


def initialized(path: str, start_values=None, steps: int = 0, step: float = 0.2, name=None) -> Slave:
    """A slave initialized at t = 0 with the given start values, advanced ``steps`` steps."""
    slave = Slave(path, name)
    slave.initialize(start_values)
    for _ in range(steps):
        slave.step(step)
    return slave


def real_outputs(slave: Slave) -> list[str]:
    return [n for n in slave.names("output") if slave.type_of(n) == "Real"]


def expect_parameter_refused(slave: Slave, name: str, value: float) -> str:
    """Sets parameter ``name`` = ``value`` on an instantiated slave and asserts that the FMU
    accepts the (finite) value at fmi2SetReal and refuses it at fmi2ExitInitializationMode with
    fmi2Error and a message naming it -- saying "outside the declared range" when the model
    description's range excludes it. Either way the instance cannot step afterwards."""
    variable = slave.variable(name)
    low = float(variable.min) if variable.min is not None else -math.inf
    high = float(variable.max) if variable.max is not None else math.inf
    pattern = re.escape(name) + r"\b"
    slave.setup_experiment(0.0)
    slave.set(name, value)
    slave.enter_initialization_mode()
    reason = r".*outside the declared range" if not (low <= value <= high) else ""
    message = expect_error(slave, slave.exit_initialization_mode,
                           match=rf"fmi2ExitInitializationMode: .*{pattern}{reason}")
    expect_error(slave, slave.do_step, 0.0, 0.2, match="illegal call sequence")
    return message


def simulated_flight(step: float, commands: list, altitudes: list, trim: dict):
    """What uav_track.identify.experiments.Plant.fly returns, for a simulated aircraft settled at
    once: ``commands`` one row per step in CHANNELS order, ``altitudes`` read after each step."""
    from uav_track.identify.experiments import CHANNELS, Flight

    t = np.arange(1, len(commands) + 1) * step
    u = np.asarray(commands)
    sent = {c: u[:, i] for i, c in enumerate(CHANNELS)}
    return Flight(t=t, command=sent, output={**sent, "altitude": np.asarray(altitudes)}, t0=0.0,
                  trim=trim, settled=dict(trim))


def assert_state_restores_bit_for_bit(slave: Slave, path: str, rest: Callable[[Slave], list]):
    """The state `slave` (of the FMU at `path`) is in, got and serialized: `rest(slave)` flies on
    identically after setting it again, and after deserializing it into a fresh instance; no
    error logged by the first instance."""
    t = slave.time
    state = slave.get_state()
    blob = slave.serialize_state(state)
    expected = rest(slave)
    slave.set_state(state, time=t)
    assert rest(slave) == expected
    slave.free_state(state)
    assert slave.errors() == []
    with Slave(path, "second") as second:
        second.instantiate()
        restored = second.deserialize_state(blob)
        second.set_state(restored, time=t)
        assert rest(second) == expected
        second.free_state(restored)
        assert second.errors() == []
