#!/usr/bin/env python3
"""Issue 17's table on real aircraft: TrackingController.fmu flying JsbsimPlant.fmu (JSBSim's c172x
under c172ap.xml, the c310 under c310ap.xml) through the fmpy master of uav_track.master.

For each aircraft, each wind (calm; 5 m/s from the west = environment.windEast 5) and each way of
telling the controller about the autopilot (``untold``: the controller's defaults plus the
aircraft's parameter set scenarios/jsbsim_<aircraft>.json; ``estimateLag``: the same plus
``autopilot.estimateLag = true``), flies --duration s at a --step s communication step and prints
the max and RMS of the controller's ``error.tracking`` after the judging time (the c172x: 300 s,
the issue's; the others: two orbit periods 4 pi R / V_g).

    .venv/bin/python examples/real_aircraft.py                      # the whole table (8 flights)
    .venv/bin/python examples/real_aircraft.py --aircraft c310 --wind 5 --mode estimateLag
    .venv/bin/python examples/real_aircraft.py --no-wind-correction  # course as heading setpoint
    .venv/bin/python examples/real_aircraft.py --aircraft c172x --told out/identified_autopilot.json

``--told FILE`` adds a row ``told``: the controller values of a parameter set (e.g. what
scripts/identify-autopilot.sh wrote) on top of the aircraft's set.

Needs target/fmu/TrackingController.fmu and target/fmu/JsbsimPlant.fmu (cargo run --release
-p fmu-build writes both).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time as wallclock

import numpy as np

from uav_track.master import connect_by_name
from uav_track.parameter_sets import ParameterSet, ParameterSetError, read_parameter_set, scenario_file

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
AIRCRAFT = ("c172x", "c310")
MODES = {"untold": {}, "estimateLag": {"autopilot.estimateLag": True}}
JUDGE_AFTER = {"c172x": 300.0}  # the figure; others: two orbit periods
FAST = 30.0  # s: the breakdown's "fast vertical" part has periods shorter than this


def parameter_file(aircraft: str) -> str:
    return scenario_file(f"jsbsim_{aircraft}")


def judging_time(aircraft: str, controller: dict) -> float:
    if aircraft in JUDGE_AFTER:
        return JUDGE_AFTER[aircraft]
    return 4 * math.pi * float(controller["trajectory.radius"]) / float(controller["trajectory.groundSpeed"])


def fly(aircraft, wind_east, mode, duration=600.0, step=0.2, fmu_dir=None, wind_correction=True, told=None):
    """One flight; returns (max, RMS) of error.tracking after the judging time, the time, the
    fraction of steps with the design model saturated, and the result. Mode ``told``: the
    controller values of the parameter set `told` on top of the aircraft's."""
    fmu_dir = fmu_dir or os.path.join(ROOT, "target", "fmu")
    parameters = read_parameter_set(parameter_file(aircraft))
    plant = {**parameters.plant, "environment.windEast": float(wind_east),
             "autopilot.windCorrection": bool(wind_correction)}
    extra = dict(told.controller) if mode == "told" else MODES[mode]
    controller = {**parameters.controller, **extra}
    if mode == "told":
        plant.update(told.plant)
    result = connect_by_name(
        os.path.join(fmu_dir, "JsbsimPlant.fmu"), os.path.join(fmu_dir, "TrackingController.fmu"),
        step=step, duration=duration, plant_start=plant, controller_start=controller,
        plant_signals=["position.north", "position.east", "position.down", "altitude", "airspeed", "course",
                       "velocity.north", "velocity.east", "velocity.down", "wind.north", "wind.east"],
        controller_signals=["error.tracking", "error.observer", "saturated", "command.airspeed",
                            "reference.north", "reference.east", "reference.down",
                            "model.airspeed", "model.flightPathAngle", "model.heading"],
    )
    after = judging_time(aircraft, controller)
    judged = result.time >= after - 1e-9
    error = result.controller["error.tracking"][judged]
    saturated = float(np.mean(result.controller["saturated"][judged].astype(float)))
    return float(error.max()), float(np.sqrt(np.mean(error**2))), after, saturated, result


