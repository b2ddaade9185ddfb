#!/usr/bin/env python3
"""Fly the paper's scenario (Sun, Beard, Pack, Section III) with the packaged FMUs and draw Fig. 3.

UavPlant.fmu and TrackingController.fmu are connected by name through fmpy (uav_track.master,
Gauss-Seidel, controller first) and flown from the paper's start, (-60, -40) m at 100 m heading
north at 15 m/s, along the inclined orbit of eq. (16) in a 3 m/s wind from the west: the values
of ``scenarios/paper.json``, the parameter set flown unless ``--params`` (or ``--plant``) names
another. Writes

* ``<out>/paper_scenario.csv``: every signal of both FMUs at every communication point;
* ``<out>/paper_scenario.png``: the panels of the paper's Fig. 3 -- top-down view, side view,
  north/east/altitude errors, distance with the 10 m ultimate bound, commanded vs actual
  airspeed/course/altitude, wind estimate;

and prints the tracking figures beside the paper's. The distance to the reference is computed
here from the plant's position and eq. (16), not read back from the controller.

Run through ``scripts/fly-paper-scenario.sh`` (which builds the FMUs first), or as
``uav-track fly`` once ``target/fmu/*.fmu`` exist.
"""

from __future__ import annotations

import csv
import math
import os
import sys
import time as wallclock

import numpy as np

from uav_track.arguments import OneLineParser, number
from uav_track.master import Slave, connect_by_name, inclined_orbit as reference, wind_vector
from uav_track.parameter_sets import ParameterSet, ParameterSetError, paper_scenario, read_parameter_set, scenario_file
from uav_track.paths import ROOT

# The values of TrackingController's trajectory.kind.
TRAJECTORY_KINDS = ["inclinedOrbit", "line", "racetrack", "figureEight", "file", "input"]
ULTIMATE_BOUND = 10.0  # N/ell = (1 m/s) / (0.1 1/s), the paper's Section III-A
TWO_ORBITS = 170.0  # 2 * 2 pi R / V_g = 167.6 s, rounded up
MAX_LATENCY = 5.0  # s, the declared maximum of link.latency on both FMUs
GRAVITY = 9.80665  # m/s^2, as src/airframe.rs
PLANTS = {"point-mass": "UavPlant.fmu", "6dof": "UavPlant6Dof.fmu", "jsbsim": "JsbsimPlant.fmu"}


def jsbsim_parameter_file(aircraft):
    """The controller's parameter set for a JSBSim aircraft (scenarios/jsbsim_<aircraft>.json)."""
    return scenario_file(f"jsbsim_{aircraft}")


def wind_of(plant_start):
    """(speed m/s, from deg) of the steady wind a plant parameter set gives, or None if it gives
    none (the paper's: (3.0, 270.0))."""
    given = [plant_start.get(f"environment.wind{c}") for c in ("North", "East")]
    if all(w is None for w in given):
        return None
    wn, we = (float(w or 0.0) for w in given)
    return math.hypot(wn, we), math.degrees(math.atan2(-we, -wn)) % 360.0


class _LoggingSlave(Slave):
    """A plant instantiated with logging on: PythonFMU (JsbsimPlant) forwards its messages, such
    as why the aircraft does not trim, only then, and a failed flight should say why."""

    def instantiate(self, logging_on: bool = True) -> None:
        super().instantiate(logging_on=True)


def orbit_of(controller_start):
    """The inclined orbit the controller flies (its trajectory.* parameters, the paper's of
    scenarios/paper.json otherwise: the controller's defaults) and the time of two orbits, s (the
    paper's 170 s for its orbit)."""
    names = ("radius", "groundSpeed", "altitude", "altitudeAmplitude")
    paper = {k: float(paper_scenario().controller[f"trajectory.{k}"]) for k in names}
    v = {k: float(controller_start.get(f"trajectory.{k}", paper[k])) for k in names}
    orbit = dict(radius=v["radius"], ground_speed=v["groundSpeed"], altitude=v["altitude"],
                 amplitude=v["altitudeAmplitude"])
    two = 4 * math.pi * v["radius"] / v["groundSpeed"]
    same = v["radius"] == paper["radius"] and v["groundSpeed"] == paper["groundSpeed"]
    return orbit, (TWO_ORBITS if same else two)


