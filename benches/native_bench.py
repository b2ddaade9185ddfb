#!/usr/bin/env python3
"""Native stepping against a plain fmpy loop, side by side in one run: N runs of the paper's
300 s flight at 5 Hz (benches/campaign_bench.py's campaign: random winds 0-6 m/s with light
turbulence) flown (1) one by one in this process through the fmpy master (``campaign_run.fly``,
no Dask) and (2) as a campaign on a 2-worker LocalCluster through the native master
(``campaign.run_campaign(..., master="native")``: a ``uav-track-master --serve`` per worker
thread); the speed-up of (2) over (1) (target >= 6x) and whether every run's metrics are the
same (they must be, bit for bit). Then the CPU per flight of the native loop on the paper's
scenario (3 m/s wind, no turbulence; one server, after a warm-up) against the FMUs' own time:
criterion's fmi2DoStep figures of both FMUs at h = 0.2 s (``cargo bench --bench fmi_step``,
run here unless --no-criterion) x 1500 steps (target within 1.3x).

    .venv/bin/python benches/native_bench.py               # 1000 runs (the documented run)
    .venv/bin/python benches/native_bench.py --runs 100    # a quick check

Needs ``cargo build --release`` (the uav-track-master binary) and ``cargo run --release -p
fmu-build``. On a machine shared with other work the wall times move with the load (printed).
"""

from __future__ import annotations

import argparse
import csv
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
import campaign_bench  # beside this script

from uav_track import native_master
from uav_track.campaign import run as campaign_run
from uav_track.campaign import runner as campaign
from uav_track.campaign import spec as campaign_spec

STEPS = 1500  # 300 s at 0.2 s


def criterion_do_step_ns() -> dict[str, float]:
    """Mean ns per fmi2DoStep at h = 0.2 s of TrackingController and UavPlant (criterion)."""
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    subprocess.run(["cargo", "bench", "--quiet", "--bench", "fmi_step", "--",
                    r"^(TrackingController|UavPlant) fmi2DoStep/0\.2$"], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL)
    out = {}
    for name in ("TrackingController", "UavPlant"):
        found = glob.glob(os.path.join(target, "criterion", f"{name} fmi2DoStep", "0.2", "new", "estimates.json"))
        with open(found[0]) as f:
            out[name] = json.load(f)["mean"]["point_estimate"]
    return out


def native_cpu_per_flight(flights: int = 40) -> float:
    """Median CPU seconds of the server per paper-scenario flight (300 s, 3 m/s wind)."""
    run = {"run": 0, "scenario": {"step": 0.2, "duration": 300.0, "settle": 170.0, "bound": 10.0},
           "name_map": {}, "plant": {"environment.windEast": 3.0}, "controller": {}}
    fmu = os.path.join(ROOT, "target", "fmu")
    plant, controller = os.path.join(fmu, "UavPlant.fmu"), os.path.join(fmu, "TrackingController.fmu")
    with native_master.Master() as server:
        for _ in range(3):  # extraction, loading, first instantiation
            server.request(plant, controller, run)
        cpus = [server.request(plant, controller, {**run, "run": k})["cpu"] for k in range(flights)]
    return statistics.median(cpus)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--no-criterion", action="store_true", help="skip the criterion figures")
    args = parser.parse_args(argv)
    fmu = os.path.join(ROOT, "target", "fmu")
    with tempfile.TemporaryDirectory() as folder:
        spec = os.path.join(folder, "bench.toml")
        with open(spec, "w") as f:
            f.write(campaign_bench.SPEC.format(fmu=os.path.abspath(fmu), runs=args.runs))
        c = campaign_spec.load(spec)
        print(f"{args.runs} runs of 300 s at h = 0.2 s ({STEPS} steps each); {os.cpu_count()} cores; "
              f"load average {os.getloadavg()[0]:.1f} before; commit {_commit()}")

        blobs = campaign_run.FmuBlob.of(c.plant_fmu), campaign_run.FmuBlob.of(c.controller_fmu)
        base = {"scenario": c.scenario, "name_map": c.name_map}
        fmpy_rows = {}
        begin, cpu = time.perf_counter(), time.process_time()
        for r in c.runs:
            row = campaign_run.fly(*blobs, {**base, "run": r.run, "plant": r.plant, "controller": r.controller})
            fmpy_rows[r.run] = row
        fmpy_wall, fmpy_cpu = time.perf_counter() - begin, time.process_time() - cpu
        campaign_run.forget()
        print(f"  fmpy, one by one in one process: {fmpy_wall:7.1f} s wall, {fmpy_cpu / args.runs:.4f} s CPU per run, "
              f"{sum(r['status'] != 'ok' for r in fmpy_rows.values())} failed, load average {os.getloadavg()[0]:.1f}")

        out = os.path.join(folder, "native.csv")
        begin = time.perf_counter()
        summary = campaign.run_campaign(c, out, workers=args.workers, overwrite=True, progress=False,
                                        log=lambda s: None, master="native")
        total = time.perf_counter() - begin
        cpu = sum(p["cpu"] for p in summary["processes"].values()) / max(summary["flown"], 1)
        print(f"  native on {args.workers} Dask workers: flying {summary['flying']:7.1f} s, total {total:7.1f} s, "
              f"CPU {cpu:.4f} s per run in the workers (Python + server), {summary['failed']} failed, "
              f"load average {os.getloadavg()[0]:.1f}")
        print(f"  speed-up of native on {args.workers} workers (flying) over the fmpy loop: "
              f"{fmpy_wall / summary['flying']:.2f}x (target >= 6x)")
        with open(out, newline="") as f:
            native_rows = {int(row["run"]): row for row in csv.DictReader(f)}
        same = sum(all(native_rows[k][m] == campaign._cell(fmpy_rows[k].get(m)) for m in campaign_run.METRICS)
                   and native_rows[k]["status"] == fmpy_rows[k]["status"] for k in fmpy_rows)
        print(f"  runs whose status and {len(campaign_run.METRICS)} metrics are identical under both masters: "
              f"{same} of {len(fmpy_rows)}")

    native = native_cpu_per_flight()
    print(f"paper scenario (3 m/s wind), native loop: {native * 1e3:.1f} ms CPU per flight (median of 40, one server)")
    if not args.no_criterion:
        ns = criterion_do_step_ns()
        own = (ns["TrackingController"] + ns["UavPlant"]) * 1e-9 * STEPS
        print(f"  criterion fmi2DoStep at 0.2 s: TrackingController {ns['TrackingController'] / 1e3:.2f} us, "
              f"UavPlant {ns['UavPlant'] / 1e3:.2f} us; x {STEPS} steps = {own * 1e3:.1f} ms")
        print(f"  native loop / FMUs' own time: {native / own:.2f}x (target <= 1.3x); "
              f"load average {os.getloadavg()[0]:.1f}")
    return 0


def _commit() -> str:
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                              text=True).stdout.strip() or "?"
    except OSError:
        return "?"


if __name__ == "__main__":
    sys.exit(main())
