#!/usr/bin/env python3
"""Identify a plant FMU's autopilot: latency, channel lags and limits, as TrackingController parameters.

Takes any FMI 2.0 Co-Simulation plant with airspeed, course and altitude commands (names mapped
like ``connect_by_name``'s ``name_map``, ``--map OURS=THEIRS``) and flies it through fmpy
(uav_track.master). Every experiment starts from a fresh instance held on the commands of its
initial flight condition until it has **settled** (airspeed, course and altitude each within a
tolerance over a 10 s window; at most 300 s, else refused naming the channel); the time it took
is reported. Then (identify/experiments.py flies, identify/fits.py fits):

* **limits**: a small and a big step on airspeed (2 m/s and 25 % of the trim airspeed V0) and
  altitude (5 and 60 m); for the course, two 30 s probes with the command held 90 and 150 deg
  ahead of the measured course (a step's error would shrink while a lagged bank builds up). A
  loop whose rate held 5 s (course: steady rate, or bank) does not grow with the step is pinned
  at a limit -- the largest acceleration, turn rate (with a roll output: the bank limit and roll
  rate) and climb rate the aircraft *with its autopilot* flies. A small step that itself
  reaches the limit is flown again at a third of its size;
* per channel a first-order-plus-dead-time fit of the small step y' = (K u(t - theta) - y)/T,
  and for the course a **second-order, bank-limited** loop fitted to the small step and both
  probes (bank phi' = (clip(K e, +-bank limit) - phi)/bank lag, psi' = (g/V0) tan phi, K = V0/(g T),
  with the wind triangle; reported: its steady-turn lag is the T below);
* the **latency** (TrackingController ``link.latency``): the earliest time any channel leaves
  the trend it had while settling after its small step;
* ramps of airspeed and altitude at half the limit found (or half the most seen), and steady
  turns at 30, 50 and 65 % of the turn-rate limit, and of the rate whose lag would be 90 deg
  (``--turn-rates`` overrides), each long enough
  for the lag to settle (5 x the step's T), in the wind the plant parameters give. A first-order
  channel lags a ramp of rate r by T r behind the delayed command, and that steady lag is what
  the controller leads (``autopilot.*TimeConstant``; docs/autopilot-compensation.md (C5)/(C6)).
  An experiment that **did not reach a steady state** (its lag still changing, its course falling
  behind the turn, its bank at the limit) is left out, and the report says so. For the course,
  two forms are fitted to the turns kept: the course form (lag = T chi') and the heading-rate form
  of a general-aviation autopilot that banks on the course error (lag = bank/K =
  T (g/V0) atan(V_a psi'/g)); the better one is used (``autopilot.headingRateForm``, with
  ``autopilot.courseReferenceAirspeed`` = V0).

Last, the **altitude outer loop** (``autopilot.altitudeIntegralGain``, (C13);
identify/altitude_loop.py): a steady turn at the orbit's rate (the base set's ground speed over
its radius) with constant airspeed and altitude commands measures what the altitude hold does by
itself; where it wanders by more than 2 m, integral gains k_I are tried with the loop closed
around the aircraft (a 5 m step no worse damped than the aircraft's own, and the same turn's
wander cut to 70 %), the first that passes written (``--drift-duration 0``: not flown).
Then the **airspeed-to-altitude coupling** (``autopilot.airspeedToAltitude*``, (C14);
identify/coupling.py): in the same turn, the airspeed command and then the altitude command
swung at the orbit's rate and at half of it; a band-pass fitted to how the altitude answers the
one against the other, where it answers by 1 m per m/s or more (``--no-coupling``: not flown).
Both are written only if the controller, flown with them on the identified set, tracks better
(largest error after two orbits at most 0.9 x the flight without).

A fit whose residual says it does not describe the plant (steady-turn residual above 30 % of the
lag and 2 deg; a ramp lag that scatters by more than 30 %) is refused: one line, exit 1. Values
are written only inside the controller's declared ranges (read from ``--controller``'s model
description): a time constant above the maximum is clipped to it with a note (a smaller lead is
the safe side). What the aircraft can do becomes the design model's envelope and airframe
(identify/write.py: bank limit -> ``envelope.maxRoll``, roll rate ->
``envelope.maxRollRate``, climb-rate limit -> ``envelope.maxFlightPathAngle`` at V0,
acceleration limit -> ``airframe.maxThrust`` via the airframe's mass and drag, only reported unless
``--thrust-limit``: held to it the design model saturates on the JSBSim aircraft), each at 80 % of
the limit and only where tighter than the base set (``--params FILE``: an aircraft's parameter
set, whose plant section is also flown; else the controller's declared defaults). The set is
then tried on the controller (its fmi2ExitInitializationMode, in the plant's wind, must pass; a
tightened envelope it refuses is dropped with a note, a set it still refuses is not written).

Prints the fits and the controller parameters, writes them as a parameter set (uav_track.parameter_sets,
``ParameterSet``: the controller section, and the plant parameters flown) that
``uav-track fly --params FILE`` and ``connect_by_name`` accept, and plots the fits.

A plant that does not settle, diverges or lacks a named variable gets one line and exit status 1;
bad arguments one line and status 2. Run through ``scripts/identify-autopilot.sh``.
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass, field

import numpy as np

from uav_track.arguments import OneLineParser, assignment, number
from uav_track.identify import write as writing
from uav_track.identify.altitude_loop import (DRIFT_DURATION, GAIN_NAME, AltitudeLoop, confirm, controller_trial,
                                              identify_loop)
from uav_track.identify import coupling as cross
from uav_track.identify.report import plot, report
from uav_track.identify.experiments import (CHANNELS, G, OPTIONAL, REQUIRED, UNITS, Flight, IdentificationError,  # noqa: F401
                                  Plant, delayed, rate, shown, steady_ramp, steady_turn, wrap)
from uav_track.identify.fits import (CourseForm, FirstOrderFit, Limit, SecondOrderFit,   # noqa: F401
                           course_limit, fit_course_forms, fit_second_order, fit_step, limit, onset)
from uav_track.master import Slave
from uav_track.parameter_sets import ParameterSet, ParameterSetError, read_parameter_set, write_parameter_set
from uav_track.paths import ROOT

SMALL = {"airspeed": 2.0, "course": math.radians(20.0), "altitude": 5.0}
STEP_CAP = 300.0  # s: a step response is flown until it has settled, at most this long
TURN_FRACTIONS = (0.3, 0.5, 0.65)  # of the turn-rate limit
RAMP_FRACTION = 0.5  # of the acceleration / climb-rate limit
RAMP_TOLERANCE = {"airspeed": 0.05, "altitude": 0.2}
REFUSE_SHARE = 0.3  # a fit leaving more than this share of the lag unexplained is refused
REFUSE_FLOOR = {"course": 2.0, "airspeed": 0.1, "altitude": 0.5}  # deg, m/s, m: ... and more than this


HELD_COURSE_ERRORS = (math.radians(90.0), math.radians(150.0))  # the course probes


def big_steps(v0: float) -> dict[str, float]:
    return {"airspeed": max(2.5 * SMALL["airspeed"], 0.25 * v0), "altitude": 60.0}


@dataclass
class Identification:
    latency: float
    steps: dict[str, FirstOrderFit]
    onsets: dict[str, float]
    ramp_time_constants: dict[str, float | None]
    course_forms: dict[str, CourseForm]
    heading_rate_form: bool
    calm: bool
    trim_airspeed: float  # V0, m/s: the airspeed the heading-rate form's T holds at
    limits: dict[str, Limit] = field(default_factory=dict)
    second_order: SecondOrderFit | None = None
    settle_times: list[float] = field(default_factory=list)
    dropped: list[str] = field(default_factory=list)  # experiments left out, with why
    ramp_rates: dict[str, float] = field(default_factory=dict)
    turn_rates: tuple = ()
    wind: tuple = (0.0, 0.0)  # the mean wind.north/east the plant reported (0 without those outputs)
    flights: dict[str, Flight] = field(default_factory=dict)
    step_sizes: dict[str, float] = field(default_factory=dict)
    #: per turn kept: (time since the turn began, course lag, course rate, heading rate or None)
    turns: dict[str, tuple] = field(default_factory=dict)
    altitude_loop: AltitudeLoop | None = None  # the drift in the orbit's turn and the (C13) gain
    coupling: "cross.Coupling | None" = None  # the airspeed command's effect on the altitude (C14)

    def controller_parameters(self, declared: "writing.Declared | None" = None, notes: list | None = None,
                              ell: float = 0.1) -> dict:
        """The lag parameters, inside the controller's declared ranges when ``declared`` is given
        (a clipped value gets a note). ``ell``: the controller's observer gain.

        A channel with integral action has no steady lag behind a ramp (its ramp T is ~0, or
        its ramp never settled), and the lead is left at 0 -- unless its step is so slow that
        the observer loop cannot damp it unled: with a lag T in the loop, s (T s + 1) + ell = 0
        has zeta = 1/(2 sqrt(ell T)) (docs/autopilot-compensation.md (C10)), underdamped for ell T > 1/4 (a 20 s
        throttle: zeta 0.35, the along-track limit cycle of issue 17). Such a channel is told
        its step's T, with a note."""
        notes = [] if notes is None else notes
        clip = (lambda n, v: declared.clip(n, v, notes)) if declared else (lambda n, v: v)
        form = self.course_forms.get("heading-rate" if self.heading_rate_form else "course")
        values = {"link.latency": self.latency}
        for c in ("airspeed", "altitude"):
            ramp, step = self.ramp_time_constants.get(c), self.steps[c].time_constant
            if (ramp is None or ramp < 0.5 * step) and ell * step > 0.25:
                notes.append(f"autopilot.{c}TimeConstant: the step's T = {step:.3g} s, not the ramp's "
                             f"{'(left out)' if ramp is None else f'{ramp:.3g} s'}: ell T = {ell * step:.2g} > 1/4, "
                             "unled the observer loop would be underdamped")
                values[f"autopilot.{c}TimeConstant"] = step
            elif ramp is not None:
                values[f"autopilot.{c}TimeConstant"] = max(ramp, 0.0)
        if form is not None and math.isfinite(form.time_constant):
            values["autopilot.courseTimeConstant"] = max(form.time_constant, 0.0)
        if self.altitude_loop is not None and self.altitude_loop.integral_gain > 0.0:
            values[GAIN_NAME] = self.altitude_loop.integral_gain
        parameters = {name: round(clip(name, v), 3) for name, v in values.items()}
        order = ["link.latency", "autopilot.airspeedTimeConstant", "autopilot.courseTimeConstant",
                 "autopilot.altitudeTimeConstant", GAIN_NAME]
        parameters = {n: parameters[n] for n in order if n in parameters}
        if form is not None:
            parameters["autopilot.headingRateForm"] = bool(self.heading_rate_form)
        if self.heading_rate_form:
            # The heading-rate form's T = V/(g K) holds at the airspeed it was identified at.
            parameters["autopilot.courseReferenceAirspeed"] = round(clip("autopilot.courseReferenceAirspeed", self.trim_airspeed), 3)
        return parameters


