"""The identify command's flights (``uav-track identify``, uav_track.identify.autopilot): the plant FMU behind a name
map, the wait until it has settled, and the checks that an experiment reached a steady state.

Every experiment starts from a fresh instance (fmi2Reset, then the plant's start values) flown on
the commands that hold its initial flight condition until **all** of airspeed, course and
altitude have stayed within ``SETTLE_TOLERANCE`` over the last ``SETTLE_WINDOW`` s (at most
``SETTLE_CAP`` s; a plant that never settles is refused naming the channel). Only then do the
experiment's commands begin.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from uav_track.master import FMICallException, Slave

#: Our names (docs/interface.md) of what the identification reads and writes.
REQUIRED = ("command.airspeed", "command.course", "command.altitude", "airspeed", "course", "altitude")
OPTIONAL = ("heading", "roll", "velocity.north", "velocity.east", "wind.north", "wind.east")
CHANNELS = ("airspeed", "course", "altitude")
UNITS = {"airspeed": "m/s", "course": "deg", "altitude": "m"}

SETTLE_WINDOW = 10.0  # s: the outputs must have stayed within tolerance this long
SETTLE_CAP = 300.0  # s: a plant not settled by then is refused
#: largest spread (max - min) over the window of a settled channel
SETTLE_TOLERANCE = {"airspeed": 0.3, "course": math.radians(1.0), "altitude": 1.0}
G = 9.80665  # m/s^2


class IdentificationError(RuntimeError):
    """The plant cannot be identified; the message is the one line the command prints."""


def wrap(angle):
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi


def shown(channel: str, value: float) -> float:
    """A channel's value in its unit of UNITS (deg for the course)."""
    return math.degrees(value) if channel == "course" else value


@dataclass
class Flight:
    """One experiment: time, the commands sent and the outputs read after each step."""

    t: np.ndarray
    command: dict[str, np.ndarray]
    output: dict[str, np.ndarray]
    t0: float  # when the experiment's commands started (the plant had settled)
    trim: dict[str, float] = field(default_factory=dict)  # the commands that held the start
    settled: dict[str, float] = field(default_factory=dict)  # mean outputs over the settle window

    def after(self):
        return self.t > self.t0 + 1e-9


