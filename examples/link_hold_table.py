#!/usr/bin/env python3
"""The table of docs/autopilot-compensation.md section 4: `link.hold` off against told, per plant,
per master kind and per communication step, in one run.

Two masters over the packaged FMUs (fmpy, FMI 2.0): Gauss-Seidel with the controller stepped
first (as uav_track.master connect_by_name; told ``sameStep``) and parallel / Jacobi (both FMUs
step on the values exchanged at the same point, as libcosim does; told ``nextStep``). Each row
flies the paper's scenario (3 m/s wind) or the plant's own parameter set, and prints max / RMS
of |eta - eta_d| after two orbits, computed from the plant's position and eq. (16).

    .venv/bin/python examples/link_hold_table.py                 # every row (about 5 minutes)
    .venv/bin/python examples/link_hold_table.py --rows paper --steps 0.2 1

Rows whose plant FMU is not in --fmu-dir (JsbsimPlant.fmu needs the jsbsim package) are skipped
with a line saying so.
"""

from __future__ import annotations

import argparse
import math
import os
import sys

import numpy as np

from uav_track.master import Slave, _connections, inclined_orbit
from uav_track.fly import orbit_of
from uav_track.parameter_sets import paper_scenario, read_parameter_set, scenario_file

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAPER_WIND = paper_scenario().wind()  # 3 m/s from the west
GA_LAGS = {"autopilot.airspeedTimeConstant": 2.0, "autopilot.courseTimeConstant": 5.0,
           "autopilot.altitudeTimeConstant": 5.0, "autopilot.headingRateForm": True}


def _params(name):
    return read_parameter_set(scenario_file(name))


def _orbit(controller):
    return orbit_of(controller)[0]


def rows():
    """name -> (plant FMU, plant start, controller start, duration, judged after)."""
    table = {
        "paper": ("UavPlant.fmu", PAPER_WIND, {}, 300.0, 170.0),
        "latency": ("UavPlant.fmu", {**PAPER_WIND, "link.latency": 1.6}, {"link.latency": 1.6}, 300.0, 170.0),
        "latency-untold": ("UavPlant.fmu", {**PAPER_WIND, "link.latency": 1.6}, {}, 300.0, 170.0),
        "estimate": ("UavPlant.fmu", PAPER_WIND, {"autopilot.estimateLag": True}, 300.0, 170.0),
        "ga-told": ("UavPlant.fmu", {**PAPER_WIND, "autopilot.kind": 1}, GA_LAGS, 300.0, 170.0),
        "ga-untold": ("UavPlant.fmu", {**PAPER_WIND, "autopilot.kind": 1}, {}, 300.0, 170.0),
    }
    six = _params("aerosonde_6dof")
    table["6dof"] = ("UavPlant6Dof.fmu", {**PAPER_WIND, **six.plant}, six.controller, 400.0, 200.0)
    table["6dof-estimate"] = ("UavPlant6Dof.fmu", {**PAPER_WIND, **six.plant},
                              {**six.controller, "autopilot.estimateLag": True}, 400.0, 200.0)
    for aircraft in ("c172x", "c310"):
        path = scenario_file(f"jsbsim_{aircraft}")
        if os.path.isfile(path):
            p = read_parameter_set(path)
            orbit = _orbit(p.controller)
            two = 4 * math.pi * orbit["radius"] / orbit["ground_speed"]
            table[f"{aircraft}-estimate"] = ("JsbsimPlant.fmu", p.plant,
                                             {**p.controller, "autopilot.estimateLag": True}, 600.0,
                                             max(300.0, two) if aircraft == "c172x" else two)
    return table


def fly(fmu_dir, plant_fmu, plant_start, controller_start, step, order, hold, duration, after):
    """Max and RMS |eta - eta_d| after `after` s for one master order and one link.hold."""
    controller_start = {**controller_start, "link.hold": hold}
    plant = Slave(os.path.join(fmu_dir, plant_fmu), "plant")
    controller = Slave(os.path.join(fmu_dir, "TrackingController.fmu"), "controller")
    orbit = _orbit(controller_start)
    try:
        to_c, to_p, _ = _connections(plant, controller, {})
        sources, commands = [s for s, _ in to_c], [c for c, _ in to_p]

        def measured():
            return {d: v for (_, d), v in zip(to_c, plant.get_many(sources))}

        def commanded():
            return {d: v for (_, d), v in zip(to_p, controller.get_many(commands))}

        plant.initialize(plant_start, 0.0, duration)
        controller.instantiate()
        controller.setup_experiment(0.0, duration)
        controller.set_many(controller_start)
        controller.enter_initialization_mode()
        controller.set_many(measured())
        controller.exit_initialization_mode()
        plant.set_many(commanded())
        errors = []
        for k in range(int(round(duration / step))):
            t = k * step
            if order == "controller-first":
                controller.do_step(t, step)
                plant.set_many(commanded())
                plant.do_step(t, step)
                controller.set_many(measured())
            else:
                m, u = measured(), commanded()
                controller.set_many(m)
                plant.set_many(u)
                controller.do_step(t, step)
                plant.do_step(t, step)
            if (k + 1) * step >= after:
                p = np.asarray(plant.get_many(["position.north", "position.east", "position.down"]))
                errors.append(float(np.linalg.norm(p - inclined_orbit([(k + 1) * step], **orbit)[0])))
        e = np.asarray(errors)
        return float(e.max()), float(np.sqrt(np.mean(e ** 2)))
    finally:
        plant.free()
        controller.free()


def main(argv=None) -> int:
    table = rows()
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rows", nargs="+", choices=sorted(table), default=sorted(table), metavar="ROW",
                        help=f"rows to fly (default all: {', '.join(sorted(table))})")
    parser.add_argument("--steps", nargs="+", type=float, default=[0.02, 0.2, 1.0], help="communication steps, s")
    parser.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"))
    args = parser.parse_args(argv)
    for h in args.steps:
        if not (math.isfinite(h) and 0.01 <= h <= 2.0 and abs(round(h / 0.01) * 0.01 - h) < 1e-9):
            parser.error(f"--steps {h:g}: a step must be a multiple of 0.01 s in [0.01, 2]")
    if not os.path.isfile(os.path.join(args.fmu_dir, "TrackingController.fmu")):
        parser.error(f"{args.fmu_dir}/TrackingController.fmu not found (cargo run --release -p fmu-build)")
    print(f"{'row':16} {'step':>5}  {'controller-first off -> sameStep':>34}  {'Jacobi off -> nextStep':>28}")
    for name in args.rows:
        plant_fmu, plant_start, controller_start, duration, after = table[name]
        if not os.path.isfile(os.path.join(args.fmu_dir, plant_fmu)):
            print(f"{name:16} skipped: {plant_fmu} is not in {args.fmu_dir}")
            continue
        for h in args.steps:
            cells = []
            for order, hold in (("controller-first", "sameStep"), ("jacobi", "nextStep")):
                off = fly(args.fmu_dir, plant_fmu, plant_start, controller_start, h, order, "off", duration, after)
                on = fly(args.fmu_dir, plant_fmu, plant_start, controller_start, h, order, hold, duration, after)
                flag = " WORSE" if on[0] > off[0] else ""
                cells.append(f"{off[0]:8.3f} -> {on[0]:8.3f} m{flag:6}")
            print(f"{name:16} {h:5g}  {cells[0]:>34}  {cells[1]:>28}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