def refuse_poor_turn_fit(best: CourseForm) -> None:
    """Raises IdentificationError when the steady-turn fit leaves more than REFUSE_SHARE of the
    lag (and REFUSE_FLOOR) unexplained: a lag proportional to the turn rate does not describe
    the course loop, and its T must not be written."""
    if best.residual > max(REFUSE_FLOOR["course"], REFUSE_SHARE * best.lag_rms):
        raise IdentificationError(
            f"steady turns: the best fit ({best.name} form, T = {best.time_constant:.3g} s) leaves "
            f"{best.residual:.3g} deg of a {best.lag_rms:.3g} deg lag unexplained: a lag does not describe "
            "this course loop; nothing written")


def _step_command(c, du):
    return lambda s, trim, y: {**trim, c: trim[c] + du}


def _held_course_error(e):
    """The course probe: a command held ``e`` ahead of the measured course, so that the loop's
    course error stays at ``e`` (a step would shrink while a lagged bank builds up) and a
    bank-limited loop turns at its largest rate for as long as the probe lasts."""
    return lambda s, trim, y: {**trim, "course": y["course"] + e}


def identify(path: str, name_map: dict[str, str], parameters: dict, step: float = 0.02,
             turn_rates=None, step_duration: float = 40.0, ramp_duration: float = 40.0,
             progress=None, orbit_rate: float | None = None, largest_gain: float = 10.0,
             drift_duration: float = DRIFT_DURATION, coupling: bool = True) -> Identification:
    """Flies the experiments and fits them (see the module docstring). ``orbit_rate`` (rad/s):
    the turn rate of the altitude-drift experiment (uav_track.identify.altitude_loop) and of the
    airspeed-to-altitude coupling's (uav_track.identify.coupling; flown with ``coupling``); None:
    neither flown. ``largest_gain``: the controller's largest altitudeIntegralGain."""
    say = progress or (lambda _m: None)
    plant = Plant(path, name_map, parameters, step)
    try:
        flights, fits, onsets, limits, dropped = {}, {}, {}, {}, []
        sizes = dict(SMALL)

        def fly_step(c, du, label):
            say(label)
            f = plant.fly(label, _step_command(c, du), step_duration, until_settled=STEP_CAP)
            flights[label] = f
            return f

        small = {c: fly_step(c, sizes[c], f"{c} step") for c in CHANNELS}
        v0 = small["course"].settled["airspeed"]
        say(f"settled after {plant.settle_times[0]:.1f} s")
        big = big_steps(v0)
        held = {}
        for e in HELD_COURSE_ERRORS:
            label = f"course held {math.degrees(e):.0f} deg ahead"
            say(label)
            held[e] = flights[label] = plant.fly(label, _held_course_error(e), 30.0)
        limits["course"] = course = course_limit(held, plant.heading)
        for _ in range(2):  # a course step that turns at the limit shows the limit, not the loop
            peak = float(np.max(np.abs(rate(small["course"], "course")[small["course"].after()])))
            if not (course.saturated and peak > 0.8 * course.value):
                break
            dropped.append(f"course step of {shown('course', sizes['course']):.3g} deg: it turned at "
                           f"{math.degrees(peak):.3g} deg/s, at the limit; flown again at a third")
            sizes["course"] /= 3.0
            small["course"] = fly_step("course", sizes["course"], "course step")
        for c in ("airspeed", "altitude"):
            fb = fly_step(c, big[c], f"{c} big step")
            found = limit(c, small[c], fb, big[c] / sizes[c])
            for _ in range(2):  # a small step at the limit shows the limit, not the loop: smaller
                if not (found.saturated and found.small_peak > 0.8 * found.big_peak):
                    break
                dropped.append(f"{c} step of {shown(c, sizes[c]):.3g} {UNITS[c]}: its rate reached the limit "
                               f"({shown(c, found.small_peak):.3g} {UNITS[c]}/s); flown again at a third")
                sizes[c] /= 3.0
                small[c] = fly_step(c, sizes[c], f"{c} step")
                found = limit(c, small[c], fb, big[c] / sizes[c])
            limits[c] = found
        for c in CHANNELS:
            f = small[c]
            y0 = f.output[c][f.t <= f.t0 + 1e-9][-1]
            fits[c] = fit_step(f.t, f.output[c], f.t0, sizes[c], y0, step)
            onsets[c] = onset(f, c, sizes[c], step)
        latency = min(onsets.values())

        bank_limit = (course.bank if course.bank is not None
                      else math.atan(v0 * course.value / G)) if course.saturated else 0.5 * math.pi - 1e-3
        say("second-order course fit")
        second = fit_second_order([small["course"], *held.values()], onsets["course"], v0, bank_limit,
                                  plant.heading)

        ramp_t, ramp_rates = {}, {}
        for c in ("airspeed", "altitude"):
            lag_time = fits[c].time_constant + fits[c].delay
            duration = min(max(ramp_duration, 5.0 * lag_time + 10.0), STEP_CAP)
            usable = RAMP_FRACTION * limits[c].value
            span = 0.2 * v0 if c == "airspeed" else 100.0  # at most this far from the trim
            r = min(usable, span / duration)
            ramp_rates[c] = r
            label = f"{c} ramp at {r:.3g} {'m/s^2' if c == 'airspeed' else 'm/s'}"
            say(label)
            f = plant.fly(label, lambda s, trim, y, c=c, r=r: {**trim, c: trim[c] + r * s}, duration)
            flights[c + " ramp"] = f
            last = f.t > f.t0 + duration - min(20.0, 0.5 * duration)
            lag = delayed(f, c, latency, step)[last] - f.output[c][last]
            why = steady_ramp(lag, f.t[last], RAMP_TOLERANCE[c])
            if why is not None:
                dropped.append(f"{label}: {why}: left out (no steady lag to lead)")
                ramp_t[c] = None
                continue
            scatter = float(np.std(lag))
            if scatter > max(REFUSE_FLOOR[c], REFUSE_SHARE * abs(float(np.mean(lag)))):
                raise IdentificationError(
                    f"{label}: the lag behind the ramp scatters by {scatter:.3g} {UNITS[c]} about its mean "
                    f"{float(np.mean(lag)):.3g}: a first-order lag does not describe the {c} loop; nothing written")
            ramp_t[c] = float(np.mean(lag)) / r

        w_limit = course.value if course.saturated else min(course.value, G * math.tan(math.radians(45.0)) / v0)
        # ... and the lag the turns take within 90 deg x the fraction (the controller limits its
        # course lead to +-90 deg, and beyond it the autopilot's wrapped error turns the other way).
        w_limit = min(w_limit, 0.5 * math.pi / (fits["course"].time_constant + fits["course"].delay + second.bank_lag))
        rates = tuple(turn_rates) if turn_rates else tuple(round(k * w_limit, 4) for k in TURN_FRACTIONS)
        lag, chi_rate, psi_rate, turns = [], [], [], {}
        heading_known = True
        for w in rates:
            label = f"turn at {w:g} rad/s"
            say(label)
            settle = max(20.0, 5.0 * (fits["course"].time_constant + second.bank_lag) + latency)
            circle = min(2.0 * math.pi / w, 120.0)
            f = plant.fly(label, lambda s, trim, y, w=w: {**trim, "course": trim["course"] + w * s}, settle + circle)
            flights[f"turn {w:g}"] = f
            orbit = f.t > f.t0 + settle
            chi = f.output["course"]
            e = wrap(delayed(f, "course", latency, step) - chi)
            why = steady_turn(f, orbit, w, e[orbit], bank_limit if course.saturated else None)
            if why is not None:
                dropped.append(f"{label}: {why}: left out")
                continue
            lag.append(e[orbit])
            chi_rate.append(np.gradient(chi, f.t)[orbit])
            psi = plant.heading(f)
            if psi is None:
                heading_known = False
                bank_rate = None
            else:
                # A bank-proportional autopilot banks phi = K e and so turns the heading at
                # psi' = g tan(phi)/V_a: e = atan(V_a psi'/g)/K = T (g/V0) atan(V_a psi'/g) with
                # T = V0/(g K) at the trim airspeed V0 (= T psi' for small bank at V0).
                bank_rate = G / v0 * np.arctan(f.output["airspeed"] * np.gradient(psi, f.t) / G)
                psi_rate.append(bank_rate[orbit])
            turns[f"turn {w:g}"] = (f.t - f.t0, e, np.gradient(chi, f.t), bank_rate)
        forms, calm, heading_rate = {}, False, False
        if lag:
            lag = np.concatenate(lag)
            regressors = {"course": np.concatenate(chi_rate)}
            if heading_known:
                regressors["heading-rate"] = np.concatenate(psi_rate)
            forms = fit_course_forms(lag, regressors)
            if not heading_known:
                forms["heading-rate"] = CourseForm("heading-rate", math.nan, math.nan, math.nan)
            # Calm air: course and heading turn alike and the two forms cannot be told apart.
            calm = heading_known and float(np.max(np.abs(regressors["course"] - regressors["heading-rate"]))) < 1e-3
            heading_rate = (heading_known and not calm
                            and forms["heading-rate"].residual < 0.9 * forms["course"].residual)
            refuse_poor_turn_fit(forms["heading-rate" if heading_rate else "course"])
        else:
            dropped.append("no steady turn left: no course lead written")
        loop = found_coupling = None
        if orbit_rate is not None:
            chosen = forms.get("heading-rate" if heading_rate else "course")
            lead = (chosen.time_constant if chosen is not None and math.isfinite(chosen.time_constant)
                    else fits["course"].time_constant) + latency
            if drift_duration > 0:
                loop = identify_loop(plant, fits["altitude"], lead, orbit_rate, largest_gain, say, drift_duration)
            if coupling:
                found_coupling = cross.identify_coupling(plant, orbit_rate, lead, say)
        return Identification(latency=latency, steps=fits, onsets=onsets, ramp_time_constants=ramp_t,
                              course_forms=forms, heading_rate_form=heading_rate, calm=calm,
                              trim_airspeed=v0, limits=limits, second_order=second,
                              settle_times=list(plant.settle_times), dropped=dropped, ramp_rates=ramp_rates,
                              turn_rates=rates, flights=flights, step_sizes=sizes, turns=turns, altitude_loop=loop, coupling=found_coupling,
                              wind=tuple(float(np.mean(small["course"].output.get(f"wind.{a}", [0.0])))
                                         for a in ("north", "east")))
    finally:
        plant.close()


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


