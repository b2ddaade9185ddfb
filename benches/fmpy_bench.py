#!/usr/bin/env python3
"""fmpy-side benchmark: cost of one fmi2DoStep of each packaged FMU called through fmpy/ctypes,
and the wall time of the paper's 300 s closed loop through the uav_track.master master.

    .venv/bin/python benches/fmpy_bench.py        (after cargo run --release -p fmu-build)

Each figure is the median of several repetitions; ctypes call overhead is included, as a Python
master pays it.
"""

from __future__ import annotations

import os
import statistics
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
from uav_track.master import Slave, connect_by_name

FMU = os.path.join(ROOT, "target", "fmu")
PLANT, CONTROLLER = os.path.join(FMU, "UavPlant.fmu"), os.path.join(FMU, "TrackingController.fmu")


def per_step(path, step, start=None, steps=2000, repeats=5):
    """Median microseconds per doStep over `steps` steps (no sets or gets in the loop)."""
    results = []
    for _ in range(repeats):
        with Slave(path) as s:
            s.initialize(start or {})
            fmu, t = s.fmu, 0.0
            begin = time.perf_counter()
            for _ in range(steps):
                fmu.doStep(t, step)
                t += step
            results.append((time.perf_counter() - begin) / steps * 1e6)
    return statistics.median(results)


def closed_loop(step, repeats=3):
    walls = []
    for _ in range(repeats):
        begin = time.perf_counter()
        connect_by_name(PLANT, CONTROLLER, step=step, duration=300.0, plant_start={"environment.windEast": 3.0})
        walls.append(time.perf_counter() - begin)
    return statistics.median(walls)


def main():
    print("fmi2DoStep through fmpy (median of 5 x 2000 steps), microseconds per call:")
    for step in (0.2, 0.02):
        c = per_step(CONTROLLER, step, {"position.north": 1.0, "position.east": 190.0})
        p = per_step(PLANT, step, {"environment.windEast": 3.0})
        print(f"  h = {step:5.2f} s   TrackingController {c:8.2f} us   UavPlant {p:8.2f} us")
    print("paper scenario, 300 s of flight through uav_track.master (fmpy), wall time (median of 3):")
    for step in (0.2, 0.02):
        print(f"  h = {step:5.2f} s   {closed_loop(step):6.2f} s")


if __name__ == "__main__":
    main()
