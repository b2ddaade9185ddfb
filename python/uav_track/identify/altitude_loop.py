"""The identify command's altitude outer loop (docs/autopilot-compensation.md §2c): what the
altitude hold does by itself in a steady turn, and the integral loop (C13),
h_c += k_I ∫ (h_r - h) dt (``autopilot.altitudeIntegralGain``), that removes it where the
aircraft flies that loop well.

Whatever the altitude hold does under constant commands -- its wander d, which no lead of the
commands reaches -- goes straight into the tracking error. So the identify command

1. **measures d**: a steady turn at the orbit's rate (the base set's trajectory.groundSpeed /
   trajectory.radius), the course command led by the identified course lag so that the aircraft
   turns at that rate, airspeed and altitude commands held at the trim, for DRIFT_DURATION s
   after the turn has settled, in the plant's wind. Where max |h - h_trim| <= DRIFT_FLOOR the
   altitude hold needs no help and nothing is written (the law of §2 bit for bit);
2. **tries k_I** from INTEGRAL_GAINS, largest first, each closed around the aircraft as the
   controller closes it (the command recomputed every CONTROL_STEP from the last altitude read):
   a CHECK_STEP m step of the reference must overshoot by at most MAX_EXTRA_OVERSHOOT more than
   the aircraft's own (loop open) and move by at most twice as much over its second half (or
   10 % of the step), and the same steady turn flown with the loop closed must bring the largest
   excursion down to at most KEEP_SHARE of d. The first k_I that passes is the candidate;
3. **flies the candidate with the controller** (:func:`confirm`): the identified parameter set on
   the base set's trajectory, with and without k_I, through uav_track.master.connect_by_name at
   CONTROL_STEP, judged after two orbits; k_I is written only if it brings the largest tracking
   error to at most CONFIRM_SHARE of the flight without it. Around the aircraft alone a loop can
   cut the wander and still make the tracking worse (the c172x: 23.9 -> 30.0 m with k_I = 0.02,
   docs/real-aircraft.md): the closed loop with the controller decides.

Why not the proportional loop (C12), k (h_r - h)? It is reported, not written: its gain is
bounded by the altitude step's first-order-plus-dead-time fit, k_max = 1/|K G(j w_pi)| where the
phase of G e^{-s (theta + h/2)} reaches -pi, and on the c172x under c172ap (k_max 1.08) k = 1 and
k = 5 both sustain a ~10 s altitude oscillation (``examples/altitude_loop_check.py``); the
integral loop acts far below that frequency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uav_track.identify.experiments import IdentificationError
from uav_track.identify.fits import FirstOrderFit
from uav_track.master import connect_by_name

DRIFT_DURATION = 600.0  # s of steady turn judged (the c172ap's altitude wanders with a ~450 s period)
DRIFT_FLOOR = 2.0  # m: an altitude hold within this of its command in a turn is left alone
CONTROL_STEP = 0.2  # s: the master the loop is checked for (5 Hz, the main job's)
INTEGRAL_GAINS = (0.04, 0.02, 0.01)  # 1/s, tried in this order
KEEP_SHARE = 0.7  # the closed loop must bring the wander to at most this share of d
CONFIRM_SHARE = 0.9  # ... and the tracking error with the controller to at most this share
CHECK_STEP = 5.0  # m: the reference step of the closed-loop check
CHECK_DURATION = 120.0  # s: long enough for a sustained oscillation to show in the second half
MAX_EXTRA_OVERSHOOT = 0.3  # of CHECK_STEP, beyond the aircraft's own overshoot
MAX_CORRECTION = 50.0  # m: the controller's hold on k_I times the integral (MAX_ALTITUDE_INTEGRAL_CORRECTION)
GAIN_NAME = "autopilot.altitudeIntegralGain"


@dataclass
class Check:
    """A CHECK_STEP step flown with the loop closed at (k, k_I) (both 0: open)."""

    gain: float
    integral_gain: float
    overshoot: float  # share of CHECK_STEP
    late_motion: float  # m: peak to peak of the altitude over the second half

    def passes(self, open_loop: "Check") -> bool:
        return (self.overshoot <= open_loop.overshoot + MAX_EXTRA_OVERSHOOT
                and self.late_motion <= max(2.0 * open_loop.late_motion, 0.1 * CHECK_STEP))

    def __str__(self) -> str:
        loop = "open" if self.gain == 0.0 and self.integral_gain == 0.0 else (
            f"k = {self.gain:.3g}" if self.integral_gain == 0.0 else f"k_I = {self.integral_gain:.3g} 1/s")
        return f"{loop}: {100 * self.overshoot:.0f} % overshoot, {self.late_motion:.3g} m late motion"


@dataclass
class AltitudeLoop:
    """What the experiments found: the wander and the integral gain chosen (0: none), with why."""

    turn_rate: float  # rad/s of the drift experiment
    drift: float  # m: max |h - h_trim| in the steady turn, loop open
    drift_peak_to_peak: float  # m
    gain_bound: float  # k_max of (C12) from the altitude step's fit (reported)
    candidate: float  # the k_I that passed the checks around the aircraft alone (0: none)
    checks: list[Check]  # the open step first, then each k_I tried
    closed_drift: list[float]  # m: the wander with each k_I tried closed
    why: str
    integral_gain: float = 0.0  # k_I to write: the candidate once confirm() has flown it


def gain_bound(fit: FirstOrderFit, extra_delay: float) -> float:
    """k_max = 1/|K G(j w_pi)| for G = K e^{-s theta}/(1 + T s) with ``extra_delay`` more dead
    time: the phase atan(w T) + w (theta + extra) reaches pi at w_pi (bisection; the phase rises
    monotonically). Without any delay the loop is stable for every k: inf."""
    delay = max(fit.delay, 0.0) + extra_delay
    if delay <= 0.0:
        return math.inf
    t = max(fit.time_constant, 0.0)

    def phase(w):
        return math.atan(w * t) + w * delay

    lo, hi = 0.0, math.pi / delay  # phase(pi/delay) >= pi
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if phase(mid) < math.pi:
            lo = mid
        else:
            hi = mid
    w = 0.5 * (lo + hi)
    return math.hypot(1.0, w * t) / max(abs(fit.gain), 1e-9)


def closed_loop_command(k: float = 0.0, k_i: float = 0.0, step: float = 0.0, turn: tuple | None = None):
    """Commands for Plant.fly: h_c = r + k e + k_I ∫ e dt with e = r - h and r = h_trim + ``step``,
    recomputed every CONTROL_STEP from the last altitude read (a zero-order hold, as a
    CONTROL_STEP master flies the controller), k_I ∫ held within MAX_CORRECTION. ``turn`` =
    (rate, lead): the course command turning at ``rate`` rad/s led by ``lead`` s; else held."""
    held = {"at": -math.inf, "h_c": None, "integral": 0.0}

    def command(s, trim, y):
        if s >= held["at"] + CONTROL_STEP - 1e-9:
            r = trim["altitude"] + step
            e = r - y["altitude"]
            if k_i > 0.0:
                limit = MAX_CORRECTION / k_i
                held["integral"] = min(limit, max(-limit, held["integral"] + e * CONTROL_STEP))
            held["at"], held["h_c"] = s, r + k * e + k_i * held["integral"]
        u = {**trim, "altitude": held["h_c"]}
        if turn is not None:
            u["course"] = trim["course"] + turn[0] * (s + turn[1])
        return u

    return command


def check(plant, k: float = 0.0, k_i: float = 0.0) -> Check:
    """The step of CHECK_STEP m with the loop closed at (k, k_I) (both 0: open). A loop that
    drives the plant out of its envelope (Plant refuses a diverged flight) fails with an
    infinite overshoot; the open step must fly."""
    label = f"altitude step, loop {'open' if k == 0.0 and k_i == 0.0 else f'k = {k:g}, k_I = {k_i:g}'}"
    try:
        f = plant.fly(label, closed_loop_command(k, k_i, CHECK_STEP), CHECK_DURATION)
    except IdentificationError:
        if k == 0.0 and k_i == 0.0:
            raise
        return Check(k, k_i, math.inf, math.inf)
    e = f.output["altitude"][f.after()] - (f.trim["altitude"] + CHECK_STEP)
    return Check(k, k_i, max(0.0, float(np.max(e))) / CHECK_STEP, float(np.ptp(e[len(e) // 2:])))


def wander(plant, turn_rate: float, lead: float, duration: float, k_i: float = 0.0) -> tuple[float, float]:
    """The steady turn with the airspeed and altitude commands held (and the integral loop k_I
    closed): (max |h - h_trim|, peak to peak) after the turn has settled."""
    settle = max(60.0, 5.0 * lead)
    label = f"steady turn at {turn_rate:.4g} rad/s, " + (f"k_I = {k_i:g}" if k_i else "commands held")
    f = plant.fly(label, closed_loop_command(0.0, k_i, 0.0, (turn_rate, lead)), settle + duration)
    d = f.output["altitude"][f.t > f.t0 + settle] - f.trim["altitude"]
    return float(np.max(np.abs(d))), float(np.ptp(d))


def identify_loop(plant, altitude_fit: FirstOrderFit, course_lag: float, turn_rate: float,
                  largest: float, say, duration: float = DRIFT_DURATION) -> AltitudeLoop:
    """The wander, the integral gain and its checks (see the module docstring). ``course_lag``:
    s the course command is led by; ``largest``: the controller's declared maximum of k_I."""
    say(f"steady turn at {turn_rate:.4g} rad/s, commands held")
    drift, ptp = wander(plant, turn_rate, course_lag, duration)
    bound = gain_bound(altitude_fit, 0.5 * CONTROL_STEP)
    found = f"the altitude hold wanders by {ptp:.3g} m peak to peak (up to {drift:.3g} m off) in the turn"
    checks, closed = [], []

    def result(k_i, why):
        return AltitudeLoop(turn_rate, drift, ptp, bound, k_i, checks, closed, why)

    if drift <= DRIFT_FLOOR:
        return result(0.0, f"the altitude hold stays within {drift:.3g} m of its command in the turn "
                           f"(<= {DRIFT_FLOOR:g} m): no outer loop")
    say("altitude step, loop open")
    checks.append(check(plant))
    for k_i in (g for g in INTEGRAL_GAINS if g <= largest):
        say(f"integral outer loop at k_I = {k_i:g} 1/s")
        checks.append(check(plant, 0.0, k_i))
        if not checks[-1].passes(checks[0]):
            continue
        closed.append(wander(plant, turn_rate, course_lag, duration, k_i)[0])
        if closed[-1] <= KEEP_SHARE * drift:
            return result(k_i, f"{found}; k_I = {k_i:g} 1/s (closed around the aircraft) brings it to {closed[-1]:.3g} m, and a "
                               f"{CHECK_STEP:g} m step with the loop closed: {checks[-1]} ({checks[0]}); "
                               f"the proportional loop's k_max from the step: {bound:.3g}")
    tried = "; ".join(str(c) for c in checks[1:])
    kept = f"; closed, the wander was {', '.join(f'{c:.3g}' for c in closed)} m" if closed else ""
    return result(0.0, f"{found}, but no integral loop is damped and removes it ({tried}{kept}; "
                       f"{checks[0]}): not used")