def summary(t, position, model_position, saturated, step, orbit=None, two_orbits=TWO_ORBITS, eta_d=None):
    """The figures of the paper's Fig. 3 (d) and what we add, as a dict (`eta_d`: the flown
    trajectory when it is not an inclined orbit flown the paper's way round)."""
    if eta_d is None:
        eta_d = reference(t, **(orbit or {}))
    distance = np.linalg.norm(position - eta_d, axis=1)
    after = t >= two_orbits
    outside = np.nonzero(distance > ULTIMATE_BOUND)[0]
    if len(outside) == 0:
        enter = 0.0
    elif outside[-1] + 1 < len(t):
        enter = t[outside[-1] + 1]
    else:
        enter = math.nan
    return {
        "max distance after two orbits (m)": float(distance[after].max()) if after.any() else math.nan,
        "RMS distance after two orbits (m)": float(np.sqrt(np.mean(distance[after] ** 2))) if after.any() else math.nan,
        "time to enter and stay within 10 m (s)": float(enter),
        "max |eta - eta_hat(t-tau)| after 2 orbits (m)": float(np.linalg.norm(position - model_position, axis=1)[after].max())
        if after.any()
        else math.nan,
        "design-model saturation time (s)": float(np.count_nonzero(saturated) * step),
    }, distance


def write_csv(path, result):
    names = [("plant", n) for n in result.plant] + [("controller", n) for n in result.controller]
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + [f"{fmu}:{n}" for fmu, n in names])
        columns = [getattr(result, fmu)[n].astype(float) for fmu, n in names]
        for k, t in enumerate(result.time):
            w.writerow([repr(float(t))] + [repr(float(c[k])) for c in columns])


