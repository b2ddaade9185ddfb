"""The identify command's airspeed-to-altitude coupling (docs/autopilot-compensation.md §2d,
(C14)): how far the aircraft's altitude answers its airspeed command, and the band-pass
C(s) = G_p 2 zeta w s / (s^2 + 2 zeta w s + w^2) the controller subtracts from its altitude
command (``autopilot.airspeedToAltitude*``).

A light aircraft whose altitude hold works the elevator while a throttle loop holds the airspeed
climbs when the throttle opens, and a weak hold gives the height back only slowly: on the c172x
under c172ap, +-2 m/s of airspeed command at the orbit's frequency moves the altitude by +-24 m.
So the identify command

1. **measures the coupling against the altitude hold**: in a steady turn at the orbit's rate (as
   the controller flies it), the airspeed command swung by AIRSPEED_AMPLITUDE and, in a second
   flight, the altitude command by ALTITUDE_AMPLITUDE, each at the orbit's rate and at half of
   it, PERIODS periods after SETTLE s: the complex gains h/V_c and h/h_c (a sine, a cosine and a
   quadratic trend fitted to each, so that the hold's own slow wander stays out). What the
   controller must take out of its altitude command is R = (h/V_c)/(h/h_c): the coupling as the
   altitude hold passes a command correction on;
2. **fits C(s) to R** at the two frequencies (a grid of w and zeta, G_p by least squares) and
   refuses the fit above MAX_RESIDUAL; where |h/V_c| stays below COUPLING_FLOOR at both
   frequencies the aircraft is decoupled and nothing is written (the law bit for bit);
3. **flies the candidates with the controller** (:func:`confirm`): G_p and then G_p/2 (an
   airspeed-dependent coupling is better under-cancelled than over-cancelled), each written only
   if it brings the largest tracking error after two orbits to at most CONFIRM_SHARE of the
   flight without it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from uav_track.identify.altitude_loop import CONFIRM_SHARE

AIRSPEED_AMPLITUDE = 2.0  # m/s of the airspeed command's sine
ALTITUDE_AMPLITUDE = 15.0  # m of the altitude command's sine: above the c172x's +-21 m wander in wind (5 m: buried, h/h_c 0.49 for 1.0)
FREQUENCY_SHARES = (1.0, 0.5)  # of the orbit's rate
PERIODS = 3  # periods of each sine judged
SETTLE = 60.0  # s at least (one period at least) before the judged periods
COUPLING_FLOOR = 1.0  # m per m/s: below at both frequencies, nothing to cancel
MAX_RESIDUAL = 0.3  # |C(jw) - R(jw)| / |R| over both frequencies, at most
CANDIDATE_SHARES = (1.0, 0.5)  # of the fitted G_p, flown in this order
NAMES = {"gain": "autopilot.airspeedToAltitudeGain", "frequency": "autopilot.airspeedToAltitudeFrequency",
         "damping": "autopilot.airspeedToAltitudeDamping"}
FREQUENCY_GRID = np.geomspace(1e-3, 1.0, 301)  # rad/s: the controller's declared range
DAMPING_GRID = np.linspace(0.1, 2.0, 39)


def band_pass(w_n: float, zeta: float, omega) -> np.ndarray:
    """C(j omega) / G_p: 2 zeta w_n j omega / (w_n^2 - omega^2 + 2 zeta w_n j omega)."""
    s = 1j * np.asarray(omega, dtype=float)
    return 2.0 * zeta * w_n * s / (s * s + 2.0 * zeta * w_n * s + w_n * w_n)


@dataclass
class Response:
    """One frequency: the complex gains of the altitude to each command."""

    omega: float  # rad/s
    altitude_per_airspeed: complex  # m per m/s
    altitude_per_altitude: complex  # 1

    @property
    def ratio(self) -> complex:
        return self.altitude_per_airspeed / self.altitude_per_altitude

    def __str__(self) -> str:
        def polar(z):
            return f"{abs(z):.3g} at {math.degrees(np.angle(z)):.0f} deg"
        return (f"{self.omega:.4g} rad/s: h/V_c {polar(self.altitude_per_airspeed)} m per m/s, "
                f"h/h_c {polar(self.altitude_per_altitude)}")


@dataclass
class Fit:
    gain: float  # G_p, m per m/s
    frequency: float  # w_n, rad/s
    damping: float  # zeta
    residual: float  # relative, over the frequencies fitted


@dataclass
class Coupling:
    """What the experiments found and what is written (gain 0: nothing), with why."""

    turn_rate: float
    responses: list[Response]
    fit: Fit | None
    why: str
    refused: bool = False  # the fit does not describe the coupling
    written: dict = field(default_factory=dict)  # the parameters to write, once confirmed

    @property
    def candidate(self) -> bool:
        return self.fit is not None and not self.refused and not self.written


def fit_band_pass(omegas, ratios) -> Fit:
    """C(s) through the complex ``ratios`` at ``omegas``: for each (w_n, zeta) of the grid the
    real G_p of least squares; the pair with the smallest relative residual, then a grid ten
    times finer about it."""
    omegas, ratios = np.asarray(omegas, float), np.asarray(ratios, complex)
    scale = max(float(np.linalg.norm(ratios)), 1e-12)

    def best_of(frequencies, dampings):
        best = None
        for w_n in frequencies:
            for zeta in dampings:
                b = band_pass(w_n, zeta, omegas)
                g = float(np.real(np.vdot(b, ratios)) / np.real(np.vdot(b, b)))
                r = float(np.linalg.norm(g * b - ratios)) / scale
                if best is None or r < best.residual:
                    best = Fit(g, float(w_n), float(zeta), r)
        return best

    coarse = best_of(FREQUENCY_GRID, DAMPING_GRID)
    ratio = FREQUENCY_GRID[1] / FREQUENCY_GRID[0]
    dz = DAMPING_GRID[1] - DAMPING_GRID[0]
    lo, hi = DAMPING_GRID[0], DAMPING_GRID[-1]
    return best_of(coarse.frequency * ratio ** np.linspace(-1.0, 1.0, 21),
                   np.clip(coarse.damping + dz * np.linspace(-1.0, 1.0, 21), lo, hi))


def sine_command(channel: str, amplitude: float, omega: float, turn_rate: float, lead: float):
    """Commands for Plant.fly: the course turning at ``turn_rate`` led by ``lead`` s, ``channel``
    swung by ``amplitude`` sin(omega s) about the trim, the other held."""

    def command(s, trim, y):
        u = {**trim, "course": trim["course"] + turn_rate * (s + lead)}
        u[channel] = trim[channel] + amplitude * math.sin(omega * s)
        return u

    return command


def complex_gain(t: np.ndarray, y: np.ndarray, u: np.ndarray, omega: float) -> complex:
    """y's sine component over u's at omega: each fitted with sin, cos and a quadratic trend."""
    tc = t - t.mean()
    basis = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t), tc, tc * tc])

    def phasor(x):
        a, b = np.linalg.lstsq(basis, x, rcond=None)[0][:2]
        return complex(a, b)

    return phasor(y) / phasor(u)


def response(plant, omega: float, turn_rate: float, lead: float, say) -> Response:
    """The two flights at ``omega``; the judged part is the last PERIODS periods."""
    period = 2.0 * math.pi / omega
    settle = max(SETTLE, period, 5.0 * lead)
    gains = {}
    for channel, amplitude in (("airspeed", AIRSPEED_AMPLITUDE), ("altitude", ALTITUDE_AMPLITUDE)):
        label = f"{channel} command swung +-{amplitude:g} at {omega:.4g} rad/s in the turn"
        say(label)
        f = plant.fly(label, sine_command(channel, amplitude, omega, turn_rate, lead), settle + PERIODS * period)
        judged = f.t > f.t0 + settle
        t = f.t[judged] - f.t0
        gains[channel] = complex_gain(t, f.output["altitude"][judged], f.command[channel][judged], omega)
    return Response(omega, gains["airspeed"], gains["altitude"])


def identify_coupling(plant, turn_rate: float, lead: float, say) -> Coupling:
    """The responses, the fit and the candidate (see the module docstring). ``lead``: s the
    course command is led by so that the aircraft turns at ``turn_rate``."""
    responses = [response(plant, share * turn_rate, turn_rate, lead, say) for share in FREQUENCY_SHARES]
    found = "; ".join(str(r) for r in responses)
    largest = max(abs(r.altitude_per_airspeed) for r in responses)
    if largest < COUPLING_FLOOR:
        return Coupling(turn_rate, responses, None,
                        f"{found}: below {COUPLING_FLOOR:g} m per m/s, the channels are decoupled: nothing written")
    fit = fit_band_pass([r.omega for r in responses], [r.ratio for r in responses])
    described = (f"C(s) fitted to (h/V_c)/(h/h_c): G_p {fit.gain:.3g} m per m/s at w_n {fit.frequency:.3g} rad/s, "
                 f"zeta {fit.damping:.2g} (residual {100 * fit.residual:.0f} %)")
    if fit.residual > MAX_RESIDUAL:
        return Coupling(turn_rate, responses, fit, f"{found}; {described}: above {100 * MAX_RESIDUAL:.0f} %, "
                                                   "the band-pass does not describe it: refused, nothing written",
                        refused=True)
    return Coupling(turn_rate, responses, fit, f"{found}; {described}")


def parameters(fit: Fit, share: float = 1.0) -> dict:
    """The controller parameters of ``share`` x the fit."""
    return {NAMES["gain"]: round(share * fit.gain, 3), NAMES["frequency"]: round(fit.frequency, 4),
            NAMES["damping"]: round(fit.damping, 3)}


def confirm(coupling: Coupling, trial, say) -> None:
    """Flies the candidates with the controller: ``trial(values)`` is the largest tracking error
    with the controller values ``values`` on top of the set being written ({}: without). The
    first candidate at most CONFIRM_SHARE of the flight without becomes ``coupling.written``."""
    if not coupling.candidate:
        return
    say("the closed loop with the controller, without and with the coupling taken out")
    without = trial({})
    flown = []
    for share in CANDIDATE_SHARES:
        values = parameters(coupling.fit, share)
        error = trial(values)
        flown.append(f"{share:g} x G_p: {without:.3g} -> {error:.3g} m")
        if error <= CONFIRM_SHARE * without:
            coupling.written = values
            coupling.why += f"; with the controller the largest tracking error goes {'; '.join(flown)}: written"
            return
    coupling.why += (f"; but with the controller the largest tracking error goes {'; '.join(flown)} "
                     f"(more than {CONFIRM_SHARE:g} x): not written")
