"""The identify command's altitude outer loop (``autopilot.altitudeFeedback``, (C12) of
docs/autopilot-compensation.md §2c): what the altitude hold does by itself in a steady turn, and
the largest gain k of h_c = h_r + k (h_r - h) around it that the aircraft flies well damped.

(C12) divides whatever the altitude hold does under constant commands -- its drift d, which no
lead of the commands reaches -- by |1 + k G|, and costs a loop, 1 + k G(s) e^{-s tau} = 0, that
must stay damped. So the identify command

1. **measures d**: a steady turn at the orbit's rate (the base set's trajectory.groundSpeed /
   trajectory.radius), the course command led by the identified course lag so that the aircraft
   turns at that rate, airspeed and altitude commands held at the trim, DRIFT_DURATION s after
   the turn has settled, in the plant's wind. Where max |h - h_trim| <= DRIFT_FLOOR the altitude
   hold needs no help and k = 0 (the law of §2 bit for bit);
2. **sizes k** from the altitude step's first-order-plus-dead-time fit (K, T_h, theta) and the
   hold of a CONTROL_STEP master (h/2 more delay): k_max = 1/|K G(j w_pi)| where the phase of
   G e^{-s (theta + h/2)} reaches -pi, and k = min(k_max / GAIN_MARGIN, what brings d to
   DRIFT_FLOOR, FIRST_GAIN, the declared maximum); below MIN_GAIN the loop is not used;
3. **checks it on the aircraft**: a CHECK_STEP m step of the reference flown with the loop open
   (k = 0: the aircraft's own response) and closed (the command recomputed every CONTROL_STEP
   from the last altitude read, as the controller does). k is kept if the closed loop overshoots
   by at most MAX_EXTRA_OVERSHOOT more than the aircraft itself and, over the second half, moves
   by at most twice as much (or 10 % of the step); else it is halved, at most four tries.

A loop that fails the check is a loop the controller must not close: on the c172x under c172ap
(k_max 1.1 from its step) k = 1 and k = 5 both fly a sustained altitude oscillation of a 10 s
period (±6-7 m), in this check and in closed-loop flights with the controller alike
(docs/real-aircraft.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uav_track.identify.experiments import IdentificationError
from uav_track.identify.fits import FirstOrderFit

DRIFT_DURATION = 600.0  # s of steady turn judged (the c172ap's altitude wanders with a ~450 s period)
DRIFT_FLOOR = 2.0  # m: an altitude hold within this of its command in a turn is left alone
CONTROL_STEP = 0.2  # s: the master the loop is sized for (5 Hz, the main job's)
GAIN_MARGIN = 3.0  # k_max / k (about 10 dB)
FIRST_GAIN = 8.0  # the largest k tried
CHECK_STEP = 5.0  # m: the reference step of the closed-loop check
CHECK_DURATION = 120.0  # s: long enough for a sustained oscillation to show in the second half
MAX_EXTRA_OVERSHOOT = 0.3  # of CHECK_STEP, beyond the aircraft's own overshoot
MIN_GAIN = 0.5  # below: the loop would divide d by less than 1.5, not worth its margin
GAIN_NAME = "autopilot.altitudeFeedback"


@dataclass
class Check:
    """A CHECK_STEP step flown with gain ``gain`` (0: the loop open)."""

    gain: float
    overshoot: float  # share of CHECK_STEP
    late_motion: float  # m: peak to peak of the altitude over the second half

    def passes(self, open_loop: "Check") -> bool:
        return (self.overshoot <= open_loop.overshoot + MAX_EXTRA_OVERSHOOT
                and self.late_motion <= max(2.0 * open_loop.late_motion, 0.1 * CHECK_STEP))

    def __str__(self) -> str:
        return f"k = {self.gain:.3g}: {100 * self.overshoot:.0f} % overshoot, {self.late_motion:.3g} m late motion"


@dataclass
class AltitudeLoop:
    """What the experiments found: the drift and the gain chosen (0: no outer loop), with why."""

    turn_rate: float  # rad/s of the drift experiment
    drift: float  # m: max |h - h_trim| in the steady turn
    drift_peak_to_peak: float  # m
    gain_bound: float  # k_max of the first-order-plus-dead-time model
    gain: float  # k written (0: none)
    checks: list["Check"]  # the open loop first, then each gain tried
    why: str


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


def _turn_command(w: float, lead: float):
    """Airspeed and altitude held at the trim, the course turning at ``w`` led by ``lead`` s."""
    return lambda s, trim, y: {**trim, "course": trim["course"] + w * (s + lead)}


def _closed_loop_command(k: float):
    """h_c = r + k (r - h) with r = h_trim + CHECK_STEP, recomputed every CONTROL_STEP from the
    last altitude read (a zero-order hold, as a CONTROL_STEP master flies the controller)."""
    held = {"at": -math.inf, "h_c": None}

    def command(s, trim, y):
        if s >= held["at"] + CONTROL_STEP - 1e-9:
            r = trim["altitude"] + CHECK_STEP
            held["at"], held["h_c"] = s, r + k * (r - y["altitude"])
        return {**trim, "altitude": held["h_c"]}

    return command


def check(plant, k: float) -> Check:
    """The step of CHECK_STEP m with the loop closed at gain ``k`` (0: open). A loop that drives
    the plant out of its envelope (uav_track.identify.experiments.Plant refuses a diverged
    flight) fails with an infinite overshoot; the open step must fly."""
    try:
        f = plant.fly(f"altitude loop k = {k:g}", _closed_loop_command(k), CHECK_DURATION)
    except IdentificationError:
        if k == 0.0:
            raise
        return Check(k, math.inf, math.inf)
    after = f.after()
    e = f.output["altitude"][after] - (f.trim["altitude"] + CHECK_STEP)
    return Check(k, max(0.0, float(np.max(e))) / CHECK_STEP, float(np.ptp(e[len(e) // 2:])))


def identify_loop(plant, altitude_fit: FirstOrderFit, course_lag: float, turn_rate: float,
                  largest: float, say, duration: float = DRIFT_DURATION) -> AltitudeLoop:
    """The drift experiment, the gain and its check (see the module docstring). ``course_lag``: s
    the course command is led by; ``largest``: the controller's declared maximum of k."""
    label = f"steady turn at {turn_rate:.4g} rad/s, commands held"
    say(label)
    settle = max(60.0, 5.0 * course_lag)
    f = plant.fly(label, _turn_command(turn_rate, course_lag), settle + duration)
    judged = f.t > f.t0 + settle
    d = f.output["altitude"][judged] - f.trim["altitude"]
    drift, ptp = float(np.max(np.abs(d))), float(np.ptp(d))
    bound = gain_bound(altitude_fit, 0.5 * CONTROL_STEP)
    found = f"the altitude hold wanders by {ptp:.3g} m peak to peak (up to {drift:.3g} m off) in the turn"

    def result(k, checks, why):
        return AltitudeLoop(turn_rate, drift, ptp, bound, k, checks, why)

    if drift <= DRIFT_FLOOR:
        return result(0.0, [], f"the altitude hold stays within {drift:.3g} m of its command in the turn "
                               f"(<= {DRIFT_FLOOR:g} m): no outer loop")
    k = min(bound / GAIN_MARGIN, drift / DRIFT_FLOOR - 1.0, FIRST_GAIN, largest)
    if k < MIN_GAIN:
        return result(0.0, [], f"{found}, but its altitude step (K {altitude_fit.gain:.3g}, T "
                               f"{altitude_fit.time_constant:.3g} s, dead time {altitude_fit.delay:.3g} s) allows "
                               f"k < {bound:.3g}: within a gain margin of {GAIN_MARGIN:g} no outer loop of k >= "
                               f"{MIN_GAIN:g}: not used")
    say("altitude step, loop open")
    checks = [check(plant, 0.0)]
    while k >= MIN_GAIN and len(checks) <= 4:
        say(f"altitude outer loop at k = {k:.3g}")
        checks.append(check(plant, k))
        if checks[-1].passes(checks[0]):
            return result(k, checks, f"{found}; k = {k:.3g} (k_max {bound:.3g} / {GAIN_MARGIN:g}, at most "
                                     f"{drift / DRIFT_FLOOR - 1.0:.3g} to bring it to {DRIFT_FLOOR:g} m); a "
                                     f"{CHECK_STEP:g} m step with the loop closed: {checks[-1]} (open: {checks[0]})")
        k *= 0.5
    tried = "; ".join(str(c) for c in checks)
    return result(0.0, checks, f"{found}, but no outer loop of k >= {MIN_GAIN:g} is damped on this aircraft "
                               f"({tried}): not used")