class Plant:
    """The plant FMU flown through a name map (our name -> the plant's), one instance reused."""

    def __init__(self, path: str, name_map: dict[str, str], parameters: dict, step: float):
        self.names = {ours: name_map.get(ours, ours) for ours in REQUIRED + OPTIONAL}
        self.slave = Slave(path, "plant")
        for ours, theirs in name_map.items():
            if ours not in self.names:
                raise IdentificationError(f"--map {ours}={theirs}: {ours!r} is none of {', '.join(REQUIRED + OPTIONAL)}")
        for ours in REQUIRED:
            if self.names[ours] not in self.slave.variables:
                raise IdentificationError(
                    f"{self.slave.model_identifier} has no variable {self.names[ours]!r} (for {ours}; "
                    f"map it with --map {ours}=NAME)")
        self.optional = [o for o in OPTIONAL if self.names[o] in self.slave.variables]
        for name in parameters:
            if name not in self.slave.variables:
                raise IdentificationError(f"{self.slave.model_identifier} has no parameter {name!r} (--plant {name}=...)")
        self.parameters = parameters
        self.step = step
        self.reads = list(CHANNELS) + list(self.optional)
        self._instantiated = False
        self.settle_times: list[float] = []

    def close(self):
        self.slave.free()

    def _read(self) -> dict[str, float]:
        values = self.slave.get_many([self.names[o] for o in self.reads])
        return dict(zip(self.reads, (float(v) for v in values)))

    def _start(self):
        s = self.slave
        try:
            if self._instantiated:
                s.reset()
                del s.log[:]
            s.initialize(self.parameters)
            self._instantiated = True
        except FMICallException as e:
            raise IdentificationError(f"{s.model_identifier} refused its parameters: {self._log(e)}") from None

    def fly(self, label: str, command, duration: float, until_settled: float | None = None) -> Flight:
        """Settles the plant on the commands that hold its initial flight condition, then flies
        ``command(s, trim, y)`` (s = time since it settled, y the outputs read last) for ``duration`` s -- or, with
        ``until_settled`` = a longer cap, on until the outputs have settled again (a step
        response that has finished). Raises IdentificationError when the plant refuses, never
        settles or diverges."""
        s = self.slave
        self._start()
        first = self._read()
        trim = {c: first[c] for c in CHANNELS}
        rows_t, rows_u, rows_y = [], [], []
        window = int(round(SETTLE_WINDOW / self.step))
        n_cap = int(round(SETTLE_CAP / self.step))
        k0 = None  # the row where the experiment's commands begin
        k_end = None
        k = 0
        while True:
            if k0 is None:
                if k >= window and self._settled(rows_y, window, trim) is None:
                    k0 = k
                    k_end = k0 + int(round(duration / self.step))
                    k_cap = k0 + int(round((until_settled or duration) / self.step))
                elif k >= n_cap:
                    channel, spread = self._settled(rows_y, window, trim)
                    raise IdentificationError(
                        f"{label}: the plant does not settle: its {channel} still moves by "
                        f"{shown(channel, spread):.3g} {UNITS[channel]} over {SETTLE_WINDOW:g} s after "
                        f"{SETTLE_CAP:g} s on the commands that hold its initial flight condition "
                        f"(tolerance {shown(channel, SETTLE_TOLERANCE[channel]):g} {UNITS[channel]})")
            if k0 is not None and k >= k_end:
                # A step response has finished when its outputs have stayed within half the
                # settle tolerance over the last half of the experiment (at least the window).
                if until_settled is None or k >= k_cap or self._settled(
                        rows_y, max(window, (k - k0) // 2), trim, lead=0.5) is None:
                    break
            u = dict(trim) if k0 is None else command((k - k0) * self.step, trim, rows_y[-1])
            try:
                s.set_many({self.names["command." + c]: u[c] for c in CHANNELS})
                s.step(self.step)
            except FMICallException as e:
                raise IdentificationError(f"{label}: the plant failed at t = {s.time:g} s: {self._log(e)}") from None
            y = self._read()
            self._check(label, s.time, y, trim)
            rows_t.append(s.time)
            rows_u.append([u[c] for c in CHANNELS])
            rows_y.append(y)
            k += 1
        self.settle_times.append(k0 * self.step)
        t = np.asarray(rows_t)
        u = np.asarray(rows_u)
        commands = {c: u[:, i] for i, c in enumerate(CHANNELS)}
        outputs = {o: np.asarray([y[o] for y in rows_y]) for o in self.reads}
        outputs["course"] = trim["course"] + np.unwrap(outputs["course"] - trim["course"])
        before = slice(k0 - window, k0)
        settled = {c: float(np.mean(outputs[c][before])) for c in CHANNELS}
        return Flight(t=t, command=commands, output=outputs, t0=k0 * self.step, trim=trim, settled=settled)

    @staticmethod
    def _settled(rows, window, trim, lead=1.0):
        """None if every channel's spread over the last ``window`` rows is within tolerance
        (``lead`` times it), else the (channel, spread) furthest beyond it."""
        worst = None
        for c in CHANNELS:
            y = np.asarray([r[c] for r in rows[-window:]])
            if c == "course":
                y = np.unwrap(y)
            spread = float(np.max(y) - np.min(y))
            excess = spread / (lead * SETTLE_TOLERANCE[c])
            if excess > 1.0 and (worst is None or excess > worst[0]):
                worst = (excess, c, spread)
        return None if worst is None else worst[1:]

    def _log(self, e: Exception) -> str:
        errors = [m.message for m in self.slave.log if m.status >= 3]
        return errors[-1] if errors else str(e)

    @staticmethod
    def _check(label, time, y, trim):
        bad = [k for k, v in y.items() if not math.isfinite(v)]
        if bad:
            raise IdentificationError(f"{label}: the plant diverged at t = {time:g} s ({bad[0]} is {y[bad[0]]})")
        v0 = trim["airspeed"]
        if not (0.3 * v0 <= y["airspeed"] <= 3.0 * v0) or abs(y["altitude"] - trim["altitude"]) > 1000.0:
            raise IdentificationError(
                f"{label}: the plant diverged at t = {time:g} s (airspeed {y['airspeed']:.3g} m/s, "
                f"altitude {y['altitude']:.4g} m from a trim of {v0:.3g} m/s, {trim['altitude']:.4g} m)")

    def heading(self, flight: Flight) -> np.ndarray | None:
        """Heading: the plant's output, else the air velocity's direction (velocity - wind)."""
        y = flight.output
        if "heading" in y:
            return y["heading"][0] + np.unwrap(y["heading"] - y["heading"][0])
        if "velocity.north" in y and "velocity.east" in y:
            wn = y.get("wind.north", 0.0)
            we = y.get("wind.east", 0.0)
            psi = np.arctan2(y["velocity.east"] - we, y["velocity.north"] - wn)
            return psi[0] + np.unwrap(psi - psi[0])
        return None


def rate(flight: Flight, channel: str, smooth: float = 1.0) -> np.ndarray:
    """The channel's rate, smoothed by a centred moving average over ``smooth`` s (the finite
    difference of a sampled output, and gusts, would otherwise set the peaks)."""
    r = np.gradient(flight.output[channel], flight.t)
    n = max(1, int(round(smooth / max(flight.t[1] - flight.t[0], 1e-9))))
    if n > 1 and len(r) > n:
        r = np.convolve(r, np.ones(n) / n, mode="same")
    return r


def delayed(flight: Flight, channel: str, latency: float, step: float) -> np.ndarray:
    """The command as it acts at the output times, ``latency`` late: the command of row k is held
    over the step that ends at t[k], i.e. acts on average at t[k] - step/2, so the hold of the
    experiment itself is not counted as lag."""
    return np.interp(flight.t - latency, flight.t - 0.5 * step, flight.command[channel])


def steady_ramp(lag: np.ndarray, t: np.ndarray, tolerance: float) -> str | None:
    """None if the lag behind a ramp has stopped changing over the window ``t`` (its two halves
    agree within 10 % of the lag or ``tolerance``), else why not."""
    half = t < 0.5 * (t[0] + t[-1])
    a, b = float(np.mean(lag[half])), float(np.mean(lag[~half]))
    if abs(b - a) > max(0.1 * abs(b), tolerance):
        return f"its lag still changes ({a:.3g} -> {b:.3g} over the last {t[-1] - t[0]:.0f} s)"
    return None


def steady_turn(flight: Flight, window, w: float, lag: np.ndarray, bank_limit: float | None) -> str | None:
    """None if a steady turn at rate ``w`` was flown over ``window`` (a boolean mask), else why
    not: the course rate must average ``w`` (a turn beyond what the aircraft can fly falls
    behind and its lag grows without bound), the lag must stay inside +-90 deg, and the bank
    must not sit at its limit."""
    t = flight.t[window]
    chi = flight.output["course"][window]
    flown = (chi[-1] - chi[0]) / (t[-1] - t[0])
    if abs(flown - w) > 0.05 * abs(w):
        return (f"the course turned at {flown:.4f} rad/s, not {w:.4f}: the lag grows without bound "
                f"({math.degrees(lag[0]):.0f} -> {math.degrees(lag[-1]):.0f} deg)")
    if np.max(np.abs(lag)) > 0.5 * math.pi:
        return f"the course lag reached {math.degrees(np.max(np.abs(lag))):.0f} deg (beyond +-90 deg)"
    if bank_limit is not None and "roll" in flight.output:
        pinned = np.mean(np.abs(flight.output["roll"][window]) >= 0.97 * bank_limit)
        if pinned > 0.1:
            return f"the bank sat at its limit ({math.degrees(bank_limit):.1f} deg) {100 * pinned:.0f} % of the turn"
    return None
