"""The identify command's altitude outer loop (uav_track.identify.altitude_loop, (C12)): the gain
bound of a first-order-plus-dead-time altitude hold, and the drift experiment and closed-loop
check on small simulated altitude holds whose answers are known: one that holds its altitude in a
turn (no loop), one that wanders (a damped loop chosen, and the wander divided by about 1 + k when
the loop is closed), and one whose dead time leaves no damped loop (none used)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uav_track.identify.altitude_loop import (DRIFT_FLOOR, GAIN_MARGIN, MIN_GAIN, gain_bound,
                                              identify_loop)
from uav_track.identify.experiments import CHANNELS, Flight, IdentificationError
from uav_track.identify.fits import FirstOrderFit


@pytest.mark.parametrize("t, delay", [(1.0, 1.6), (5.0, 0.3), (0.5, 0.05), (20.0, 1.0)])
def test_the_gain_bound_is_where_the_loop_meets_minus_one(t, delay):
    """At k_max the loop k K e^{-j w theta}/(1 + j w T) is -1 at some w: magnitude 1, phase -pi."""
    fit = FirstOrderFit(gain=1.2, time_constant=t, delay=delay, residual=0.0)
    k = gain_bound(fit, 0.0)
    w = np.linspace(1e-4, 20.0 / delay, 400_001)
    loop = k * fit.gain * np.exp(-1j * w * delay) / (1.0 + 1j * w * t)
    nearest = np.min(np.abs(loop + 1.0))
    assert nearest < 1e-3
    # Below k_max the loop stays off -1 (Nyquist: gain margin > 1) ...
    assert np.min(np.abs(0.9 * loop + 1.0)) > 0.05
    # ... and more dead time lowers the bound.
    assert gain_bound(fit, 0.1) < k


def test_without_dead_time_every_gain_is_stable():
    assert gain_bound(FirstOrderFit(1.0, 3.0, 0.0, 0.0), 0.0) == math.inf


class SimulatedHold:
    """A first-order altitude hold with dead time, h' = (h_c(t - theta) - h)/T, that wanders by
    ``drift`` sin(2 pi t/period) while it turns (the course command moves: as the c172ap sinks
    and climbs in a bank), in a fake plant flown like uav_track.identify.experiments.Plant (trim
    1000 m, settled at once)."""

    def __init__(self, t=5.0, theta=0.3, drift=0.0, period=450.0, step=0.02):
        self.t, self.theta, self.drift, self.period, self.step = t, theta, drift, period, step
        self.labels = []

    def wander(self, s):
        return self.drift * math.sin(2.0 * math.pi * s / self.period)

    def fly(self, label, command, duration, until_settled=None):
        self.labels.append(label)
        n = int(round(duration / self.step))
        lag = max(1, int(round(self.theta / self.step)))
        trim = {"airspeed": 20.0, "course": 0.0, "altitude": 1000.0}
        h, sent, rows_u, rows_h = 1000.0, [1000.0] * lag, [], []
        y = dict(trim)
        for k in range(n):
            u = command(k * self.step, trim, y)
            sent.append(u["altitude"])
            hc = sent[-1 - lag]
            s = (k + 1) * self.step
            h += self.step * (hc - h) / self.t
            if abs(h - 1000.0) > 1000.0:  # as Plant refuses a diverged flight
                raise IdentificationError(f"{label}: the plant diverged")
            turning = u["course"] != trim["course"]
            y = {**u, "altitude": h + (self.wander(s) if turning else 0.0)}
            rows_u.append([u[c] for c in CHANNELS])
            rows_h.append(y["altitude"])
        t = np.arange(1, n + 1) * self.step
        u = np.asarray(rows_u)
        out = {c: u[:, i] for i, c in enumerate(CHANNELS)}
        out["altitude"] = np.asarray(rows_h)
        return Flight(t=t, command={c: u[:, i] for i, c in enumerate(CHANNELS)}, output=out, t0=0.0,
                      trim=trim, settled=dict(trim))


def fit_of(hold):
    return FirstOrderFit(gain=1.0, time_constant=hold.t, delay=hold.theta, residual=0.0)


def test_an_altitude_hold_that_holds_in_the_turn_gets_no_loop():
    hold = SimulatedHold(drift=0.5)
    loop = identify_loop(hold, fit_of(hold), 4.0, 0.056, 10.0, lambda _m: None, duration=600.0)
    assert loop.drift <= DRIFT_FLOOR and loop.gain == 0.0
    assert loop.checks == [] and len(hold.labels) == 1  # the check is not flown
    assert "no outer loop" in loop.why


def test_a_wandering_altitude_hold_gets_a_damped_loop_that_divides_its_wander():
    hold = SimulatedHold(t=5.0, theta=0.3, drift=15.0)
    loop = identify_loop(hold, fit_of(hold), 4.0, 0.056, 10.0, lambda _m: None, duration=600.0)
    assert loop.drift == pytest.approx(15.0, rel=0.05)
    # The first gain tried is the bound's share (or what brings the wander to the floor) ...
    assert loop.gain == pytest.approx(min(loop.gain_bound / GAIN_MARGIN, 15.0 / DRIFT_FLOOR - 1.0), rel=0.05)
    assert loop.gain >= MIN_GAIN
    # ... and this hold flies it damped: the open step, then one closed step that passes.
    open_loop, closed_loop = loop.checks
    assert open_loop.gain == 0.0 and closed_loop.gain == loop.gain and closed_loop.passes(open_loop)
    # Closed around the hold, the loop divides the slow wander by about 1 + k.
    closed = hold.fly("closed", _outer_loop(loop.gain), 900.0)
    later = closed.t > 450.0
    residual = np.max(np.abs(closed.output["altitude"][later] - 1000.0))
    assert residual <= 15.0 / (1.0 + loop.gain) * 1.3


def _outer_loop(k):
    """The turn of the drift experiment with h_c = h_r + k (h_r - h) closed around it."""
    return lambda s, trim, y: {**trim, "course": 0.056 * s,
                               "altitude": trim["altitude"] + k * (trim["altitude"] - y["altitude"])}


def test_an_altitude_hold_whose_dead_time_leaves_no_damped_loop_gets_none():
    """The fit says a short dead time, the hold has a long one: every gain tried rings, the
    check halves it down to the floor and then writes no loop."""
    hold = SimulatedHold(t=1.0, theta=2.5, drift=15.0)
    told = FirstOrderFit(gain=1.0, time_constant=1.0, delay=0.05, residual=0.0)
    loop = identify_loop(hold, told, 4.0, 0.056, 10.0, lambda _m: None, duration=600.0)
    assert loop.gain == 0.0 and len(loop.checks) >= 3  # the open step and at least two gains
    assert not any(c.passes(loop.checks[0]) for c in loop.checks[1:])
    assert loop.checks[-1].gain >= MIN_GAIN and loop.checks[-1].gain < 2.0 * MIN_GAIN
    assert "not used" in loop.why


def test_a_step_whose_margin_is_too_small_gets_no_loop_and_no_check():
    """The c172x's altitude step under c172ap (K 1.29, T 2.39 s, dead time 5.72 s) bounds k below
    1.2; within a gain margin of 3 there is no loop worth closing, and none is flown."""
    hold = SimulatedHold(drift=15.0)
    c172x = FirstOrderFit(gain=1.288, time_constant=2.388, delay=5.72, residual=0.0)
    assert gain_bound(c172x, 0.1) < 1.2
    loop = identify_loop(hold, c172x, 4.0, 0.056, 10.0, lambda _m: None, duration=600.0)
    assert loop.gain == 0.0 and loop.checks == [] and len(hold.labels) == 1
    assert "gain margin" in loop.why
