"""The identify command's fits (``uav-track identify``, uav_track.identify.autopilot): first order plus dead time to a
step, the limits a pair of steps shows (a rate that does not grow with the step is pinned at a
limit; the course: two probes holding its error at 90 and 150 deg), a second-order
bank-limited course loop fitted to the course step and the probes, and the
steady-turn lag of the two course forms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uav_track.identify.experiments import G, Flight, IdentificationError, rate

ONSET = 1e-4  # a channel has answered when it has moved by this fraction of its step
#: a big step whose peak rate grew by less than this share of the step ratio hit a limit
SATURATION_RATIO = 0.7
#: the course probes' steady rate (or bank) grew by less than this share of the held errors' ratio:
#: a limit (tan makes a linear bank-proportional loop's rate grow faster than the error)
COURSE_SATURATION = 0.9


@dataclass
class FirstOrderFit:
    """y(t) - y0 = K du (1 - exp(-(t - t0 - theta)/T)) after a step du at t0."""

    gain: float
    time_constant: float
    delay: float
    residual: float  # RMS of measured - fitted, in the channel's unit (rad for the course)

    def response(self, t, t0, du):
        s = np.clip(np.asarray(t) - t0 - self.delay, 0.0, None)
        return self.gain * du * (1.0 - np.exp(-s / self.time_constant))


@dataclass
class Limit:
    """What a small and a big step on one channel show of its rate limit."""

    channel: str
    small_peak: float  # largest |rate| after the small step (unit/s)
    big_peak: float
    step_ratio: float  # big step / small step
    saturated: bool  # the big step's rate did not grow with it: the rate is pinned at a limit
    bank: float | None = None  # course: the largest |roll| of the big step, rad (with a roll output)
    roll_rate: float | None = None  # course: the largest |roll rate| of the big step, rad/s

    @property
    def value(self) -> float:
        """The limit when saturated; otherwise the most the aircraft was seen to do."""
        return self.big_peak


@dataclass
class SecondOrderFit:
    """Course loop: turn-rate command (g/V0) tan(clip(V0/(g T) e, +-bank_limit)) on the course
    error e = u(t - theta) - chi, followed through a first-order lag ``bank_lag`` (the bank's
    own lag); T is the small-signal time constant (the steady-turn lag per heading rate)."""

    time_constant: float
    bank_lag: float
    delay: float
    bank_limit: float
    residual: float  # RMS over both course steps, rad


def fit_step(t, y, t0, du, y0, step) -> FirstOrderFit:
    """Least-squares first-order-plus-dead-time fit to a step response (delay on the sample grid,
    time constant by golden-section search, gain in closed form)."""
    after = t > t0
    ts, ys = t[after] - t0, (y[after] - y0)
    best = None
    delays = np.arange(0.0, min(6.0, 0.5 * ts[-1]) + 1e-9, step)

    def cost(theta, tau):
        shape = du * (1.0 - np.exp(-np.clip(ts - theta, 0.0, None) / tau))
        gain = float(shape @ ys / (shape @ shape)) if shape @ shape > 0 else 0.0
        r = ys - gain * shape
        return float(r @ r), gain

    for theta in delays:
        lo, hi = math.log(0.01), math.log(100.0)
        g = (math.sqrt(5.0) - 1.0) / 2.0
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        ca, cb = cost(theta, math.exp(a))[0], cost(theta, math.exp(b))[0]
        for _ in range(40):
            if ca < cb:
                hi, b, cb = b, a, ca
                a = hi - g * (hi - lo)
                ca = cost(theta, math.exp(a))[0]
            else:
                lo, a, ca = a, b, cb
                b = lo + g * (hi - lo)
                cb = cost(theta, math.exp(b))[0]
        tau = math.exp(0.5 * (lo + hi))
        c, gain = cost(theta, tau)
        if best is None or c < best[0]:
            best = (c, gain, tau, theta)
    c, gain, tau, theta = best
    return FirstOrderFit(gain=gain, time_constant=tau, delay=float(theta), residual=math.sqrt(c / len(ts)))


def onset(flight: Flight, channel: str, du: float, step: float) -> float:
    """When the channel first left the trend it had while it settled (a line through its last
    5 s, extrapolated) by ONSET of its step or 5 x its scatter about that line, minus one
    sample: the delay before the plant answers at all, s after the step. (Against the last
    sample alone, a settled aircraft's slow drift would count as a delay.)"""
    t, y = flight.t, flight.output[channel]
    before = (t > flight.t0 - 5.0) & (t <= flight.t0 + 1e-9)
    slope, offset = np.polyfit(t[before] - flight.t0, y[before], 1)
    trend = offset + slope * (t - flight.t0)
    threshold = max(ONSET * abs(du), 5.0 * float(np.max(np.abs(y[before] - trend[before]))))
    moved = np.nonzero((t > flight.t0) & (np.abs(y - trend) > threshold))[0]
    if len(moved) == 0:
        raise IdentificationError(f"{channel} step: the plant's {channel} did not answer its command")
    return max(float(t[moved[0]] - flight.t0 - step), 0.0)


SUSTAINED = 5.0  # s: a limit is a rate held this long (a zoom climb's peak is not a climb rate)


def peak_rate(flight: Flight, channel: str) -> float:
    """The largest rate the channel held over SUSTAINED s after the step."""
    after = flight.after()
    return float(np.max(np.abs(rate(flight, channel, smooth=SUSTAINED)[after])))


def limit(channel: str, small: Flight, big: Flight, ratio: float) -> Limit:
    """Airspeed, altitude: compares the rates held after a small and a big step (``ratio`` =
    big/small): a linear loop's rate grows with the step; one pinned at a limit does not.
    (The course: course_limit.)"""
    a, b = peak_rate(small, channel), peak_rate(big, channel)
    return Limit(channel, a, b, ratio, saturated=b < SATURATION_RATIO * ratio * a)


def course_limit(held: dict[float, Flight], heading) -> Limit:
    """The course loop's turn-rate limit from two probes that hold the course error at e1 < e2
    (``held``: error -> flight): a linear loop turns at a rate that grows with the held error
    (at least e2/e1 times: tan grows faster than the bank), a bank-limited one at the same rate.
    The rate is the heading's (the air-relative turn, constant in wind) over the last 10 s,
    else the course's."""
    (e1, f1), (e2, f2) = sorted(held.items())
    # Steady rates: a linear loop's grows at least e2/e1 times (with a roll output the bank too).
    rates = []
    for f in (f1, f2):
        last = f.t > f.t[-1] - 10.0
        psi = heading(f)
        y = psi if psi is not None else f.output["course"]
        rates.append(abs(float(np.polyfit(f.t[last], y[last], 1)[0])))
    ratio = e2 / e1
    found = Limit("course", rates[0], rates[1], ratio, saturated=rates[1] < COURSE_SATURATION * ratio * rates[0])
    if "roll" in f2.output:
        banks = []
        for f in (f1, f2):
            last = f.t > f.t[-1] - 10.0
            banks.append(float(np.mean(np.abs(f.output["roll"][last]))))
        # The bank grows with the held error in a linear loop; a bank clip stops it.
        found.saturated = found.saturated or banks[1] < COURSE_SATURATION * ratio * banks[0]
        after = f2.after()
        roll = f2.output["roll"]
        found.bank = float(np.max(np.abs(roll[after])))
        found.roll_rate = float(np.max(np.abs(np.gradient(roll, f2.t)[after])))
    return found


def _nelder_mead(f, x0, scale, iterations=120):
    """A small Nelder-Mead minimiser (the project's environment has no scipy)."""
    n = len(x0)
    simplex = [np.asarray(x0, float)] + [np.asarray(x0, float) + scale * np.eye(n)[i] for i in range(n)]
    values = [f(x) for x in simplex]
    for _ in range(iterations):
        order = np.argsort(values)
        simplex, values = [simplex[i] for i in order], [values[i] for i in order]
        centre = np.mean(simplex[:-1], axis=0)
        xr = centre + (centre - simplex[-1])
        fr = f(xr)
        if fr < values[0]:
            xe = centre + 2.0 * (centre - simplex[-1])
            fe = f(xe)
            simplex[-1], values[-1] = (xe, fe) if fe < fr else (xr, fr)
        elif fr < values[-2]:
            simplex[-1], values[-1] = xr, fr
        else:
            xc = centre + 0.5 * (simplex[-1] - centre)
            fc = f(xc)
            if fc < values[-1]:
                simplex[-1], values[-1] = xc, fc
            else:
                simplex = [simplex[0] + 0.5 * (x - simplex[0]) for x in simplex]
                values = [values[0]] + [f(x) for x in simplex[1:]]
    i = int(np.argmin(values))
    return simplex[i], values[i]


def _simulate_course(t, u, chi0, psi0, v0, wind, tau, lag, delay, bank_limit, dt=0.05):
    """The SecondOrderFit model's course at the times t (u the command at those times): bank
    phi' = (clip(K wrap(u - chi), +-limit) - phi)/lag, heading psi' = g tan(phi)/V0, and the
    course of the ground velocity V0 (cos psi, sin psi) + wind."""
    grid = np.arange(t[0], t[-1] + dt, dt)
    ug = np.interp(grid - delay, t, u)
    k = v0 / (G * tau)
    wn, we = wind
    psi, phi = psi0, 0.0
    chi = chi0
    out = np.empty(len(grid))
    for i, ui in enumerate(ug):
        chi += math.remainder(math.atan2(v0 * math.sin(psi) + we, v0 * math.cos(psi) + wn) - chi, 2 * math.pi)
        out[i] = chi
        bank = max(-bank_limit, min(bank_limit, k * math.remainder(ui - chi, 2 * math.pi)))
        psi, phi = psi + dt * G / v0 * math.tan(phi), phi + dt * (bank - phi) / lag
    return np.interp(t, grid, out)


def fit_second_order(flights: list[Flight], delay: float, v0: float, bank_limit: float,
                     heading=None) -> SecondOrderFit:
    """Fits SecondOrderFit's T and bank lag to course steps (all of them at once: the small one
    shows the small-signal loop, the big one its limit), with the delay and bank limit given;
    ``heading(flight)`` gives the measured heading (None: the course, i.e. calm air)."""
    data = []
    for f in flights:
        keep = f.t > f.t0 - 2.0
        every = max(1, int(round(0.1 / (f.t[1] - f.t[0]))))
        t = f.t[keep][::every]
        y = f.output["course"][keep][::every]
        psi = heading(f) if heading is not None else None
        psi0 = float(psi[keep][0]) if psi is not None else float(y[0])
        wind = (float(np.mean(f.output.get("wind.north", [0.0]))), float(np.mean(f.output.get("wind.east", [0.0]))))
        data.append((t, f.command["course"][keep][::every], y, psi0, wind))

    def cost(x):
        tau, lag = math.exp(x[0]), math.exp(x[1])
        if not (0.05 <= tau <= 200.0 and 0.02 <= lag <= 50.0):
            return 1e9
        total, n = 0.0, 0
        for t, u, y, psi0, wind in data:
            r = y - _simulate_course(t, u, y[0], psi0, v0, wind, tau, lag, delay, bank_limit)
            total, n = total + float(r @ r), n + len(r)
        return total / n

    best = None
    for tau0 in (1.0, 4.0, 12.0):
        for lag0 in (0.2, 1.5):
            x, c = _nelder_mead(cost, [math.log(tau0), math.log(lag0)], 0.4, iterations=60)
            if best is None or c < best[1]:
                best = (x, c)
    x, c = best
    return SecondOrderFit(math.exp(x[0]), math.exp(x[1]), delay, bank_limit, math.sqrt(c))


@dataclass
class CourseForm:
    name: str
    time_constant: float
    residual: float  # RMS of lag - T * rate over the turns, deg
    lag_rms: float  # RMS of the lag itself over the turns, deg


def fit_course_forms(lag: np.ndarray, regressors: dict[str, np.ndarray]) -> dict[str, CourseForm]:
    """lag = T x regressor by least squares, per form (the course rate, or (g/V0) atan(V_a psi'/g))."""
    forms = {}
    for name, r in regressors.items():
        tau = float(r @ lag / (r @ r))
        forms[name] = CourseForm(name, tau, math.degrees(math.sqrt(np.mean((lag - tau * r) ** 2))),
                                 math.degrees(math.sqrt(np.mean(lag ** 2))))
    return forms