def plot(path, t, result, distance, title, orbit=None, two_orbits=TWO_ORBITS, eta_d=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p, c = result.plant, result.controller
    eta = np.column_stack([p["position.north"], p["position.east"], p["position.down"]])
    eta_hat = np.column_stack([c["model.north"], c["model.east"], c["model.down"]])
    eta_d = reference(t, **(orbit or {})) if eta_d is None else eta_d
    fig, ax = plt.subplots(3, 3, figsize=(16, 13))
    fig.suptitle(title)

    a = ax[0, 0]
    a.plot(eta_d[:, 1], eta_d[:, 0], "k-", lw=1, label="reference $\\eta^d$ (eq. 16)")
    a.plot(eta[:, 1], eta[:, 0], "r-", lw=1, label="UAV $\\eta$")
    a.plot(eta_hat[::25, 1], eta_hat[::25, 0], "bd", ms=3, label="design model $\\hat\\eta$")
    a.plot(eta[0, 1], eta[0, 0], "r*", ms=10)
    a.set(xlabel="east (m)", ylabel="north (m)", title="(a) top-down view", aspect="equal")
    a.legend(fontsize=8, loc="lower left")

    a = ax[0, 1]
    a.plot(t, -eta_d[:, 2], "k-", lw=1, label="reference")
    a.plot(t, -eta[:, 2], "r-", lw=1, label="UAV")
    a.plot(t, -eta_hat[:, 2], "b--", lw=1, label="design model")
    a.set(xlabel="time (s)", ylabel="altitude (m)", title="(b) side view: altitude")
    a.legend(fontsize=8)

    a = ax[0, 2]
    err = eta - eta_d
    for k, (name, sign) in enumerate([("north", 1), ("east", 1), ("altitude", -1)]):
        a.plot(t, sign * err[:, k], lw=1, label=name)
    a.axhline(ULTIMATE_BOUND, color="gray", ls=":")
    a.axhline(-ULTIMATE_BOUND, color="gray", ls=":")
    a.set(xlabel="time (s)", ylabel="error (m)", title="(c) tracking errors $\\eta - \\eta^d$", ylim=(-40, 40))
    a.legend(fontsize=8)

    a = ax[1, 0]
    a.plot(t, distance, "r-", lw=1, label="$\\|\\eta - \\eta^d\\|$")
    a.plot(t, np.linalg.norm(eta_hat - eta_d, axis=1), "b-", lw=1, label="$\\|\\hat\\eta - \\eta^d\\|$")
    a.axhline(ULTIMATE_BOUND, color="k", ls="--", label="ultimate bound $\\bar N/\\ell$ = 10 m")
    a.axvline(two_orbits, color="gray", ls=":")
    a.set(xlabel="time (s)", ylabel="distance (m)", title="(d) distance to the reference", yscale="log", ylim=(1e-3, 500))
    a.legend(fontsize=8)

    for a, (cmd, actual, unit, scale, label) in zip(
        [ax[1, 1], ax[1, 2], ax[2, 0]],
        [
            ("command.airspeed", "airspeed", "m/s", 1.0, "airspeed"),
            ("command.course", "course", "deg", 180 / math.pi, "course"),
            ("command.altitude", "altitude", "m", 1.0, "altitude"),
        ],
    ):
        commanded = c[cmd] * scale
        style = ("b.", "r.") if label == "course" else ("b-", "r--")  # course wraps at +-180 deg
        a.plot(t, commanded, style[0], ms=2, lw=1, label="commanded (design model)")
        if actual in p:  # another plant may not have it under this name
            a.plot(t, p[actual] * scale, style[1], ms=1, lw=1, label="actual (UAV)")
        a.set(xlabel="time (s)", ylabel=f"{label} ({unit})", title=f"(e) {label}")
        a.legend(fontsize=8)

    a = ax[2, 1]
    for name in ["wind.north", "wind.east", "wind.down"]:
        if name in p:
            a.plot(t, p[name], lw=1, label=name)
    a.set(xlabel="time (s)", ylabel="wind (m/s)", title="(f) autopilot wind estimate")
    a.legend(fontsize=8)

    a = ax[2, 2]
    a.plot(t, c["lyapunov"], "g-", lw=1)
    a.set(xlabel="time (s)", ylabel="$V_3$", title="Lyapunov function $V_3$ of Lemma 1", yscale="log")

    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def general_aviation_lags(plant_fmu, plant_start):
    """The controller parameters that tell it UavPlant's general-aviation autopilot
    (docs/autopilot-compensation.md): T_V = 1/k_V, T_h = 1/K_h and, in heading-rate form,
    T_chi = V_ref/(g K) at V_ref = 15 m/s, from the plant's gains (its start values, or the
    values set in ``plant_start``)."""
    from fmpy import read_model_description

    defaults = {v.name: v.start for v in read_model_description(plant_fmu).modelVariables}

    def gain(name):
        return float(plant_start.get(f"autopilot.generalAviation.{name}", defaults[f"autopilot.generalAviation.{name}"]))

    reference_airspeed = 15.0
    return {
        "autopilot.airspeedTimeConstant": 1.0 / gain("airspeedGain"),
        "autopilot.courseTimeConstant": reference_airspeed / (GRAVITY * gain("bankPerCourseError")),
        "autopilot.courseReferenceAirspeed": reference_airspeed,
        "autopilot.altitudeTimeConstant": 1.0 / gain("climbRatePerAltitudeError"),
        "autopilot.headingRateForm": True,
    }


def _name_map(parser, path):
    """The --name-map file as a dict of strings (a bad file: one line from the parser)."""
    if path is None:
        return {}
    import json

    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as error:
        parser.error(f"--name-map {path}: {getattr(error, 'strerror', None) or error}")
    if not isinstance(data, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in data.items()):
        parser.error(f"--name-map {path}: not a JSON object of names (controller-side name -> plant variable)")
    return data


def main(argv=None, prog=None):
    parser = OneLineParser(prog=prog, description=__doc__.split("\n")[0])
    parser.add_argument("--step", type=number("positive"), default=0.2, help="communication step in s (paper: 0.2)")
    parser.add_argument("--duration", type=number("positive"), default=300.0, help="flight time in s (default 300)")
    parser.add_argument("--wind", type=number("nonnegative"), default=None, help="steady wind speed in m/s (paper: 3)")
    parser.add_argument("--wind-from", type=number("finite"), default=None, help="direction the wind blows from, deg (paper: 270 = west)")
    parser.add_argument("--turbulence", action="store_true", help="add Dryden turbulence (light)")
    parser.add_argument("--ell", type=number("nonnegative"), default=None, help="override the controller gain ell")
    parser.add_argument("--latency", type=number("nonnegative"), default=None, metavar="S",
                        help="transport delay of the commands in s, 0..5 (UavPlant link.latency); the controller "
                        "is told it and compensates (TrackingController link.latency) unless --no-compensation")
    parser.add_argument("--autopilot", choices=["fast", "general-aviation"], default=None,
                        help="UavPlant's autopilot: fast (successive loop closure, the default) or general-aviation "
                        "(bank proportional to course error, autopilot.kind = 1); with general-aviation the controller "
                        "is told its channel lags (from the plant's gains) unless the parameter file tells them or "
                        "--no-compensation")
    parser.add_argument("--hold", action="store_true",
                        help="tell the controller that this master flies each command over the step it was "
                        "computed for (link.hold = sameStep): the paper's scenario 0.20 m instead of 1.01 m at "
                        "5 Hz; not the default, since it also takes away what that timing did for an untold "
                        "autopilot lag (docs/autopilot-compensation.md section 4)")
    parser.add_argument("--no-compensation", action="store_true",
                        help="do not tell the controller the latency, the link's hold or the autopilot's lags "
                        "(the paper's law)")
    parser.add_argument("--params", metavar="FILE", default=None,
                        help="JSON parameter set for the two FMUs (uav_track.parameter_sets.ParameterSet; default "
                        "scenarios/paper.json, the paper's scenario); the options above win over it")
    parser.add_argument("--plant", choices=sorted(PLANTS), default="point-mass",
                        help="the plant FMU: point-mass (UavPlant.fmu, the paper's), 6dof (UavPlant6Dof.fmu, "
                        "the Aerosonde; --params defaults to scenarios/aerosonde_6dof.json then) or jsbsim "
                        "(JsbsimPlant.fmu, a JSBSim aircraft under its own autopilot; see --aircraft)")
    parser.add_argument("--aircraft", default=None, metavar="NAME",
                        help="--plant jsbsim: the JSBSim aircraft (jsbsim.aircraft; default c172x); --params "
                        "defaults to scenarios/jsbsim_NAME.json (c172x, c310)")
    parser.add_argument("--trajectory", choices=TRAJECTORY_KINDS, default=None,
                        help="trajectory.kind to fly (default: the paper's inclinedOrbit); its "
                             "trajectory.* parameters come from --params")
    parser.add_argument("--trajectory-file", metavar="PATH", default=None,
                        help="fly timed waypoints from a CSV (header time,north,east,altitude); "
                             "implies --trajectory file")
    parser.add_argument("--out", default=os.path.join(ROOT, "out"), help="output folder (default out/)")
    parser.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"), help="folder of the .fmu files")
    parser.add_argument("--plant-fmu", metavar="PATH", default=None,
                        help="fly this FMI 2.0 or 3.0 Co-Simulation plant instead of --plant's (e.g. a campaign's, a "
                        "third-party plant through --name-map; --params has no default then); the paper's wind is "
                        "set only if it declares environment.windNorth/East")
    parser.add_argument("--controller-fmu", metavar="PATH", default=None,
                        help="the controller FMU (default: TrackingController.fmu in --fmu-dir)")
    parser.add_argument("--name-map", metavar="FILE", default=None,
                        help="JSON object: controller-side name -> plant variable, for a plant whose variables "
                        "have other names (as uav_track.master's connect_by_name takes it)")
    args = parser.parse_args(argv)
    plant_fmu = args.plant_fmu or os.path.join(args.fmu_dir, PLANTS[args.plant])
    controller_fmu = args.controller_fmu or os.path.join(args.fmu_dir, "TrackingController.fmu")
    name_map = _name_map(parser, args.name_map)
    if args.trajectory_file is not None:
        if args.trajectory not in (None, "file"):
            parser.error(f"--trajectory-file flies --trajectory file, not {args.trajectory}")
        if not os.path.isfile(args.trajectory_file):
            parser.error(f"--trajectory-file {args.trajectory_file}: no such file")
        args.trajectory = "file"
    if args.trajectory == "file" and args.trajectory_file is None:
        parser.error("--trajectory file needs --trajectory-file PATH")
    if args.trajectory == "input":
        parser.error("--trajectory input needs a trajectory source FMU beside the controller; "
                     "see tests/python/test_trajectories.py for a three-FMU master")
    if args.hold and args.no_compensation:
        parser.error("--hold tells the controller about the link, --no-compensation tells it nothing: give one")
    if args.step > args.duration:
        parser.error(f"--step {args.step:g} is longer than --duration {args.duration:g}")
    if args.latency is not None and args.latency > MAX_LATENCY:
        parser.error(f"--latency {args.latency:g} is longer than the {MAX_LATENCY:g} s both FMUs accept")
    if args.plant in ("6dof", "jsbsim") and args.autopilot is not None:
        parser.error(f"--autopilot chooses UavPlant's autopilot (autopilot.kind); the {args.plant} plant has its own")
    if args.aircraft is not None and args.plant != "jsbsim":
        parser.error("--aircraft names a JSBSim aircraft: use it with --plant jsbsim")
    if args.plant == "jsbsim":
        if args.turbulence or args.latency is not None:
            parser.error("--plant jsbsim flies steady wind only, without a command link: no --turbulence or --latency")
        args.aircraft = args.aircraft or "c172x"
        if args.params is None and not os.path.isfile(jsbsim_parameter_file(args.aircraft)):
            parser.error(f"--aircraft {args.aircraft}: no parameter set {os.path.relpath(jsbsim_parameter_file(args.aircraft))} "
                         "(give the controller's airframe, envelope and orbit with --params FILE)")
    for path in (plant_fmu, controller_fmu):
        if not os.path.isfile(path):
            parser.error(f"{path} not found (build it: cargo run --release -p fmu-build)")
    from fmpy import read_model_description

    plant_names = {v.name for v in read_model_description(plant_fmu).modelVariables}

    if args.plant == "6dof" and args.params is None:
        # The controller configured for the Aerosonde and its orbit, unless a file is given.
        args.params = scenario_file("aerosonde_6dof")
        print(f"--plant 6dof: parameters from {os.path.relpath(args.params)}")
    if args.plant == "jsbsim" and args.params is None:
        args.params = jsbsim_parameter_file(args.aircraft)
        print(f"--plant jsbsim --aircraft {args.aircraft}: parameters from {os.path.relpath(args.params)}")
    if args.params is None and args.plant_fmu is None:
        args.params = scenario_file("paper")
        print(f"parameters from {os.path.relpath(args.params)}")
    try:
        from_file = read_parameter_set(args.params) if args.params else ParameterSet()
        paper_wind = wind_of(paper_scenario().plant)
    except ParameterSetError as error:
        parser.error(str(error))
    # The paper's wind unless the parameter file sets one; --wind / --wind-from win over both.
    file_wind = wind_of(from_file.plant)
    if args.wind is None and args.wind_from is None and file_wind is not None:
        args.wind, args.wind_from = file_wind
    args.wind = paper_wind[0] if args.wind is None else args.wind
    args.wind_from = paper_wind[1] if args.wind_from is None else args.wind_from
    wn, we = wind_vector(args.wind, args.wind_from)
    plant_start = {"environment.windNorth": wn, "environment.windEast": we}
    if not {"environment.windNorth", "environment.windEast"} <= plant_names:
        if (args.wind, args.wind_from) != paper_wind:
            parser.error(f"{os.path.basename(plant_fmu)} has no environment.windNorth/East: set its wind in --params")
        plant_start = {}  # another plant: its own wind, or what --params sets
    if args.turbulence:
        plant_start["environment.turbulence"] = True
    controller_start = {} if args.ell is None else {"ell": args.ell}
    if args.trajectory is not None:
        controller_start["trajectory.kind"] = args.trajectory
    if args.trajectory_file is not None:
        controller_start["trajectory.file"] = os.path.abspath(args.trajectory_file)
    if args.latency is not None:
        plant_start["link.latency"] = args.latency
        if not args.no_compensation:
            controller_start["link.latency"] = args.latency
    if args.autopilot is not None:
        plant_start["autopilot.kind"] = 1 if args.autopilot == "general-aviation" else 0
    if args.plant == "jsbsim":
        plant_start["jsbsim.aircraft"] = args.aircraft
    start = from_file.merged(ParameterSet(controller=controller_start, plant=plant_start))
    plant_start, controller_start = start.plant, start.controller
    if args.autopilot == "general-aviation" and not args.no_compensation:
        nominal = general_aviation_lags(plant_fmu, plant_start)
        # Identified values in the parameter file win over the nominal ones.
        controller_start = {**nominal, **controller_start}
    if args.hold:
        # This master steps the controller first (uav_track.master): the plant flies each
        # command over the step it was computed for, which the controller compensates.
        controller_start["link.hold"] = "sameStep"
    if args.no_compensation:
        controller_start = {k: v for k, v in controller_start.items()
                            if not (k.startswith("link.") or k.startswith("autopilot."))}
    os.makedirs(args.out, exist_ok=True)

    n_steps = int(round(args.duration / args.step))
    print(f"flying {args.duration:g} s at a {args.step:g} s communication step ({n_steps} steps), "
          f"wind {args.wind:g} m/s from {args.wind_from:g} deg{' with turbulence' if args.turbulence else ''} ...",
          flush=True)
    started = wallclock.perf_counter()
    owned_plant = None  # a plant Slave made here (connect_by_name leaves those to the caller)

    tty = sys.stdout.isatty()
    shown = [-1]

    def progress(t):
        # A live line on a terminal; one line per 10 % in a log.
        tenth = int(10 * t / args.duration)
        if tty:
            print(f"\r  t = {t:7.1f} s / {args.duration:g} s", end="", flush=True)
        elif tenth > shown[0]:
            shown[0] = tenth
            print(f"  t = {t:7.1f} s / {args.duration:g} s", flush=True)

    try:
        flown_plant = plant_fmu
        if args.plant == "jsbsim" or os.path.basename(plant_fmu) == PLANTS["jsbsim"]:
            flown_plant = owned_plant = _LoggingSlave(plant_fmu, "plant")
        result = connect_by_name(
            flown_plant,
            controller_fmu,
            name_map=name_map,
            step=args.step,
            duration=args.duration,
            plant_start=plant_start,
            controller_start=controller_start,
            progress=progress,
        )
    except Exception as error:  # an FMU refusing a value or a step: one line, not a traceback
        print(f"\nfly_paper_scenario: the flight failed: {str(error).replace(chr(10), ' ')}", file=sys.stderr)
        return 1
    finally:
        if owned_plant is not None:
            owned_plant.free()
    elapsed = wallclock.perf_counter() - started
    print(f"{chr(13) if tty else ''}  done: {args.duration:g} s of flight in {elapsed:.1f} s of wall time")

    t = result.time
    write_csv(os.path.join(args.out, "paper_scenario.csv"), result)  # the plant's own names
    # Another plant's signals under the names of docs/interface.md, for the figures and panels.
    result.plant = {**result.plant, **{ours: result.plant[theirs] for ours, theirs in name_map.items()
                                       if theirs in result.plant}}
    p, c = result.plant, result.controller
    eta = np.column_stack([p["position.north"], p["position.east"], p["position.down"]])
    eta_hat = np.column_stack([c["model.north"], c["model.east"], c["model.down"]])
    # Told a latency, the design model runs tau ahead: the aircraft flies eta_hat(t - tau).
    behind = int(round(float(controller_start.get("link.latency", 0.0)) / args.step))
    flown = np.vstack([np.repeat(eta_hat[:1], behind, axis=0), eta_hat[:len(eta_hat) - behind]])
    orbit, two_orbits = orbit_of(controller_start)
    # Another trajectory: judged against the eta_d the controller flew (reference.*).
    eta_d = None
    if (controller_start.get("trajectory.kind", "inclinedOrbit") != "inclinedOrbit"
            or controller_start.get("trajectory.clockwise", False)):
        eta_d = np.column_stack([c["reference.north"], c["reference.east"], c["reference.down"]])
    figures, distance = summary(t, eta, flown, c["saturated"], args.step, orbit, two_orbits, eta_d)

    csv_path = os.path.join(args.out, "paper_scenario.csv")
    png_path = os.path.join(args.out, "paper_scenario.png")
    plot(png_path, t, result, distance,
         f"Sun, Beard & Pack, Fig. 3 reproduced: {args.step:g} s link, wind {args.wind:g} m/s from {args.wind_from:g} deg"
         if eta_d is None else f"trajectory.kind = {controller_start.get('trajectory.kind', 'inclinedOrbit')}: {args.step:g} s link, "
         f"wind {args.wind:g} m/s from {args.wind_from:g} deg",
         orbit, two_orbits, eta_d)

    paper = {
        "max distance after two orbits (m)": "~15",
        "RMS distance after two orbits (m)": "-",
        "time to enter and stay within 10 m (s)": "never (settles ~15 m)",
        "max |eta - eta_hat(t-tau)| after 2 orbits (m)": "-",
        "design-model saturation time (s)": "-",
    }
    print()
    print(f"{'figure':45s} {'this run':>12s}   paper (SIL, Fig. 3)")
    for name, value in figures.items():
        print(f"{name:45s} {value:12.3f}   {paper[name]}")
    v_min = float(controller_start.get("envelope.minAirspeed", 10.0))
    v_max = float(controller_start.get("envelope.maxAirspeed", 25.0))
    commands_ok = (c["command.airspeed"].min() >= v_min - 1e-9) and (c["command.airspeed"].max() <= v_max + 1e-9)
    finite = all(np.isfinite(v.astype(float)).all() for v in list(p.values()) + list(c.values()))
    print(f"{'commanded airspeed range (m/s)':45s} {c['command.airspeed'].min():6.2f}..{c['command.airspeed'].max():5.2f}"
          f"   envelope [{v_min:g}, {v_max:g}]: {'inside' if commands_ok else 'OUTSIDE'}; all signals finite: {finite}")
    print(f"\nwrote {csv_path}\nwrote {png_path}")
    return 0 if finite else 1


if __name__ == "__main__":
    sys.exit(main())
