#!/usr/bin/env python3
"""Identify a plant FMU's autopilot: latency and channel lags, as TrackingController parameters.

Takes any FMI 2.0 Co-Simulation plant with airspeed, course and altitude commands (names mapped
like ``connect_by_name``'s ``name_map``, ``--map OURS=THEIRS``) and flies it through fmpy
(examples/cosim.py) from a trimmed start:

* a step on each channel (airspeed, course, altitude) -> per channel a first-order-plus-dead-time
  fit y' = (K u(t - theta) - y)/T: gain K, time constant T, delay theta, residual;
* the **latency** (TrackingController ``link.latency``): the earliest time any channel starts to
  answer its step (the dead time common to all channels; a channel's own fitted delay adds its
  inner loops to it);
* ramps of airspeed and altitude and steady turns at several turn rates (in the wind the plant
  parameters give): a first-order channel lags a ramp of rate r by T r behind the delayed
  command, and that steady lag is what the controller leads (``autopilot.*TimeConstant``). For
  the course, two forms are fitted to the turns: the course form (lag = T chi') and the
  heading-rate form of a general-aviation autopilot that banks on the course error and so turns
  the *heading* at a rate set by it (lag = bank/K = T (g/V0) atan(V_a psi'/g) ~ T psi', T = V0/(g K)
  at the trim airspeed V0; its course-rate gain varies with V_g/V_a around an orbit in wind). The
  better one is used (``autopilot.headingRateForm``; with the heading-rate form also
  ``autopilot.courseReferenceAirspeed`` = V0, the airspeed its T holds at).

Prints the fits and the controller parameters, writes them as a parameter set (examples/cosim.py,
``ParameterSet``: the controller section, and the plant parameters flown) that
``fly_paper_scenario.py --params FILE`` and ``connect_by_name`` accept, and plots the fits.

A plant that does not trim, diverges or lacks a named variable gets one line and exit status 1;
bad arguments one line and status 2. Run through ``scripts/identify-autopilot.sh``.
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass, field

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cosim import FMICallException, ParameterSet, Slave, write_parameter_set  # noqa: E402
from fly_paper_scenario import _number, _OneLineParser  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: Our names (docs/interface.md) of what the identification reads and writes.
REQUIRED = ("command.airspeed", "command.course", "command.altitude", "airspeed", "course", "altitude")
OPTIONAL = ("heading", "velocity.north", "velocity.east", "wind.north", "wind.east")
CHANNELS = ("airspeed", "course", "altitude")
UNITS = {"airspeed": "m/s", "course": "deg", "altitude": "m"}

TRIM_TIME = 10.0  # s flown on the hold commands before every experiment
TRIM_TOLERANCE = {"airspeed": 0.5, "course": math.radians(2.0), "altitude": 2.0}
ONSET = 1e-4  # a channel has answered when it has moved by this fraction of its step
G = 9.80665  # m/s^2


class IdentificationError(RuntimeError):
    """The plant cannot be identified; the message is the one line the command prints."""


def wrap(angle):
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi


@dataclass
class Flight:
    """One experiment: time, the commands sent and the outputs read after each step."""

    t: np.ndarray
    command: dict[str, np.ndarray]
    output: dict[str, np.ndarray]
    t0: float  # when the experiment's commands started (the trim flight ends)
    trim: dict[str, float] = field(default_factory=dict)  # the held initial flight condition


@dataclass
class FirstOrderFit:
    """y(t) - y0 = K du (1 - exp(-(t - t0 - theta)/T)) after a step du at t0."""

    gain: float
    time_constant: float
    delay: float
    residual: float  # RMS of measured - fitted, in the channel's unit (deg for the course)

    def response(self, t, t0, du):
        s = np.clip(np.asarray(t) - t0 - self.delay, 0.0, None)
        return self.gain * du * (1.0 - np.exp(-s / self.time_constant))


@dataclass
class CourseForm:
    name: str
    time_constant: float
    residual: float  # RMS of lag - T * rate over the turns, deg


@dataclass
class Identification:
    latency: float
    steps: dict[str, FirstOrderFit]
    onsets: dict[str, float]
    ramp_time_constants: dict[str, float]
    course_forms: dict[str, CourseForm]
    heading_rate_form: bool
    calm: bool
    trim_airspeed: float  # V0, m/s: the airspeed the heading-rate form's T holds at
    flights: dict[str, Flight] = field(default_factory=dict)
    step_sizes: dict[str, float] = field(default_factory=dict)
    #: per turn: (time since the turn began, course lag, course rate, heading rate or None)
    turns: dict[str, tuple] = field(default_factory=dict)

    def controller_parameters(self) -> dict:
        form = self.course_forms["heading-rate" if self.heading_rate_form else "course"]
        parameters = {
            "link.latency": round(self.latency, 3),
            "autopilot.airspeedTimeConstant": round(max(self.ramp_time_constants["airspeed"], 0.0), 3),
            "autopilot.courseTimeConstant": round(max(form.time_constant, 0.0), 3),
            "autopilot.altitudeTimeConstant": round(max(self.ramp_time_constants["altitude"], 0.0), 3),
            "autopilot.headingRateForm": bool(self.heading_rate_form),
        }
        if self.heading_rate_form:
            # The heading-rate form's T = V/(g K) holds at the airspeed it was identified at.
            parameters["autopilot.courseReferenceAirspeed"] = round(self.trim_airspeed, 3)
        return parameters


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
        self.reads = [o for o in ("airspeed", "course", "altitude") + tuple(self.optional)]
        self._instantiated = False

    def close(self):
        self.slave.free()

    def _read(self) -> dict[str, float]:
        values = self.slave.get_many([self.names[o] for o in self.reads])
        return dict(zip(self.reads, (float(v) for v in values)))

    def fly(self, label: str, duration: float, command) -> Flight:
        """Trims (TRIM_TIME on the initial flight condition), then flies ``command(s, trim)`` for
        ``duration`` s (s = time since the trim ended). Raises IdentificationError when the plant
        refuses, does not trim or diverges."""
        s = self.slave
        try:
            if self._instantiated:
                s.reset()
                del s.log[:]
            s.initialize(self.parameters)
            self._instantiated = True
        except FMICallException as e:
            raise IdentificationError(f"{s.model_identifier} refused its parameters: {self._log(e)}") from None
        first = self._read()
        trim = {"airspeed": first["airspeed"], "course": first["course"], "altitude": first["altitude"]}
        n_trim = int(round(TRIM_TIME / self.step))
        n = n_trim + int(round(duration / self.step))
        t = np.empty(n)
        commands = {c: np.empty(n) for c in CHANNELS}
        outputs = {o: np.empty(n) for o in self.reads}
        for k in range(n):
            since = (k - n_trim) * self.step
            u = dict(trim) if k < n_trim else command(since, trim)
            try:
                s.set_many({self.names["command." + c]: u[c] for c in CHANNELS})
                s.step(self.step)
            except FMICallException as e:
                raise IdentificationError(f"{label}: the plant failed at t = {s.time:g} s: {self._log(e)}") from None
            y = self._read()
            t[k] = s.time
            for c in CHANNELS:
                commands[c][k] = u[c]
            for o in self.reads:
                outputs[o][k] = y[o]
            self._check(label, s.time, y, trim)
        flight = Flight(t=t, command=commands, output=outputs, t0=n_trim * self.step, trim=trim)
        flight.output["course"] = trim["course"] + np.unwrap(flight.output["course"] - trim["course"])
        self._check_trim(label, flight, trim)
        return flight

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

    def _check_trim(self, label, flight, trim):
        last = (flight.t > flight.t0 - 5.0) & (flight.t <= flight.t0 + 1e-9)
        for c in CHANNELS:
            y = flight.output[c][last]
            off = np.max(np.abs(wrap(y - trim[c]) if c == "course" else y - trim[c]))
            if off > TRIM_TOLERANCE[c]:
                shown = math.degrees(off) if c == "course" else off
                raise IdentificationError(
                    f"{label}: the plant does not trim: its {c} moved by {shown:.3g} {UNITS[c]} in the "
                    f"last 5 s of {TRIM_TIME:g} s on the commands that hold its initial flight condition")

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
    """When the channel first moved by ONSET of its step (or 5 x its trim-time wander), minus
    one sample: the delay before the plant answers at all, s after the step."""
    t, y = flight.t, flight.output[channel]
    before = (t > flight.t0 - 5.0) & (t <= flight.t0 + 1e-9)
    y0 = y[before][-1]
    threshold = max(ONSET * abs(du), 5.0 * float(np.max(np.abs(y[before] - y0))))
    moved = np.nonzero((t > flight.t0) & (np.abs(y - y0) > threshold))[0]
    if len(moved) == 0:
        raise IdentificationError(f"{channel} step: the plant's {channel} did not answer its command")
    return max(float(t[moved[0]] - flight.t0 - step), 0.0)


def delayed(flight: Flight, channel: str, latency: float, step: float) -> np.ndarray:
    """The command as it acts at the output times, ``latency`` late: the command of row k is held
    over the step that ends at t[k], i.e. acts on average at t[k] - step/2, so the hold of the
    experiment itself is not counted as lag."""
    return np.interp(flight.t - latency, flight.t - 0.5 * step, flight.command[channel])


def identify(path: str, name_map: dict[str, str], parameters: dict, step: float = 0.02,
             turn_rates=(0.04, 0.075, 0.1), step_duration: float = 40.0, ramp_duration: float = 40.0,
             progress=None) -> Identification:
    """Flies the experiments and fits them (see the module docstring)."""
    say = progress or (lambda _m: None)
    plant = Plant(path, name_map, parameters, step)
    try:
        sizes = {"airspeed": 2.0, "course": math.radians(20.0), "altitude": 5.0}
        flights, fits, onsets = {}, {}, {}
        for c in CHANNELS:
            say(f"{c} step")
            f = plant.fly(f"{c} step", step_duration, lambda s, trim, c=c: {**trim, c: trim[c] + sizes[c]})
            flights[c + " step"] = f
            y0 = f.output[c][f.t <= f.t0 + 1e-9][-1]
            fits[c] = fit_step(f.t, f.output[c], f.t0, sizes[c], y0, step)
            onsets[c] = onset(f, c, sizes[c], step)
        latency = min(onsets.values())

        ramps = {"airspeed": 0.1, "altitude": 0.5}  # m/s^2, m/s
        ramp_t = {}
        for c, rate in ramps.items():
            say(f"{c} ramp")
            f = plant.fly(f"{c} ramp", ramp_duration, lambda s, trim, c=c, rate=rate: {**trim, c: trim[c] + rate * s})
            flights[c + " ramp"] = f
            last = f.t > f.t0 + ramp_duration - 10.0
            lag = delayed(f, c, latency, step)[last] - f.output[c][last]
            ramp_t[c] = float(np.mean(lag)) / rate

        lag, chi_rate, psi_rate, turns = [], [], [], {}
        heading_known = True
        for w in turn_rates:
            say(f"turn at {w:g} rad/s")
            settle = max(20.0, 5.0 * fits["course"].time_constant + latency)
            f = plant.fly(f"turn at {w:g} rad/s", settle + 2.0 * math.pi / w,
                          lambda s, trim, w=w: {**trim, "course": trim["course"] + w * s})
            flights[f"turn {w:g}"] = f
            orbit = f.t > f.t0 + settle
            chi = f.output["course"]
            e = wrap(delayed(f, "course", latency, step) - chi)
            lag.append(e[orbit])
            chi_rate.append(np.gradient(chi, f.t)[orbit])
            psi = plant.heading(f)
            if psi is None:
                heading_known = False
            else:
                # A bank-proportional autopilot banks phi = K e and so turns the heading at
                # psi' = g tan(phi)/V_a: e = atan(V_a psi'/g)/K = T (g/V0) atan(V_a psi'/g) with
                # T = V0/(g K) at the trim airspeed V0 (= T psi' for small bank at V0).
                bank_rate = G / f.trim["airspeed"] * np.arctan(f.output["airspeed"] * np.gradient(psi, f.t) / G)
                psi_rate.append(bank_rate[orbit])
            turns[f"turn {w:g}"] = (f.t - f.t0, e, np.gradient(chi, f.t),
                                    None if psi is None else bank_rate)
        lag = np.concatenate(lag)
        forms = {}
        regressors = {"course": np.concatenate(chi_rate)}
        if heading_known:
            regressors["heading-rate"] = np.concatenate(psi_rate)
        for name, r in regressors.items():
            tau = float(r @ lag / (r @ r))
            forms[name] = CourseForm(name, tau, math.degrees(math.sqrt(np.mean((lag - tau * r) ** 2))))
        if not heading_known:
            forms["heading-rate"] = CourseForm("heading-rate", math.nan, math.nan)
        # Calm air: course and heading turn alike and the two forms cannot be told apart.
        calm = heading_known and float(np.max(np.abs(regressors["course"] - regressors["heading-rate"]))) < 1e-3
        heading_rate = (heading_known and not calm
                        and forms["heading-rate"].residual < 0.9 * forms["course"].residual)
        return Identification(latency=latency, steps=fits, onsets=onsets, ramp_time_constants=ramp_t,
                              course_forms=forms, heading_rate_form=heading_rate, calm=calm,
                              trim_airspeed=flights["course step"].trim["airspeed"],
                              flights=flights, step_sizes=sizes, turns=turns)
    finally:
        plant.close()


def report(result: Identification) -> str:
    lines = ["step responses, first order plus dead time  y' = (K u(t - theta) - y)/T:",
             f"  {'channel':9} {'gain K':>8} {'T (s)':>8} {'theta (s)':>10} {'answers after (s)':>18} {'residual':>14}"]
    for c in CHANNELS:
        f = result.steps[c]
        lines.append(f"  {c:9} {f.gain:8.3f} {f.time_constant:8.3f} {f.delay:10.3f} {result.onsets[c]:18.3f} "
                     f"{(math.degrees(f.residual) if c == 'course' else f.residual):10.4f} {UNITS[c]}")
    lines.append(f"latency (earliest answer of any channel): {result.latency:.3f} s")
    lines.append("steady lag behind ramps, over the rate, behind the delayed command:")
    for c, tau in result.ramp_time_constants.items():
        lines.append(f"  {c:9} T = {tau:.3f} s")
    lines.append("steady turns, course lag = T x course rate (course form) or T x (g/V0) atan(V_a psi'/g) (heading-rate form):")
    for form in result.course_forms.values():
        lines.append(f"  {form.name + ' form':18} T = {form.time_constant:.3f} s   residual {form.residual:.3f} deg")
    if result.calm:
        lines.append("  calm air: the two forms are the same here; give a wind (--plant environment.windEast=3) to tell them apart")
    if not result.calm:
        lines.append(f"  better: {'heading-rate' if result.heading_rate_form else 'course'} form")
    for c in ("airspeed", "altitude"):
        step_t, ramp_t = result.steps[c].time_constant, result.ramp_time_constants[c]
        if abs(step_t - ramp_t) > 0.3 * max(step_t, 0.1):
            lines.append(f"  note: {c} answers a step with T = {step_t:.2f} s but follows a ramp with {ramp_t:.2f} s "
                         "(not first order; integral action?): the controller leads steady rates, so it gets the ramp's")
    lines.append("controller parameters:")
    for name, value in result.controller_parameters().items():
        lines.append(f"  {name} = {str(value).lower() if isinstance(value, bool) else value}")
    return "\n".join(lines)


def plot(result: Identification, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for ax, c in zip(axes.flat, CHANNELS):
        f = result.flights[c + " step"]
        scale = math.degrees(1.0) if c == "course" else 1.0
        y0 = f.output[c][f.t <= f.t0 + 1e-9][-1]
        s = f.t - f.t0
        ax.plot(s, (f.output[c] - y0) * scale, label="plant")
        fit = result.steps[c]
        ax.plot(s, fit.response(f.t, f.t0, result.step_sizes[c]) * scale, "--",
                label=f"K={fit.gain:.2f}, T={fit.time_constant:.2f} s, theta={fit.delay:.2f} s")
        ax.plot(s, (f.command[c] - y0) * scale, ":", color="gray", label="command")
        ax.set_xlim(-2.0, s[-1])
        ax.set_title(f"{c} step")
        ax.set_xlabel("time after the step (s)")
        ax.set_ylabel(UNITS[c])
        ax.legend(fontsize=8)
    ax = axes.flat[3]
    course, heading = result.course_forms["course"], result.course_forms["heading-rate"]
    for key, (s, e, chi_rate, psi_rate) in result.turns.items():
        line, = ax.plot(s, np.degrees(e), label=f"{key} rad/s")
        ax.plot(s, np.degrees(course.time_constant * chi_rate), "--", color=line.get_color(), lw=0.8)
        if psi_rate is not None:
            ax.plot(s, np.degrees(heading.time_constant * psi_rate), ":", color=line.get_color(), lw=1.2)
    ax.plot([], [], "k--", lw=0.8, label=f"course form T chi': T={course.time_constant:.2f} s, rms {course.residual:.2f} deg")
    if math.isfinite(heading.time_constant):
        ax.plot([], [], "k:", label=f"heading-rate form T psi': T={heading.time_constant:.2f} s, rms {heading.residual:.2f} deg")
    ax.set_title("course lag in steady turns (behind the delayed command)")
    ax.set_xlabel("time after the turn began (s)")
    ax.set_ylabel("deg")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _assignment(text: str) -> tuple[str, str]:
    import argparse

    name, sep, value = text.partition("=")
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=VALUE")
    return name, value


def _rates(text: str) -> tuple[float, ...]:
    import argparse

    try:
        rates = tuple(float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of numbers") from None
    if not rates or not all(math.isfinite(r) and 0.005 <= r <= 0.5 for r in rates):
        raise argparse.ArgumentTypeError(f"{text!r}: each turn rate must be in [0.005, 0.5] rad/s")
    return rates


def _plant_value(slave_vars, name: str, text: str):
    """A plant parameter's value in its FMI type."""
    v = slave_vars[name]
    if v.type == "Boolean":
        if text.lower() not in ("true", "false", "1", "0"):
            raise ValueError(f"--plant {name}={text}: {name} is a Boolean (true or false)")
        return text.lower() in ("true", "1")
    if v.type == "String":
        return text
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"--plant {name}={text}: not a number") from None
    if v.type in ("Integer", "Enumeration"):
        if value != int(value):
            raise ValueError(f"--plant {name}={text}: {name} is an Integer")
        return int(value)
    if not math.isfinite(value):
        raise ValueError(f"--plant {name}={text}: not finite")
    return value