class _OneLineParser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _positive(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number > 0")
    return value


def _wind(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and abs(value) <= 20.0):
        raise argparse.ArgumentTypeError(f"{text!r} must be a wind speed within +-20 m/s")
    return value


def breakdown(result, after, ell):
    """Where the error comes from after `after` s: max |.| of the along-track, cross-track and
    vertical parts of eta - eta_d, and Theorem 1's bound N/ell with N the largest velocity error
    of the aircraft against the design model's commanded f1 + w_c (the autopilot's tracking
    error, Assumption 1), beside the largest observer error |eta - eta_hat| it bounds."""
    t = result.time
    later = t >= after - 1e-9
    p, c = result.plant, result.controller
    eta = np.column_stack([p["position.north"], p["position.east"], p["position.down"]])
    ref = np.column_stack([c["reference.north"], c["reference.east"], c["reference.down"]])
    along_dir = np.gradient(ref[:, :2], t, axis=0)
    along_dir /= np.linalg.norm(along_dir, axis=1)[:, None]
    e = eta - ref
    along = np.abs((e[:, :2] * along_dir).sum(axis=1))
    cross = np.abs(e[:, 0] * -along_dir[:, 1] + e[:, 1] * along_dir[:, 0])
    v, gam, psi = c["model.airspeed"], c["model.flightPathAngle"], c["model.heading"]
    f1_w = np.column_stack([v * np.cos(psi) * np.cos(gam) + p["wind.north"],
                            v * np.sin(psi) * np.cos(gam) + p["wind.east"], -v * np.sin(gam)])
    velocity = np.column_stack([p[f"velocity.{a}"] for a in ("north", "east", "down")])
    n = np.linalg.norm(velocity - f1_w, axis=1)
    # The vertical error's fast part (periods under FAST s, e.g. an altitude loop's limit cycle):
    # its spectrum above 1/FAST Hz, back in time, peak to peak.
    vertical = e[later, 2] - np.mean(e[later, 2])
    spectrum = np.fft.rfft(vertical)
    spectrum[np.fft.rfftfreq(len(vertical), t[1] - t[0]) < 1.0 / FAST] = 0.0
    fast = np.fft.irfft(spectrum, len(vertical))
    # How far the vertical error follows the airspeed command (docs (C14)): the largest
    # correlation of (h - h_d)(t + lag) with V_c(t) over lags of 0..60 s.
    airspeed = c["command.airspeed"][later] - np.mean(c["command.airspeed"][later])
    lags = range(0, int(round(60.0 / (t[1] - t[0]))) + 1)
    follows = [(float(np.corrcoef(-vertical[k:], airspeed[:len(airspeed) - k])[0, 1]), k * (t[1] - t[0]))
               for k in lags if np.std(airspeed[:len(airspeed) - k]) > 0]
    best = max(follows, default=(0.0, 0.0))
    return {"along": float(along[later].max()), "cross": float(cross[later].max()),
            "follows_airspeed": best,
            "fast_vertical": float(np.ptp(fast)),
            "vertical": float(np.abs(e[later, 2]).max()), "N": float(n[later].max()),
            "bound": float(n[later].max() / ell), "observer": float(c["error.observer"][later].max())}


def _value(text: str):
    """A --tell/--start value: true/false, a number, or a string."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return float(text)
    except ValueError:
        return text


def main(argv=None) -> int:
    parser = _OneLineParser(description=__doc__.split("\n")[0])
    parser.add_argument("--aircraft", choices=AIRCRAFT, action="append", help="aircraft to fly (default: all)")
    parser.add_argument("--wind", type=_wind, action="append", metavar="M/S",
                        help="environment.windEast, m/s (wind from the west); default: 0 and 5")
    parser.add_argument("--mode", choices=sorted(MODES), action="append", help="default: untold and estimateLag")
    parser.add_argument("--duration", type=_positive, default=600.0, help="flight time, s (default 600)")
    parser.add_argument("--step", type=_positive, default=0.2, help="communication step, s (default 0.2)")
    parser.add_argument("--no-wind-correction", action="store_true",
                        help="JsbsimPlant autopilot.windCorrection = false: the course is the heading setpoint")
    parser.add_argument("--told", metavar="FILE", default=None,
                        help="a parameter set whose controller values are told in an extra row (mode told)")
    parser.add_argument("--breakdown", action="store_true",
                        help="also print where the error comes from: the along-track, cross-track and vertical "
                        "parts and Theorem 1's N/ell with the measured autopilot tracking error N")
    parser.add_argument("--plot", metavar="PNG", default=None,
                        help="also draw the orbits flown (top-down, one panel per aircraft and wind) into PNG")
    parser.add_argument("--tell", action="append", metavar="NAME=VALUE",
                        help="a controller value told in the extra row (mode told), e.g. "
                        "autopilot.courseTimeConstant=4.5; repeatable")
    parser.add_argument("--start", action="append", metavar="NAME=VALUE",
                        help="a plant start value for the told row, e.g. initial.north=0; repeatable")
    parser.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"), help="folder of the .fmu files")
    args = parser.parse_args(argv)
    for name in ("JsbsimPlant.fmu", "TrackingController.fmu"):
        if not os.path.isfile(os.path.join(args.fmu_dir, name)):
            parser.error(f"{os.path.join(args.fmu_dir, name)} not found (build: cargo run --release -p fmu-build)")
    aircraft = args.aircraft or list(AIRCRAFT)
    for a in aircraft:
        try:
            controller = read_parameter_set(parameter_file(a)).controller
        except ParameterSetError as error:
            parser.error(str(error))
        if judging_time(a, controller) >= args.duration:
            parser.error(f"--duration {args.duration:g} s ends before {a}'s judging time "
                         f"{judging_time(a, controller):.0f} s")
    told = None
    if args.told is not None:
        try:
            told = read_parameter_set(args.told)
        except ParameterSetError as error:
            parser.error(str(error))
    if args.tell or args.start:
        told = told or ParameterSet()
        for option, pairs, section in (("--tell", args.tell, told.controller), ("--start", args.start, told.plant)):
            for pair in pairs or []:
                name, sep, value = pair.partition("=")
                if not sep or not name:
                    parser.error(f"{option} {pair!r}: expected NAME=VALUE")
                section[name] = _value(value)
    winds = args.wind if args.wind is not None else [0.0, 5.0]
    modes = (args.mode or list(MODES)) + (["told"] if told is not None else [])
    print(f"{args.duration:g} s flights at {args.step:g} s; error.tracking after the judging time; "
          f"course mapping: {'course as heading' if args.no_wind_correction else 'wind-corrected'}")
    print(f"{'aircraft':9s} {'wind E':>6s} {'mode':12s} {'after':>6s} {'max (m)':>9s} {'RMS (m)':>9s} "
          f"{'saturated':>9s} {'wall':>6s}")
    flown = {}
    for a in aircraft:
        for wind in winds:
            for mode in modes:
                started = wallclock.perf_counter()
                try:
                    worst, rms, after, saturated, flown[a, wind, mode] = fly(a, wind, mode, args.duration, args.step, args.fmu_dir,
                                                          not args.no_wind_correction, told)
                except Exception as error:  # an FMU refusing: one line per flight, the table goes on
                    print(f"{a:9s} {wind:6g} {mode:12s} failed: {error}")
                    continue
                print(f"{a:9s} {wind:6g} {mode:12s} {after:6.0f} {worst:9.1f} {rms:9.1f} {saturated:9.0%} "
                      f"{wallclock.perf_counter() - started:5.0f}s", flush=True)
                if args.breakdown:
                    ell = float(read_parameter_set(parameter_file(a)).controller.get("ell", 0.1))
                    b = breakdown(flown[a, wind, mode], after, ell)
                    print(f"{'':9s} max along {b['along']:.1f} m, cross {b['cross']:.1f} m, vertical "
                          f"{b['vertical']:.1f} m ({b['fast_vertical']:.1f} m peak to peak of it faster than "
                          f"{FAST:g} s); N = {b['N']:.2f} m/s, N/ell = {b['bound']:.1f} m "
                          f"against max |eta - eta_hat| {b['observer']:.1f} m; the altitude follows the airspeed "
                          f"command {b['follows_airspeed'][1]:.0f} s later with correlation "
                          f"{b['follows_airspeed'][0]:.2f}", flush=True)
    if args.plot:
        draw(flown, aircraft, winds, modes, args.plot)
        print(f"wrote {args.plot}")
    return 0


def draw(flown, aircraft, winds, modes, path):
    """Top-down view of every flight: one panel per aircraft and wind, the reference orbit and
    the aircraft's track after the judging time's first half (the approach left out)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(aircraft), len(winds), figsize=(5.0 * len(winds), 5.0 * len(aircraft)),
                             squeeze=False)
    for i, a in enumerate(aircraft):
        for j, wind in enumerate(winds):
            ax = axes[i][j]
            reference = None
            for mode in modes:
                r = flown.get((a, wind, mode))
                if r is None:
                    continue
                later = r.time >= 0.5 * judging_time(a, read_parameter_set(parameter_file(a)).controller)
                ax.plot(r.plant["position.east"][later], r.plant["position.north"][later], lw=1.0, label=mode)
                reference = r
            if reference is not None:
                ax.plot(reference.controller["reference.east"], reference.controller["reference.north"], "k--",
                        lw=0.8, label="reference")
            ax.set_title(f"{a}, wind {wind:g} m/s from the west")
            ax.set_xlabel("east (m)")
            ax.set_ylabel("north (m)")
            ax.set_aspect("equal")
            ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


if __name__ == "__main__":
    sys.exit(main())
