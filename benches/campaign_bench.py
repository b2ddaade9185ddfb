#!/usr/bin/env python3
"""Campaign throughput on Dask: N runs of the paper's 300 s flight at 5 Hz (h = 0.2 s) on a
LocalCluster of 1 worker, then of 2 workers (or the --workers list); wall time, runs per second
per worker, and the speed-up over 1 worker.

    .venv/bin/python benches/campaign_bench.py                 # 1000 runs (after fmu-build)
    .venv/bin/python benches/campaign_bench.py --runs 100      # a quick check

The runs are random winds (0..6 m/s from any direction) with light turbulence of a seed per
run (Latin hypercube, seed 1), flown through uav_track.campaign.runner's run_campaign exactly as the
command does. "CPU per run" is the workers' process time per flight (what a run costs, whatever
the load). "flying" is the time from the first task to the last result (the cluster is up);
"total" includes starting and stopping the LocalCluster. On a machine shared with other work
the figures drop, and the speed-up with them: measure on a quiet machine.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
from uav_track.campaign import runner as campaign
from uav_track.campaign import spec as campaign_spec

SPEC = """\
[fmus]
plant = "{fmu}/UavPlant.fmu"
controller = "{fmu}/TrackingController.fmu"
[scenario]
step = 0.2
duration = 300.0
[sampling]
method = "lhs"
seed = 1
runs = {runs}
seed_to = ["plant.environment.turbulenceSeed"]
[fixed]
"plant.environment.turbulence" = true
"controller.trajectory.allowInfeasible" = true   # fly winds above 5 m/s too (the orbit then needs < 10 m/s airspeed)
[factors]
"wind.speed" = {{ distribution = "uniform", low = 0.0, high = 6.0 }}
"wind.from" = {{ distribution = "uniform", low = 0.0, high = 360.0 }}
"""


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--workers", default="1,2", help="comma-separated worker counts (default 1,2)")
    parser.add_argument("--fmu-dir", default=os.path.join(ROOT, "target", "fmu"))
    args = parser.parse_args(argv)
    counts = [int(w) for w in args.workers.split(",")]
    with tempfile.TemporaryDirectory() as folder:
        spec = os.path.join(folder, "bench.toml")
        with open(spec, "w") as f:
            f.write(SPEC.format(fmu=os.path.abspath(args.fmu_dir), runs=args.runs))
        c = campaign_spec.load(spec)
        print(f"{args.runs} runs of 300 s at h = 0.2 s (1500 steps each); {os.cpu_count()} cores; load average "
              f"{os.getloadavg()[0]:.1f} before the first measurement")
        results = {}
        for n in counts:
            out = os.path.join(folder, f"w{n}.csv")
            begin = time.perf_counter()
            summary = campaign.run_campaign(c, out, workers=n, overwrite=True, progress=False, log=lambda s: None)
            total = time.perf_counter() - begin
            results[n] = summary["flying"]
            cpu = sum(p["cpu"] for p in summary["processes"].values()) / max(summary["flown"], 1)
            print(f"  {n} worker(s): flying {summary['flying']:7.1f} s, total {total:7.1f} s, "
                  f"{args.runs / summary['flying'] / n:5.2f} runs/s per worker, CPU {cpu:.3f} s per run in the workers, "
                  f"{summary['failed']} failed, load average {os.getloadavg()[0]:.1f}")
        if 1 in results:
            for n in counts:
                if n != 1:
                    print(f"  speed-up 1 -> {n} workers: {results[1] / results[n]:.2f}x")
        print(f"load average after: {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