def confirm(loop: AltitudeLoop, trial, say) -> None:
    """Flies ``loop.candidate`` with the controller: ``trial(values)`` is the largest tracking
    error of the closed loop with the controller values ``values`` ({}: without); the candidate becomes ``loop.integral_gain``
    only if it brings it to at most CONFIRM_SHARE of the flight without, and ``loop.why`` says
    what was flown."""
    if loop.candidate <= 0.0:
        return
    say("the closed loop with the controller, without and with the integral loop")
    without, with_loop = trial({}), trial({GAIN_NAME: loop.candidate})
    flown = f"with the controller the largest tracking error goes {without:.3g} -> {with_loop:.3g} m"
    if with_loop <= CONFIRM_SHARE * without:
        loop.integral_gain = loop.candidate
        loop.why += f"; {flown}: written"
    else:
        loop.why += f"; but {flown} (more than {CONFIRM_SHARE:g} x): not written"


def controller_trial(plant_fmu: str, controller_fmu: str, name_map: dict, plant_start: dict,
                     controller_start: dict, judged_after: float, duration: float):
    """``trial(values)`` for :func:`confirm` (and the coupling's): the plant and the controller
    with ``controller_start`` and ``values`` on top through connect_by_name at CONTROL_STEP for
    ``duration`` s; the largest error.tracking from ``judged_after`` on."""

    def trial(values: dict) -> float:
        r = connect_by_name(plant_fmu, controller_fmu, step=CONTROL_STEP, duration=duration,
                            plant_start=plant_start, controller_start={**controller_start, **values},
                            name_map=name_map, plant_signals=[], controller_signals=["error.tracking"])
        return float(np.max(r.controller["error.tracking"][r.time >= judged_after - 1e-9]))

    return trial
