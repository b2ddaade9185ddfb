#!/usr/bin/env python3
"""Fly a plant FMU with TrackingController under a parameter set and print the tracking error
after two orbits -- to judge what the identify command wrote against nothing told.

    .venv/bin/uav-track identify-check --fmu PLANT.fmu [--params FILE] [--plant NAME=VALUE]...
        [--map OURS=THEIRS]... [--untold] [--duration 600] [--step 0.2]

``--params`` gives both sections (the identify command's output, or an aircraft's set);
``--untold`` drops what identification tells (``link.latency``, ``autopilot.*``) and the
envelope/airframe entries that differ from ``--base FILE`` (the aircraft's own set; without it
every ``envelope.*``/``airframe.*`` of the file), i.e. flies "nothing told". The error is
|eta - eta_d| with eta_d the controller's own reference.* outputs, max and RMS from two orbits
(4 pi R / V_g of the orbit flown) to the end.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np

from uav_track.arguments import OneLineParser, assignment, number
from uav_track.master import connect_by_name
from uav_track.parameter_sets import ParameterSet, paper_scenario, read_parameter_set
from uav_track.paths import ROOT


def told(name: str) -> bool:
    return name == "link.latency" or name.startswith("autopilot.")


def main(argv=None, prog=None) -> int:
    parser = OneLineParser(prog=prog, description=__doc__.split("\n")[0])
    parser.add_argument("--fmu", default=os.path.join(ROOT, "target", "fmu", "UavPlant.fmu"))
    parser.add_argument("--controller", default=os.path.join(ROOT, "target", "fmu", "TrackingController.fmu"))
    parser.add_argument("--params", default=None)
    parser.add_argument("--base", default=None)
    parser.add_argument("--plant", type=assignment, action="append", default=[])
    parser.add_argument("--map", type=assignment, action="append", default=[])
    parser.add_argument("--untold", action="store_true")
    parser.add_argument("--duration", type=number("positive"), default=None)
    parser.add_argument("--step", type=number("positive"), default=0.2)
    parser.add_argument("--from", dest="start", type=number("nonnegative"), default=None,
                        help="judge from this time on (default: two orbits)")
    args = parser.parse_args(argv)
    try:
        p = read_parameter_set(args.params) if args.params else ParameterSet()
    except ValueError as e:
        parser.error(str(e))
    controller, plant = dict(p.controller), dict(p.plant)
    for name, text in args.plant:
        try:
            plant[name] = float(text)
        except ValueError:
            plant[name] = text
    if args.untold:
        base = read_parameter_set(args.base).controller if args.base else {}
        controller = {n: v for n, v in controller.items() if not told(n) and not (
            n.startswith(("envelope.", "airframe.")) and base.get(n) != v)}
    paper = paper_scenario().controller  # the controller's defaults
    radius = float(controller.get("trajectory.radius", paper["trajectory.radius"]))
    speed = float(controller.get("trajectory.groundSpeed", paper["trajectory.groundSpeed"]))
    two = 4.0 * math.pi * radius / speed
    duration = args.duration or max(300.0, two + 130.0)
    if (two if args.start is None else args.start) >= duration:
        parser.error(f"--duration {duration:g} s ends before the judging starts ({two if args.start is None else args.start:.0f} s)")
    try:
        r = connect_by_name(args.fmu, args.controller, step=args.step, duration=duration, plant_start=plant,
                            controller_start=controller, name_map=dict(args.map))
    except Exception as e:  # an FMU refusing a value or a step: one line, not a traceback
        parser.exit(1, f"{parser.prog}: the flight failed: {e}\n")
    n = r.plant
    eta = np.column_stack([n[dict(args.map).get(f"position.{a}", f"position.{a}")] for a in ("north", "east", "down")])
    ref = np.column_stack([r.controller[f"reference.{a}"] for a in ("north", "east", "down")])
    d = np.linalg.norm(eta - ref, axis=1)
    two = two if args.start is None else args.start
    after = r.time >= two
    sat = float(np.mean(r.controller["saturated"][after] > 0)) if "saturated" in r.controller else math.nan
    print(f"{os.path.basename(args.fmu)} {os.path.basename(args.params or '-')}{' untold' if args.untold else ''}: "
          f"after {two:.0f} s of {duration:.0f} s: max {d[after].max():.2f} m, RMS {math.sqrt(np.mean(d[after] ** 2)):.2f} m, "
          f"design model saturated {100 * sat:.0f} % of the time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
