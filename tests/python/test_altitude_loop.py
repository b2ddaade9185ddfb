"""The identify command's altitude outer loop (uav_track.identify.altitude_loop, (C13)): the
(C12) gain bound of a first-order-plus-dead-time altitude hold, and the drift experiment and
closed-loop checks on small simulated altitude holds whose answers are known: one that holds its
altitude in a turn (no loop), one that wanders slowly (an integral loop chosen that divides the
wander by about |1 + k_I/(jw)|), and one that does not answer its command (none used)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uav_track.identify.altitude_loop import (CONFIRM_SHARE, DRIFT_FLOOR, GAIN_NAME, INTEGRAL_GAINS, KEEP_SHARE,
                                              MAX_CORRECTION, closed_loop_command, confirm, gain_bound,
                                              identify_loop)
from uav_track.identify.experiments import CHANNELS, IdentificationError
from uav_track.identify.fits import FirstOrderFit
from support import simulated_flight


@pytest.mark.parametrize("t, delay", [(1.0, 1.6), (5.0, 0.3), (0.5, 0.05), (20.0, 1.0)])
def test_the_gain_bound_is_where_the_loop_meets_minus_one(t, delay):
    """At k_max the loop k K e^{-j w theta}/(1 + j w T) is -1 at some w: magnitude 1, phase -pi."""
    fit = FirstOrderFit(gain=1.2, time_constant=t, delay=delay, residual=0.0)
    k = gain_bound(fit, 0.0)
    w = np.linspace(1e-4, 20.0 / delay, 400_001)
    loop = k * fit.gain * np.exp(-1j * w * delay) / (1.0 + 1j * w * t)
    assert np.min(np.abs(loop + 1.0)) < 1e-3
    # Below k_max the loop stays off -1 (Nyquist: gain margin > 1) ...
    assert np.min(np.abs(0.9 * loop + 1.0)) > 0.05
    # ... and more dead time lowers the bound.
    assert gain_bound(fit, 0.1) < k


def test_without_dead_time_every_gain_is_stable():
    assert gain_bound(FirstOrderFit(1.0, 3.0, 0.0, 0.0), 0.0) == math.inf


class SimulatedHold:
    """A first-order altitude hold with dead time that holds h_c + b, h' = (h_c(t - theta) + b -
    h)/T, with b = ``drift`` sin(2 pi t/period) while it turns (the course command moves: as the
    c172ap's weak integrator wanders in a bank), in a fake plant flown like
    uav_track.identify.experiments.Plant (trim 1000 m, settled at once)."""

    def __init__(self, t=5.0, theta=0.3, drift=0.0, period=450.0, step=0.02, measured_wander=False):
        """``measured_wander``: b is added to the altitude after the hold instead (a hold that
        cannot correct it however it is commanded)."""
        self.t, self.theta, self.drift, self.period, self.step = t, theta, drift, period, step
        self.measured_wander = measured_wander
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
            b = self.wander(s) if u["course"] != trim["course"] else 0.0
            h += self.step * (hc + (0.0 if self.measured_wander else b) - h) / self.t
            if abs(h - 1000.0) > 1000.0:  # as Plant refuses a diverged flight
                raise IdentificationError(f"{label}: the plant diverged")
            y = {**u, "altitude": h + (b if self.measured_wander else 0.0)}
            rows_u.append([u[c] for c in CHANNELS])
            rows_h.append(y["altitude"])
        return simulated_flight(self.step, rows_u, rows_h, trim)


def fit_of(hold):
    return FirstOrderFit(gain=1.0, time_constant=hold.t, delay=hold.theta, residual=0.0)


def quiet(_message):
    pass


def test_an_altitude_hold_that_holds_in_the_turn_gets_no_loop():
    hold = SimulatedHold(drift=0.5)
    loop = identify_loop(hold, fit_of(hold), 4.0, 0.056, 0.1, quiet, duration=600.0)
    assert loop.drift <= DRIFT_FLOOR and loop.candidate == 0.0
    assert loop.checks == [] and len(hold.labels) == 1  # nothing but the turn is flown
    assert "no outer loop" in loop.why


def test_a_wandering_altitude_hold_gets_as_candidate_the_largest_integral_gain_that_passes():
    hold = SimulatedHold(t=5.0, theta=0.3, drift=15.0)
    loop = identify_loop(hold, fit_of(hold), 4.0, 0.056, 0.1, quiet, duration=600.0)
    assert loop.drift == pytest.approx(15.0, rel=0.05)
    assert loop.candidate == INTEGRAL_GAINS[0] and loop.integral_gain == 0.0  # not yet flown with the controller
    open_loop, closed_loop = loop.checks
    assert closed_loop.integral_gain == loop.candidate and closed_loop.passes(open_loop)
    # Closed, the slow wander is divided by about |1 + k_I/(jw)| (w = 2 pi/450 s).
    w = 2.0 * math.pi / 450.0
    assert loop.closed_drift[0] <= KEEP_SHARE * loop.drift
    assert loop.closed_drift[0] == pytest.approx(15.0 / abs(1.0 + loop.candidate / (1j * w)), rel=0.25)
    # The declared maximum bounds what is tried; a gain too small to cut the wander to KEEP_SHARE
    # (0.01 1/s divides it by 1.23) is not written.
    capped = identify_loop(SimulatedHold(drift=15.0), fit_of(hold), 4.0, 0.056, 0.03, quiet, duration=600.0)
    assert capped.candidate == 0.02
    too_small = identify_loop(SimulatedHold(drift=15.0), fit_of(hold), 4.0, 0.056, 0.015, quiet, duration=600.0)
    assert too_small.candidate == 0.0 and too_small.closed_drift[0] > KEEP_SHARE * too_small.drift


def test_an_altitude_hold_that_does_not_answer_gets_no_loop():
    """A hold hundreds of times slower than its fit says, under a wander it does not correct: the
    integral winds up against its limit, the wander stays, and nothing is written."""
    hold = SimulatedHold(t=2000.0, drift=15.0, measured_wander=True)
    loop = identify_loop(hold, FirstOrderFit(1.0, 5.0, 0.3, 0.0), 4.0, 0.056, 0.1, quiet, duration=600.0)
    assert loop.candidate == 0.0 and len(loop.checks) == 1 + len(INTEGRAL_GAINS)
    assert all(c > KEEP_SHARE * loop.drift for c in loop.closed_drift)
    assert "not used" in loop.why


def test_the_loops_integral_is_held_at_the_correction_limit():
    command = closed_loop_command(0.0, 0.02, 5.0)
    trim = {"airspeed": 20.0, "course": 0.0, "altitude": 1000.0}
    stuck = {**trim, "altitude": 900.0}  # 105 m below r, for ever
    values = [command(0.2 * n, trim, stuck)["altitude"] for n in range(5000)]
    assert max(values) == pytest.approx(1005.0 + MAX_CORRECTION)
    assert np.all(np.diff(values) >= -1e-12)  # it winds up monotonically, then holds


@pytest.mark.parametrize("without, with_loop, written", [(10.0, 8.0, True), (10.0, 9.5, False), (10.0, 14.0, False)])
def test_a_candidate_is_written_only_if_the_controller_flies_better_with_it(without, with_loop, written):
    loop = identify_loop(SimulatedHold(drift=15.0), FirstOrderFit(1.0, 5.0, 0.3, 0.0), 4.0, 0.056, 0.1, quiet,
                         duration=600.0)
    flown = []

    def trial(values):
        k_i = values.get(GAIN_NAME, 0.0)
        flown.append(k_i)
        return with_loop if k_i else without

    confirm(loop, trial, quiet)
    assert flown == [0.0, loop.candidate]
    assert (loop.integral_gain == loop.candidate) is written
    assert (with_loop <= CONFIRM_SHARE * without) is written
    assert ("written" in loop.why) and (("not written" in loop.why) is not written)


def test_no_candidate_flies_nothing_with_the_controller():
    loop = identify_loop(SimulatedHold(drift=0.5), FirstOrderFit(1.0, 5.0, 0.3, 0.0), 4.0, 0.056, 0.1, quiet,
                         duration=600.0)
    confirm(loop, lambda values: pytest.fail("flown"), quiet)
    assert loop.integral_gain == 0.0
