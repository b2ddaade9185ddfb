"""The identify command's airspeed-to-altitude coupling (uav_track.identify.coupling, (C14)) on
simulated aircraft whose coupling is known: it is found, fitted, refused or confirmed as the
module says."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uav_track.identify import coupling as cross
from uav_track.identify.altitude_loop import CONFIRM_SHARE
from uav_track.identify.experiments import CHANNELS
from support import simulated_flight


class CoupledAircraft:
    """A first-order altitude hold (T, dead time theta) whose altitude also answers the airspeed
    command through C(s) = G_p 2 zeta w s/(s^2 + 2 zeta w s + w^2), flown like
    uav_track.identify.experiments.Plant (trim 45 m/s, 1000 m, settled at once)."""

    def __init__(self, gain=10.0, frequency=0.05, damping=0.5, t=1.0, theta=0.2, step=0.1, coupling_delay=0.0):
        """``coupling_delay``: s the altitude answers the airspeed command late (C e^{-s D})."""
        self.coupling = cross.Fit(gain, frequency, damping, 0.0)
        self.t, self.theta, self.step = t, theta, step
        self.coupling_delay = coupling_delay
        self.labels = []

    def fly(self, label, command, duration, until_settled=None):
        self.labels.append(label)
        c, dt = self.coupling, self.step
        n = int(round(duration / dt))
        lag = max(1, int(round(self.theta / dt)))
        trim = {"airspeed": 45.0, "course": 0.0, "altitude": 1000.0}
        hold, x, xd = 1000.0, 0.0, 0.0  # the hold's altitude; C's state (y, y')
        sent = [1000.0] * lag
        late = max(1, int(round(self.coupling_delay / dt)) + 1)
        airspeeds = [trim["airspeed"]] * late
        rows_u, rows_h = [], []
        y = dict(trim)
        for k in range(n):
            u = command(k * dt, trim, y)
            sent.append(u["altitude"])
            hold += dt * (sent[-1 - lag] - hold) / self.t
            # y'' + 2 zeta w y' + w^2 y = V_c - V_trim (semi-implicit Euler, dt << 1/w)
            airspeeds.append(u["airspeed"])
            xd += dt * (airspeeds[-late] - trim["airspeed"] - 2 * c.damping * c.frequency * xd - c.frequency ** 2 * x)
            x += dt * xd
            h = hold + c.gain * 2 * c.damping * c.frequency * xd
            y = {**u, "altitude": h}
            rows_u.append([u[ch] for ch in CHANNELS])
            rows_h.append(h)
        return simulated_flight(dt, rows_u, rows_h, trim)


def quiet(_message):
    pass


def test_the_band_pass_peaks_at_its_natural_frequency_in_phase():
    for w_n, zeta in [(0.05, 0.5), (0.2, 1.5)]:
        assert cross.band_pass(w_n, zeta, w_n) == pytest.approx(1.0)
        # no DC gain, rolls off above
        assert abs(cross.band_pass(w_n, zeta, 1e-4 * w_n)) < 1e-3
        assert abs(cross.band_pass(w_n, zeta, 100 * w_n)) < 0.05


def test_the_fit_recovers_a_band_pass_from_two_frequencies():
    omegas = [0.056, 0.028]
    ratios = [9.5 * cross.band_pass(0.054, 0.4, w) for w in omegas]
    fit = cross.fit_band_pass(omegas, ratios)
    assert fit.residual < 0.01
    assert fit.gain == pytest.approx(9.5, rel=0.03)
    assert fit.frequency == pytest.approx(0.054, rel=0.03)
    assert fit.damping == pytest.approx(0.4, abs=0.05)


def test_a_coupled_aircraft_gets_its_coupling_measured_and_fitted():
    aircraft = CoupledAircraft(gain=10.0, frequency=0.05, damping=0.5)
    found = cross.identify_coupling(aircraft, 0.056, 4.0, quiet)
    # four flights: each command at the orbit's rate and at half of it
    assert len(aircraft.labels) == 4 and len(found.responses) == 2
    for r in found.responses:
        exact = 10.0 * cross.band_pass(0.05, 0.5, r.omega)
        assert abs(r.altitude_per_airspeed - exact) < 0.05 * abs(exact)
        # the fast hold passes an altitude command on almost unchanged (T = 1 s, 0.2 s dead time)
        assert abs(r.altitude_per_altitude) == pytest.approx(1.0, abs=0.01)
    assert found.candidate and found.fit.residual <= cross.MAX_RESIDUAL
    assert found.fit.gain == pytest.approx(10.0, rel=0.1)
    assert found.fit.frequency == pytest.approx(0.05, rel=0.15)
    assert found.fit.damping == pytest.approx(0.5, abs=0.1)


def test_a_decoupled_aircraft_gets_nothing():
    aircraft = CoupledAircraft(gain=0.3)
    found = cross.identify_coupling(aircraft, 0.056, 4.0, quiet)
    assert not found.candidate and found.fit is None and "decoupled" in found.why
    cross.confirm(found, lambda values: pytest.fail("flown"), quiet)
    assert found.written == {}


def test_a_coupling_the_band_pass_does_not_describe_is_refused():
    # The altitude answers the airspeed command a minute late: R = C e^{-jwD} turns by 96 deg
    # between the two frequencies and lies outside (-90, 90) deg at the higher, where no
    # band-pass reaches (its phase falls from +90 to -90 deg).
    aircraft = CoupledAircraft(gain=10.0, frequency=0.05, damping=0.5, coupling_delay=60.0)
    found = cross.identify_coupling(aircraft, 0.056, 4.0, quiet)
    assert found.fit is not None and found.fit.residual > cross.MAX_RESIDUAL
    assert not found.candidate and "refused" in found.why


@pytest.mark.parametrize("errors, written_share", [
    ({0.0: 10.0, 1.0: 8.0, 0.5: 9.5}, 1.0),  # the full fit flies better: written
    ({0.0: 10.0, 1.0: 12.0, 0.5: 8.9}, 0.5),  # over-cancelled, the half flies better
    ({0.0: 10.0, 1.0: 9.5, 0.5: 9.2}, None),  # neither gains 10 %: nothing
])
def test_a_candidate_is_written_only_if_the_controller_flies_better_with_it(errors, written_share):
    found = cross.Coupling(0.056, [], cross.Fit(9.45, 0.054, 0.4, 0.05), "found")
    flown = []

    def trial(values):
        share = values.get(cross.NAMES["gain"], 0.0) / 9.45
        flown.append(round(share, 3))
        return errors[round(share, 3)]

    cross.confirm(found, trial, quiet)
    if written_share is None:
        assert found.written == {} and "not written" in found.why
        assert flown == [0.0, 1.0, 0.5]
    else:
        assert found.written == cross.parameters(found.fit, written_share)
        assert errors[written_share] <= CONFIRM_SHARE * errors[0.0]
        assert flown[-1] == written_share and "written" in found.why and "not written" not in found.why


def test_the_parameters_are_the_controllers_names():
    values = cross.parameters(cross.Fit(9.45, 0.0542, 0.4, 0.0), 0.5)
    assert values == {"autopilot.airspeedToAltitudeGain": 4.725, "autopilot.airspeedToAltitudeFrequency": 0.0542,
                      "autopilot.airspeedToAltitudeDamping": 0.4}
    assert math.isclose(values["autopilot.airspeedToAltitudeGain"] * 2, 9.45)
