"""Reference results of the two FMUs, in the manner of the Reference FMUs' ``*_ref.csv``.

``tests/reference/UavPlant_ref.csv``: the plant alone flying a scripted manoeuvre (level, then
airspeed, course and altitude steps); ``tests/reference/UavPlant6Dof_ref.csv``: the 6-DOF
Aerosonde alone flying the same kind of manoeuvre from its 25 m/s trim (every output: position,
attitude, rates, surfaces, throttle, the trim and its transfer functions). ``tests/reference/TrackingController_ref.csv``: the
controller's outputs in the first 60 s of the paper's closed loop. ``test_reference.py``
compares fresh runs of the packaged FMUs against them, so any change of behaviour shows up as a
failing test; after an intended change, regenerate them and commit the diff:

    .venv/bin/python tests/python/reference.py --write
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np

from uav_track.master import Slave, connect_by_name

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
REFERENCE = ROOT / "tests" / "reference"

STEP = 0.2


def manoeuvre(t: float) -> dict[str, float]:
    """Commands of the plant's scripted manoeuvre at time t (s)."""
    return {
        "command.airspeed": 15.0 if t < 5.0 else 17.0,
        "command.course": 0.0 if t < 15.0 else 1.2,
        "command.altitude": 100.0 if t < 30.0 else 115.0,
    }


def manoeuvre_6dof(t: float) -> dict[str, float]:
    """The 6-DOF plant's manoeuvre: airspeed 25 -> 28 m/s at 5 s, course 0 -> 1.2 rad at 15 s,
    altitude 100 -> 115 m at 30 s (steps the autopilot flies at its limits: bank 45 deg, pitch
    15 deg, full throttle)."""
    return {
        "command.airspeed": 25.0 if t < 5.0 else 28.0,
        "command.course": 0.0 if t < 15.0 else 1.2,
        "command.altitude": 100.0 if t < 30.0 else 115.0,
    }


def plant_run(plant_fmu: str, commands=manoeuvre) -> dict[str, np.ndarray]:
    with Slave(plant_fmu) as s:
        s.initialize({"environment.windEast": 3.0})
        outputs = [n for n in s.names("output")]
        rows, t = [], 0.0
        for k in range(int(60.0 / STEP) + 1):
            t = k * STEP
            rows.append([t] + s.get_many(outputs))
            if k < int(60.0 / STEP):
                s.set_many(commands(t))
                s.do_step(t, STEP)
    return dict(zip(["time"] + outputs, np.array(rows, dtype=float).T))


def controller_run(plant_fmu: str, controller_fmu: str) -> dict[str, np.ndarray]:
    r = connect_by_name(plant_fmu, controller_fmu, step=STEP, duration=60.0,
                        plant_start={"environment.windEast": 3.0})
    names = [n for n in r.controller if n.startswith(("command.", "model.", "reference.", "error.", "lyapunov"))]
    return {"time": r.time, **{n: r.controller[n].astype(float) for n in names}}


def write(path: Path, run: dict[str, np.ndarray]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(list(run))
        for row in zip(*run.values()):
            w.writerow([repr(float(x)) for x in row])


def read(path: Path) -> dict[str, np.ndarray]:
    with open(path) as f:
        rows = list(csv.reader(f))
    return dict(zip(rows[0], np.array(rows[1:], dtype=float).T))


def runs(plant_fmu: str, controller_fmu: str, plant_6dof_fmu: str) -> dict[str, dict[str, np.ndarray]]:
    return {"UavPlant": plant_run(plant_fmu), "TrackingController": controller_run(plant_fmu, controller_fmu),
            "UavPlant6Dof": plant_run(plant_6dof_fmu, manoeuvre_6dof)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--write", action="store_true", help="rewrite tests/reference/*_ref.csv")
    args = parser.parse_args()
    fmu = ROOT / "target" / "fmu"
    for name, run in runs(str(fmu / "UavPlant.fmu"), str(fmu / "TrackingController.fmu"),
                          str(fmu / "UavPlant6Dof.fmu")).items():
        path = REFERENCE / f"{name}_ref.csv"
        if args.write:
            write(path, run)
            print(f"wrote {path} ({len(run['time'])} rows, {len(run) - 1} signals)")
        else:
            print(f"{name}: {len(run['time'])} rows, {len(run) - 1} signals (use --write to save)")


if __name__ == "__main__":
    main()
