#!/usr/bin/env python3
"""Every plant, every way of telling the controller, with and without an altitude outer loop (the
proportional `autopilot.altitudeFeedback`, docs/autopilot-compensation.md (C12), or with
``--loop integral`` the integral `autopilot.altitudeIntegralGain`, (C13)), in one run.

Rows (5 Hz, controller stepped first, `link.hold` off; max / RMS of |eta - eta_d| after the
judging time): UavPlant kind 0 (the paper's scenario, 3 m/s wind) and kind 1 (the
general-aviation autopilot), with and without a 1.6 s link, UavPlant6Dof with
scenarios/aerosonde_6dof.json, and the JSBSim aircraft of examples/real_aircraft.py calm and in
5 m/s wind. Modes: ``untold`` (the plant's parameter set only), ``estimateLag``, and ``told``
(the lags the plant has: UavPlant's general-aviation values, the told link; for a JSBSim
aircraft the identify command's set from --identified). Each mode is flown once per gain of
--gains; a gain > 0 that flies a row worse than gain 0, or a mode worse than ``untold`` at the
same gain, is flagged WORSE.

    .venv/bin/python examples/compensation_table.py                       # every row
    .venv/bin/python examples/compensation_table.py --rows c172x-0 c310-5 --gains 0 5
    .venv/bin/python examples/compensation_table.py --identified out/identified
    .venv/bin/python examples/compensation_table.py --loop integral --gains 0 0.02 0.04

--identified DIR reads DIR/<aircraft>_w<wind>.json, written by the identify command, e.g.
``.venv/bin/python -m uav_track identify --fmu target/fmu/JsbsimPlant.fmu --params
scenarios/jsbsim_c172x.json --plant environment.windEast=5 --out DIR/c172x_w5.json``; without
it the JSBSim rows have no ``told`` mode.
"""

from __future__ import annotations

import argparse
import os
import sys

import link_hold_table
import real_aircraft

from uav_track.parameter_sets import ParameterSet, paper_scenario, read_parameter_set, scenario_file

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WIND = paper_scenario().wind()  # 3 m/s from the west
GA = {"autopilot.kind": 1}
GA_LAGS = link_hold_table.GA_LAGS
LINK = {"link.latency": 1.6}
ESTIMATE = {"autopilot.estimateLag": True}


def uav_rows():
    """name -> (plant FMU, plant start, {mode: controller start}, duration, judged after)."""
    six = read_parameter_set(scenario_file("aerosonde_6dof"))
    return {
        "paper": ("UavPlant.fmu", WIND, {"untold": {}, "estimateLag": ESTIMATE}, 300.0, 170.0),
        "paper-link": ("UavPlant.fmu", {**WIND, **LINK},
                       {"untold": {}, "told": LINK, "estimateLag": {**LINK, **ESTIMATE}}, 300.0, 170.0),
        "ga": ("UavPlant.fmu", {**WIND, **GA},
               {"untold": {}, "told": GA_LAGS, "estimateLag": {**ESTIMATE, "autopilot.headingRateForm": True}},
               300.0, 170.0),
        "ga-link": ("UavPlant.fmu", {**WIND, **GA, **LINK},
                    {"untold": {}, "told": {**GA_LAGS, **LINK},
                     "estimateLag": {**LINK, **ESTIMATE, "autopilot.headingRateForm": True}}, 300.0, 170.0),
        "6dof": ("UavPlant6Dof.fmu", {**WIND, **six.plant},
                 {"untold": six.controller, "estimateLag": {**six.controller, **ESTIMATE}}, 400.0, 200.0),
    }


def jsbsim_rows():
    return {f"{a}-{w:g}": (a, w) for a in real_aircraft.AIRCRAFT for w in (0.0, 5.0)}


LOOPS = {"proportional": "autopilot.altitudeFeedback", "integral": "autopilot.altitudeIntegralGain"}


def fly_uav(fmu_dir, row, controller, gain, loop):
    plant_fmu, plant_start, _, duration, after = row
    start = {**controller, LOOPS[loop]: gain} if gain else controller
    return link_hold_table.fly(fmu_dir, plant_fmu, plant_start, start, 0.2, "controller-first", "off",
                               duration, after)


def fly_jsbsim(fmu_dir, aircraft, wind, mode, identified, gain, loop):
    told = ParameterSet()
    if mode == "told":
        told.controller.update(identified.controller)
    elif mode == "estimateLag":
        told.controller.update(ESTIMATE)
    if gain:
        told.controller[LOOPS[loop]] = gain
    worst, rms, *_ = real_aircraft.fly(aircraft, wind, "told", fmu_dir=fmu_dir, told=told)
    return worst, rms


def main(argv=None) -> int:
    uav, jsb = uav_rows(), jsbsim_rows()
    names = list(uav) + list(jsb)
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rows", nargs="+", choices=names, default=names, metavar="ROW",
                        help=f"rows to fly (default all: {', '.join(names)})")
    parser.add_argument("--loop", choices=sorted(LOOPS), default="proportional",
                        help="which outer loop --gains sets: " + ", ".join(f"{k} = {v}" for k, v in LOOPS.items()))
    parser.add_argument("--gains", nargs="+", type=float, default=[0.0, 2.0, 5.0],
                        help="gains of the --loop to fly (default 0 2 5)")
    parser.add_argument("--identified", metavar="DIR", default=None,
                        help="folder of the identify command's sets <aircraft>_w<wind>.json (JSBSim told rows)")
    parser.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"))
    args = parser.parse_args(argv)
    if 0.0 not in args.gains:
        args.gains = [0.0] + args.gains
    print(f"{'row':11} {'mode':12} " + " ".join(f"{'k = ' + format(k, 'g'):>22}" for k in args.gains))
    for name in args.rows:
        if name in uav:
            row = uav[name]
            if not os.path.isfile(os.path.join(args.fmu_dir, row[0])):
                print(f"{name:11} skipped: {row[0]} is not in {args.fmu_dir}")
                continue
            modes = row[2]
            flights = {(m, k): fly_uav(args.fmu_dir, row, c, k, args.loop) for m, c in modes.items() for k in args.gains}
        else:
            aircraft, wind = jsb[name]
            if not os.path.isfile(os.path.join(args.fmu_dir, "JsbsimPlant.fmu")):
                print(f"{name:11} skipped: JsbsimPlant.fmu is not in {args.fmu_dir}")
                continue
            identified = None
            modes = ["untold", "estimateLag"]
            if args.identified:
                path = os.path.join(args.identified, f"{aircraft}_w{wind:g}.json")
                if os.path.isfile(path):
                    identified = read_parameter_set(path)
                    modes.append("told")
            flights = {(m, k): fly_jsbsim(args.fmu_dir, aircraft, wind, m, identified, k, args.loop)
                       for m in modes for k in args.gains}
        for m in (modes if isinstance(modes, list) else list(modes)):
            cells = []
            for k in args.gains:
                worst, rms = flights[m, k]
                worse = (k and worst > flights[m, 0.0][0]) or (m != "untold" and worst > flights["untold", k][0])
                cells.append(f"{worst:8.3f} / {rms:7.3f}{'*' if worse else ' '}")
            print(f"{name:11} {m:12} " + " ".join(f"{c:>22}" for c in cells), flush=True)
    print("* WORSE: than the same mode at k = 0, or than untold at the same k")
    return 0


if __name__ == "__main__":
    sys.exit(main())
