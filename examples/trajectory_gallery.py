"""Every trajectory kind flown through the packaged FMUs, in one picture: a top-down view of each
(true curve and the flown path) and the tracking error |eta - eta_d| of all of them over time.

    .venv/bin/python examples/trajectory_gallery.py            # writes docs/trajectory_gallery.png

UavPlant at 5 Hz in 3 m/s of wind from the west, 300 s; the true curves come from
uav_track.trajectory_curves (written from the kinds' definitions, not from the controller);
`input` is TrajectoryGenerator.fmu's figure-eight, stepped in the same master loop.
"""

from __future__ import annotations

import os
import tempfile

import numpy as np

from uav_track import trajectory_curves as curves
from uav_track.master import connect_by_name, fly_generated
from uav_track.parameter_sets import paper_scenario

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FMU = os.path.join(ROOT, "target", "fmu")
WIND = paper_scenario().wind()  # 3 m/s from the west
STEP, DURATION = 0.2, 300.0
POSITION = ["position.north", "position.east", "position.down"]


def fly(start):
    r = connect_by_name(os.path.join(FMU, "UavPlant.fmu"), os.path.join(FMU, "TrackingController.fmu"),
                        step=STEP, duration=DURATION, plant_start=WIND, controller_start=start)
    return r.time, np.column_stack([r.plant[n] for n in POSITION])


def fly_input():
    return fly_generated(os.path.join(FMU, "UavPlant.fmu"), os.path.join(FMU, "TrackingController.fmu"),
                         os.path.join(FMU, "TrajectoryGenerator.fmu"), STEP, DURATION, WIND)


def main():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = tempfile.mkdtemp()
    csv = os.path.join(folder, "weave.csv")
    sampled = np.arange(0.0, DURATION + 0.5, 1.0)
    curves.write_csv(csv, sampled, curves.weave(sampled))
    runs = [
        ("inclinedOrbit", lambda: fly({}), curves.inclined_orbit),
        ("line (course 0.3 rad, climb 0.5 m/s)", lambda: fly({"trajectory.kind": "line", "trajectory.course": 0.3,
                                                             "trajectory.climbRate": 0.5}),
         lambda t: curves.line(t, course=0.3, climb_rate=0.5)),
        ("racetrack", lambda: fly({"trajectory.kind": "racetrack"}), curves.racetrack),
        ("figureEight", lambda: fly({"trajectory.kind": "figureEight"}), curves.figure_eight),
        ("file (weave, 1 s waypoints)", lambda: fly({"trajectory.kind": "file", "trajectory.file": csv}), curves.weave),
        ("input (TrajectoryGenerator.fmu)", fly_input, lambda t: curves.figure_eight(t, amplitude=0.0)),
    ]
    fig = plt.figure(figsize=(15, 11))
    grid = fig.add_gridspec(3, 3, height_ratios=[1, 1, 0.8])
    errors = fig.add_subplot(grid[2, :])
    for k, (name, run, truth) in enumerate(runs):
        t, eta = run()
        eta_d = truth(t)
        d = np.linalg.norm(eta - eta_d, axis=1)
        worst = d[t >= 170.0].max()
        print(f"{name:40s} max |eta - eta_d| 170-300 s = {worst:.2f} m")
        ax = fig.add_subplot(grid[k // 3, k % 3])
        ax.plot(eta_d[:, 1], eta_d[:, 0], "k--", lw=1, label="eta_d (true curve)")
        ax.plot(eta[:, 1], eta[:, 0], "C0", lw=1.2, label="flown")
        ax.plot(eta[0, 1], eta[0, 0], "C3o", ms=4)
        ax.set_title(f"{name}\nmax error after 170 s: {worst:.2f} m", fontsize=10)
        ax.set_xlabel("east (m)")
        ax.set_ylabel("north (m)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=8, loc="lower left")
        errors.semilogy(t, np.maximum(d, 1e-3), lw=1, label=name)
    errors.axvline(170.0, color="grey", lw=0.8)
    errors.axhline(3.0, color="C3", lw=0.8, ls=":")
    errors.set_xlabel("t (s)")
    errors.set_ylabel("|eta - eta_d| (m)")
    errors.set_title("Tracking error of every kind (UavPlant at 5 Hz, 3 m/s wind from the west); dotted: 3 m")
    errors.legend(fontsize=8, ncol=3)
    errors.grid(alpha=0.3)
    fig.tight_layout()
    out = os.path.join(ROOT, "docs", "trajectory_gallery.png")
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