def main(argv=None) -> int:
    parser = _OneLineParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "UavPlant.fmu"),
                        help="the plant FMU (default: target/fmu/UavPlant.fmu)")
    parser.add_argument("--plant", type=_assignment, action="append", default=[], metavar="NAME=VALUE",
                        help="a plant parameter, e.g. link.latency=0.8, autopilot.kind=1, environment.windEast=3 (repeatable)")
    parser.add_argument("--map", type=_assignment, action="append", default=[], metavar="OURS=THEIRS",
                        help="the plant's name for one of ours (" + ", ".join(REQUIRED + OPTIONAL) + "); repeatable")
    parser.add_argument("--step", type=_number("positive"), default=0.02, help="communication step in s (default 0.02)")
    parser.add_argument("--turn-rates", type=_rates, default=(0.04, 0.075, 0.1), metavar="W1,W2,...",
                        help="turn rates of the steady turns, rad/s (default 0.04,0.075,0.1)")
    parser.add_argument("--step-duration", type=_number("positive"), default=40.0, help="s flown after each step (default 40)")
    parser.add_argument("--ramp-duration", type=_number("positive"), default=40.0, help="s of each ramp (default 40)")
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "identified_autopilot.json"),
                        help="parameter set to write (default out/identified_autopilot.json)")
    parser.add_argument("--plot", default=os.path.join(ROOT, "out", "identified_autopilot.png"),
                        help="plot of the fits (default out/identified_autopilot.png)")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.fmu):
        parser.error(f"{args.fmu} not found (build it: cargo run --release -p fmu-build)")
    if args.step > 0.5:
        parser.error(f"--step {args.step:g} is too coarse to see a latency (at most 0.5 s)")
    if args.step_duration < 10 * args.step or args.ramp_duration < 15.0:
        parser.error("--step-duration must be >= 10 steps and --ramp-duration >= 15 s")
    try:
        variables = Slave(args.fmu).variables
    except Exception as e:  # not an FMU, not FMI 2.0 CS, unreadable
        parser.exit(1, f"{parser.prog}: {args.fmu}: cannot read the FMU: {e}\n")
    name_map = dict(args.map)
    try:
        parameters = {}
        for name, text in args.plant:
            if name not in variables or variables[name].causality != "parameter":
                raise IdentificationError(f"--plant {name}=...: the plant has no parameter {name!r}")
            parameters[name] = _plant_value(variables, name, text)
    except (ValueError, IdentificationError) as e:
        parser.error(str(e))
    try:
        result = identify(args.fmu, name_map, parameters, args.step, args.turn_rates, args.step_duration,
                          args.ramp_duration, progress=lambda m: print(f"flying: {m}", file=sys.stderr))
    except IdentificationError as e:
        parser.exit(1, f"{parser.prog}: {e}\n")
    print(report(result))
    for path in (args.out, args.plot):
        if os.path.dirname(path):
            os.makedirs(os.path.dirname(path), exist_ok=True)
    plant_desc = ", ".join(f"{k}={v}" for k, v in parameters.items()) or "its defaults"
    write_parameter_set(args.out, ParameterSet(
        comment=f"identified by examples/identify_autopilot.py from {os.path.basename(args.fmu)} with {plant_desc}",
        controller=result.controller_parameters(), plant=parameters))
    plot(result, args.plot)
    print(f"wrote {args.out} and {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