def written_set(result: Identification, declared: "writing.Declared", base: ParameterSet, notes: list,
                write_thrust: bool = False) -> dict:
    """The controller section to write: the base's, with the identified lags (clipped into the
    declared ranges) and the envelope/airframe limits (only where tighter) on top."""
    ell = float(base.controller.get("ell", declared.start("ell")))
    lags = result.controller_parameters(declared, notes, ell)
    limits = writing.envelope(result.limits, result.trim_airspeed, base.controller, declared, notes, write_thrust)
    for name, (value, why) in limits.items():
        notes.append(f"{name} = {value:g}: {why}")
    return {**base.controller, **lags, **{n: v for n, (v, _) in limits.items()}}, lags, limits


def main(argv=None, prog=None) -> int:
    parser = OneLineParser(prog=prog, description=__doc__.split("\n")[0])
    parser.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "UavPlant.fmu"),
                        help="the plant FMU (default: target/fmu/UavPlant.fmu)")
    parser.add_argument("--plant", type=assignment, action="append", default=[], metavar="NAME=VALUE",
                        help="a plant parameter, e.g. link.latency=0.8, autopilot.kind=1, environment.windEast=3 (repeatable)")
    parser.add_argument("--map", type=assignment, action="append", default=[], metavar="OURS=THEIRS",
                        help="the plant's name for one of ours (" + ", ".join(REQUIRED + OPTIONAL) + "); repeatable")
    parser.add_argument("--params", metavar="FILE", default=None,
                        help="an aircraft's parameter set to start from: its plant section is flown (--plant wins), "
                             "its controller section is the base the identified values are written over (the limits "
                             "only where tighter than its envelope/airframe)")
    parser.add_argument("--controller", default=os.path.join(ROOT, "target", "fmu", "TrackingController.fmu"),
                        help="the controller FMU whose declared ranges bound the values and that must accept the set "
                             "(default: target/fmu/TrackingController.fmu)")
    parser.add_argument("--thrust-limit", action="store_true",
                        help="also write airframe.maxThrust from the acceleration limit (reported otherwise: a design "
                             "model held to the aircraft's own acceleration saturates on the JSBSim aircraft)")
    parser.add_argument("--step", type=number("positive"), default=0.02, help="communication step in s (default 0.02)")
    parser.add_argument("--turn-rates", type=_rates, default=None, metavar="W1,W2,...",
                        help="turn rates of the steady turns, rad/s (default: 30, 50, 65 %% of the turn-rate limit found)")
    parser.add_argument("--step-duration", type=number("positive"), default=40.0,
                        help="s flown at least after each step (on until settled, at most 300 s; default 40)")
    parser.add_argument("--ramp-duration", type=number("positive"), default=40.0,
                        help="s of each ramp at least (longer for a slow channel: 5 x its T; default 40)")
    parser.add_argument("--drift-duration", type=number("nonnegative"), default=DRIFT_DURATION,
                        help="s of the steady turn at the orbit's rate that measures the altitude hold's drift and "
                             f"sizes {GAIN_NAME} (default {DRIFT_DURATION:g}; 0: not flown, no outer loop)")
    parser.add_argument("--no-coupling", action="store_true",
                        help="do not fly the airspeed-to-altitude coupling's sines in the orbit's turn (nor write "
                             "autopilot.airspeedToAltitude*)")
    parser.add_argument("--out", default=os.path.join(ROOT, "out", "identified_autopilot.json"),
                        help="parameter set to write (default out/identified_autopilot.json)")
    parser.add_argument("--plot", default=os.path.join(ROOT, "out", "identified_autopilot.png"),
                        help="plot of the fits (default out/identified_autopilot.png)")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.fmu):
        parser.error(f"{args.fmu} not found (build it: cargo run --release -p fmu-build)")
    if not os.path.isfile(args.controller):
        parser.error(f"--controller {args.controller} not found (build it: cargo run --release -p fmu-build)")
    if args.step > 0.5:
        parser.error(f"--step {args.step:g} is too coarse to see a latency (at most 0.5 s)")
    if args.step_duration < 10 * args.step or args.ramp_duration < 15.0:
        parser.error("--step-duration must be >= 10 steps and --ramp-duration >= 15 s")
    try:
        base = read_parameter_set(args.params) if args.params else ParameterSet()
    except ParameterSetError as e:
        parser.error(str(e))
    try:
        variables = Slave(args.fmu).variables
        declared = writing.Declared(args.controller)
    except Exception as e:  # not an FMU, not FMI 2.0 CS, unreadable
        parser.exit(1, f"{parser.prog}: cannot read the FMU: {e}\n")
    name_map = dict(args.map)
    try:
        parameters = dict(base.plant)
        for name, text in args.plant:
            if name not in variables or variables[name].causality != "parameter":
                raise IdentificationError(f"--plant {name}=...: the plant has no parameter {name!r}")
            parameters[name] = _plant_value(variables, name, text)
        unknown = [n for n in base.controller if n not in declared.variables]
        if unknown:
            raise IdentificationError(f"--params {args.params}: the controller has no parameter {unknown[0]!r}")
    except (ValueError, IdentificationError) as e:
        parser.error(str(e))
    try:
        orbit = {n: float(base.controller.get(n, declared.start(n)))
                 for n in ("trajectory.groundSpeed", "trajectory.radius")}
        result = identify(args.fmu, name_map, parameters, args.step, args.turn_rates, args.step_duration,
                          args.ramp_duration, progress=lambda m: print(f"flying: {m}", file=sys.stderr),
                          orbit_rate=(orbit["trajectory.groundSpeed"] / orbit["trajectory.radius"]
                                      if args.drift_duration > 0 or not args.no_coupling else None),
                          largest_gain=declared.largest(GAIN_NAME), drift_duration=args.drift_duration,
                          coupling=not args.no_coupling)
        notes = []
        controller, lags, limits = written_set(result, declared, base, notes, args.thrust_limit)
        wind = result.wind
        loop, coupling = result.altitude_loop, result.coupling
        orbit_period = 2.0 * math.pi * orbit["trajectory.radius"] / orbit["trajectory.groundSpeed"]

        def trial():  # on the set as written so far
            return controller_trial(args.fmu, args.controller, name_map, parameters, dict(controller),
                                    2.0 * orbit_period, 4.0 * orbit_period)

        if loop is not None and loop.candidate > 0.0:
            confirm(loop, trial(), lambda m: print(f"flying: {m}", file=sys.stderr))
            if loop.integral_gain > 0.0:
                controller[GAIN_NAME] = lags[GAIN_NAME] = round(declared.clip(GAIN_NAME, loop.integral_gain, notes), 3)
        if coupling is not None and coupling.candidate:
            cross.confirm(coupling, trial(), lambda m: print(f"flying: {m}", file=sys.stderr))
            for name, value in coupling.written.items():
                controller[name] = lags[name] = round(declared.clip(name, value, notes), 4)
        refused = writing.try_on_controller(args.controller, controller, wind)
        if refused is not None and limits:
            # The tighter envelope makes the base's trajectory infeasible: keep the base's.
            notes.append(f"the controller refused the tightened envelope ({refused}); the base's envelope is written instead")
            controller = {**base.controller, **lags}
            refused = writing.try_on_controller(args.controller, controller, wind)
        if refused is not None:
            if writing.try_on_controller(args.controller, dict(base.controller), wind) is None:
                raise IdentificationError(f"the controller refuses the identified parameters: {refused}")
            notes.append(f"the controller refuses the base parameters themselves here ({refused}): give the "
                         "aircraft's parameter set with --params (its airframe, envelope and orbit)")
    except IdentificationError as e:
        parser.exit(1, f"{parser.prog}: {e}\n")
    print(report(result, {n: controller[n] for n in controller if n not in base.controller
                          or controller[n] != base.controller[n]}, notes))
    for path in (args.out, args.plot):
        if os.path.dirname(path):
            os.makedirs(os.path.dirname(path), exist_ok=True)
    plant_desc = ", ".join(f"{k}={v}" for k, v in parameters.items()) or "its defaults"
    write_parameter_set(args.out, ParameterSet(
        comment=f"identified by uav-track identify from {os.path.basename(args.fmu)} with {plant_desc}"
                + (f" over {args.params}" if args.params else ""),
        controller=controller, plant=parameters))
    plot(result, args.plot)
    print(f"wrote {args.out} and {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
