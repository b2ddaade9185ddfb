#!/usr/bin/env python3
"""Robustness campaigns: many closed-loop flights of the packaged FMUs on Dask, and their report.

    uav-track campaign run SPEC [--out FILE] [--workers N | --scheduler ADDRESS] [--resume] [--seed N]
    uav-track campaign check SPEC
    uav-track campaign report RESULTS [--out DIR]

``run`` reads a spec (TOML, see ``uav_track.campaign.spec`` and ``examples/campaign_winds.toml``),
validates all of it against the FMUs' model descriptions before any run, and flies every run on a
Dask cluster: by default a ``LocalCluster`` with one single-threaded worker process per core,
started and stopped here; ``--scheduler ADDRESS`` uses an existing cluster instead (the FMUs are
sent to it: no shared file system is needed). Results are appended to a CSV
file (default ``out/campaign/<spec>.csv``) as they arrive, one row per run: run index, seed,
status, pass, the inputs, the FMU parameters set, the metrics (``uav_track.campaign.run``), the
failure message, the FMU GUIDs and the campaign's fingerprint. When every run is done the file
is rewritten in run order, so the same spec and seed give the same file. ``--resume`` continues a
campaign that was killed: the runs already in the file are kept, the others flown. A run that
never flew (a worker lost after the retries, a task the cluster could not deliver) is no row:
``run`` exits with status 3 naming how many and the first error, and ``--resume`` flies them.
Any Dask cluster works whose workers have the package installed: the FMUs travel as data, and
the scheduler imports none of our modules (``uav_track.campaign.ship``; ``docs/campaign-cluster.md``).
Beside it, ``<results>.json`` records the spec, factors, scenario and FMU paths for the report.

``check`` validates a spec and prints how many runs it has. ``report`` turns a results file into
``report.html`` and ``report.png`` (``uav_track.campaign.report``).

Run through ``scripts/campaign.sh``, which builds the FMUs and the Python environment first.
"""

from __future__ import annotations

import csv
import json
import math
import os
import sys
import time
from typing import Any, Callable

from uav_track.arguments import OneLineParser, integer, number
from uav_track.campaign import run as campaign_run
from uav_track.campaign import ship as campaign_ship
from uav_track.campaign import spec as campaign_spec
from uav_track.campaign.run import METRICS, FmuBlob
from uav_track.campaign.spec import Campaign, SpecError
from uav_track.paths import ROOT

HERE = os.path.dirname(os.path.abspath(__file__))
HEAD = ["run", "seed", "status", "pass"]
TAIL = ["reference", "message", "plant_guid", "controller_guid", "campaign"]
#: Exit status of `run` when some runs did not fly (2: bad arguments or spec, 130: interrupted).
EXIT_NOT_FLOWN = 3
#: Runs per task graph sent to the scheduler.
SUBMIT_CHUNK = 2000


#: How long a campaign waits for the first worker of an existing scheduler, s.
WAIT_FOR_WORKERS = 60.0


class CampaignError(RuntimeError):
    """A campaign that cannot start or continue (one line for the user)."""


def columns(campaign: Campaign) -> list[str]:
    params = [c for c in campaign.parameter_columns() if c not in campaign.factor_names]
    return HEAD + campaign.factor_names + params + list(METRICS) + TAIL


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):  # also numpy floats, whose repr is not a number
        return repr(float(value))
    return str(value)


def read_rows(path: str) -> tuple[list[str], list[dict[str, str]]]:
    """Header and complete rows of a results file; a last line cut off by a kill is dropped
    (and cut from the file, so that appending goes on cleanly)."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.rfind(b"\n") + 1
    if end < len(data):
        with open(path, "r+b") as f:
            f.truncate(end)
        data = data[:end]
    reader = csv.reader(data.decode("utf-8").splitlines())
    header = next(reader, [])
    rows = [dict(zip(header, r)) for r in reader if len(r) == len(header)]
    return header, rows


#: The progress line: a 30-character bar of '#' and '.', runs done of all, failures and pass rate
#: (tqdm's postfix), runs per second.
PROGRESS_FORMAT = "[{bar:30}] {n_fmt}/{total_fmt} runs{postfix}, {rate_fmt}"


def _progress_printer(total: int, stream=None) -> Callable[[int, int, int, bool], None]:
    """A progress line for ``total`` runs (tqdm): redrawn at most every 0.2 s on a terminal,
    written as a line of its own every 10 s (and at the end) in a log."""
    from tqdm import tqdm

    stream = stream or sys.stdout
    options = dict(total=total, unit=" runs", bar_format=PROGRESS_FORMAT, ascii=".#")

    def postfix(done: int, failed: int, passed: int) -> str:
        rate = f"{100.0 * passed / done:5.1f} %" if done else "  -  "
        return f"{failed} failed, pass rate {rate}"

    if stream.isatty():
        bar = tqdm(file=stream, mininterval=0.2, postfix=postfix(0, 0, 0), **options)

        def show(done: int, failed: int, passed: int, final: bool = False) -> None:
            bar.set_postfix_str(postfix(done, failed, passed), refresh=False)
            bar.update(done - bar.n)
            if final:
                bar.close()

        return show
    last = [0.0]
    started = time.perf_counter()

    def log(done: int, failed: int, passed: int, final: bool = False) -> None:
        now = time.perf_counter()
        if not (final or now - last[0] > 10.0):
            return
        last[0] = now
        stream.write(tqdm.format_meter(done, elapsed=now - started, postfix=postfix(done, failed, passed), **options)
                     + "\n")
        stream.flush()

    return log


def run_campaign(
    campaign: Campaign,
    out: str,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    resume: bool = False,
    overwrite: bool = False,
    progress: bool = True,
    log: Callable[[str], None] = print,
    master: str = "fmpy",
    wait_for_workers: float = WAIT_FOR_WORKERS,
) -> dict[str, Any]:
    """Flies every run of ``campaign`` not yet in ``out``; returns a summary dict (runs, flown,
    failed, passed, wall time, the time from the cluster being up to the last result, workers,
    the per-worker-process counters). ``master="native"`` flies through the native master
    (``uav_track.native_master``; its binary must exist on the workers' machines). An existing
    scheduler with no worker after ``wait_for_workers`` seconds is refused (nothing flown, exit
    status 2), not waited on for ever."""
    from dask import config as dask_config
    from distributed import Client, LocalCluster, as_completed

    blobs = FmuBlob.of(campaign.plant_fmu), FmuBlob.of(campaign.controller_fmu)
    fingerprint = campaign.fingerprint((blobs[0].sha256, blobs[1].sha256))
    header = columns(campaign)
    done: set[int] = set()
    counts = {"failed": 0, "passed": 0}
    if os.path.exists(out) and os.path.getsize(out) > 0:
        if not resume and not overwrite:
            raise CampaignError(f"{out} exists: --resume continues that campaign, --overwrite starts it again")
        if resume:
            old_header, rows = read_rows(out)
            if old_header != header or any(r["campaign"] != fingerprint for r in rows):
                raise CampaignError(f"{out} holds another campaign (spec, seed or FMUs changed): "
                                    "use another --out, or --overwrite")
            for r in rows:
                if int(r["run"]) in done:
                    raise CampaignError(f"{out}: run {r['run']} appears twice")
                done.add(int(r["run"]))
                counts["failed"] += r["status"] != "ok"
                counts["passed"] += r["pass"] == "true"
    if not done:
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        with open(out, "w", newline="") as f:
            csv.writer(f).writerow(header)
    with open(out + ".json", "w") as f:
        json.dump({"spec": os.path.abspath(campaign.path), "fingerprint": fingerprint, "factors": campaign.factor_names,
                   "scenario": campaign.scenario, "plant_fmu": campaign.plant_fmu,
                   "controller_fmu": campaign.controller_fmu, "name_map": campaign.name_map,
                   "method": campaign.method, "seed": campaign.seed, "runs": len(campaign.runs)}, f, indent=2)
    pending = [r for r in campaign.runs if r.run not in done]
    summary = {"runs": len(campaign.runs), "already": len(done), "flown": 0, "workers": 0, "processes": {},
               "not_flown": 0, "first_error": None}
    if done:
        log(f"resuming: {len(done)} of {len(campaign.runs)} runs are in {out}")
    started = time.perf_counter()
    show = _progress_printer(len(campaign.runs)) if progress else (lambda *a, **k: None)
    cluster = None

    def forget_new_results() -> None:
        """Nothing flown on a cluster that is not there: no results file to --resume or
        --overwrite next time."""
        if not done:
            for path in (out, out + ".json"):
                os.remove(path)

    # A run is retried after up to two worker deaths; after the third it did not fly (not a
    # result: --resume flies it). An existing cluster applies its own allowed-failures.
    with dask_config.set({"distributed.scheduler.allowed-failures": 2}):
        if scheduler:
            try:
                client = Client(scheduler, timeout="20s")
            except (ValueError, TypeError, OSError) as e:  # an unknown address scheme, no scheduler there
                forget_new_results()
                if isinstance(e, OSError):
                    raise
                raise CampaignError(f"--scheduler {scheduler}: {e}") from None
            try:
                client.wait_for_workers(1, timeout=wait_for_workers)
            except TimeoutError:
                client.close()
                forget_new_results()
                raise CampaignError(f"--scheduler {scheduler} has no worker after {wait_for_workers:g} s: start one "
                                    f"with `dask worker {scheduler}` in the project's environment "
                                    "(docs/campaign-cluster.md), or wait longer with --wait-for-workers") from None
        else:
            n = workers or len(os.sched_getaffinity(0))
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0",
                                   silence_logs=50)
            client = Client(cluster)
    try:
        summary["workers"] = len(client.scheduler_info()["workers"])
        if progress:
            log(f"{summary['workers']} Dask workers; dashboard {client.dashboard_link} (if bokeh is installed)")
        flying = time.perf_counter()
        # The FMUs travel as data, each one future; the task functions by value, so the
        # scheduler needs none of our code; the workers fly with the installed package, the
        # same code as this one (campaign/ship.py).
        version = campaign_ship.code_version()
        hold = campaign_ship.hold()
        futures_blobs = [client.submit(hold, b.wire(), key=f"fmu-{b.sha256}", pure=False) for b in blobs]
        fly = campaign_ship.remote("fly")
        base = {"scenario": campaign.scenario, "name_map": campaign.name_map}
        if master == "native":
            from uav_track import native_master

            base.update(master="native", master_binary=native_master.binary())
        elif master != "fmpy":
            raise CampaignError(f"master must be 'fmpy' or 'native', got {master!r}")
        futures = {}
        # In graphs of SUBMIT_CHUNK runs: the callable (3.4 kB pickled) once per graph, not per
        # run, and no graph large enough for Dask's large-graph warning.
        for start in range(0, len(pending), SUBMIT_CHUNK):
            chunk = pending[start:start + SUBMIT_CHUNK]
            tasks = [{**base, "run": r.run, "plant": r.plant, "controller": r.controller} for r in chunk]
            n = len(chunk)
            submitted = client.map(fly, [version] * n, [futures_blobs[0]] * n, [futures_blobs[1]] * n, tasks,
                                   key=[f"run-{fingerprint}-{r.run}" for r in chunk], pure=False)
            futures.update(zip(submitted, chunk))
        show(len(done), counts["failed"], counts["passed"])
        with open(out, "a", newline="") as f:
            writer = csv.writer(f)
            for future in as_completed(list(futures)):
                r = futures.pop(future)
                try:
                    result = future.result()
                except Exception as e:
                    # The run never flew (a lost worker after the retries, a task the cluster
                    # could not deliver or unpickle, ...): not a result; --resume flies it.
                    summary["not_flown"] += 1
                    if summary["first_error"] is None:
                        text = " ".join(str(e).split())
                        summary["first_error"] = f"run {r.run}: {type(e).__name__}" + (f": {text}" if text else "")
                    continue
                process = result.pop("_process", None)
                if process:
                    summary["processes"][process["pid"]] = process
                row = _row(campaign, r, result, blobs, fingerprint)
                writer.writerow([_cell(row.get(c)) for c in header])
                f.flush()
                done.add(r.run)
                summary["flown"] += 1
                counts["failed"] += row["status"] != "ok"
                counts["passed"] += bool(row["pass"])
                show(len(done), counts["failed"], counts["passed"])
        show(len(done), counts["failed"], counts["passed"], final=True)
        summary["flying"] = time.perf_counter() - flying
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    _sort(out)
    summary.update(counts, wall=time.perf_counter() - started, done=len(done))
    return summary


def _row(campaign: Campaign, r, result: dict, blobs, fingerprint: str) -> dict[str, Any]:
    row: dict[str, Any] = {"run": r.run, "seed": r.seed, **r.inputs}
    for side in ("plant", "controller"):
        for name, value in getattr(r, side).items():
            row.setdefault(f"{side}.{name}", value)
    ok = result.get("status") == "ok"
    row.update({k: result.get(k) for k in METRICS})
    row.update(
        status="ok" if ok else "failed",
        reference=result.get("reference", ""),
        message=result.get("message", ""),
        plant_guid=blobs[0].guid,
        controller_guid=blobs[1].guid,
        campaign=fingerprint,
    )
    row["pass"] = bool(ok and result["max_distance"] <= campaign.scenario["bound"])
    return row


def _sort(out: str) -> None:
    """Rewrites the results in run order (atomically), so a campaign's file does not depend on
    which worker finished first."""
    header, rows = read_rows(out)
    rows.sort(key=lambda r: int(r["run"]))
    tmp = out + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([r[c] for c in header])
    os.replace(tmp, out)


# ---- command line -------------------------------------------------------------------------------


def main(argv=None, prog=None) -> int:
    parser = OneLineParser(prog=prog or "campaign", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    run = sub.add_parser("run", help="fly a campaign")
    run.add_argument("spec", help="campaign spec (TOML)")
    run.add_argument("--out", help="results CSV (default out/campaign/<spec name>.csv)")
    group = run.add_mutually_exclusive_group()
    group.add_argument("--workers", type=integer(1), help="LocalCluster worker processes (default: one per core)")
    group.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://host:8786")
    run.add_argument("--wait-for-workers", type=number("positive"), default=WAIT_FOR_WORKERS, metavar="SECONDS",
                     help=f"with --scheduler: how long to wait for its first worker (default {WAIT_FOR_WORKERS:g})")
    again = run.add_mutually_exclusive_group()
    again.add_argument("--resume", action="store_true", help="continue the campaign in --out")
    again.add_argument("--overwrite", action="store_true", help="start again even if --out exists")
    run.add_argument("--seed", type=integer(0), help="override sampling.seed")
    run.add_argument("--quiet", action="store_true", help="no progress line")
    run.add_argument("--master", choices=("fmpy", "native"), default="fmpy",
                     help="the stepping loop: fmpy (default, the reference) or the native uav-track-master")
    check = sub.add_parser("check", help="validate a spec and count its runs")
    check.add_argument("spec")
    check.add_argument("--seed", type=integer(0))
    report = sub.add_parser("report", help="HTML and PNG report of a results file")
    report.add_argument("results", help="results CSV of `campaign run`")
    report.add_argument("--out", help="report folder (default: <results without .csv>-report/)")
    args = parser.parse_args(argv)

    if args.command == "report":
        from uav_track.campaign import report as campaign_report

        try:
            html = campaign_report.write_report(args.results, args.out)
        except campaign_report.ReportError as e:
            print(f"campaign: {e}", file=sys.stderr)
            return 2
        print("\n".join(campaign_report.summary_lines(args.results)))
        print(f"wrote {html}\nwrote {os.path.join(os.path.dirname(html), 'report.png')}")
        return 0

    try:
        campaign = campaign_spec.load(args.spec, seed=args.seed)
    except SpecError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    if args.command == "check":
        print(f"{args.spec}: {len(campaign.runs)} runs ({campaign.method}, seed {campaign.seed}), "
              f"factors: {', '.join(campaign.factor_names)}")
        return 0
    out = args.out or os.path.join(ROOT, "out", "campaign", os.path.splitext(os.path.basename(args.spec))[0] + ".csv")
    s = campaign.scenario
    print(f"{len(campaign.runs)} runs of {s['duration']:g} s at h = {s['step']:g} s "
          f"({campaign.method}, seed {campaign.seed}) -> {out}", flush=True)
    # Dask's own logs (e.g. a traceback per reconnection attempt when the scheduler is gone):
    # what they mean is in the summary and the exit status (the embedded LocalCluster is
    # silenced the same way).
    import logging

    import distributed  # noqa: F401  (sets up its loggers, some with their own levels)

    for name in [n for n in logging.root.manager.loggerDict if n == "distributed" or n.startswith("distributed.")]:
        logging.getLogger(name).setLevel(logging.CRITICAL)
    try:
        summary = run_campaign(campaign, out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                               overwrite=args.overwrite, progress=not args.quiet, master=args.master,
                               wait_for_workers=args.wait_for_workers)
    except CampaignError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"campaign: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\ncampaign: interrupted; the runs done are in {out}; --resume continues", file=sys.stderr)
        return 130
    done = summary["done"]
    print(f"{done} runs ({summary['flown']} flown now on {summary['workers']} workers in {summary['wall']:.1f} s), "
          f"{summary['failed']} failed, {summary['passed']} passed the {s['bound']:g} m bound "
          f"({100.0 * summary['passed'] / max(done, 1):.1f} %)\nwrote {out}")
    if summary["not_flown"]:
        print(f"campaign: {summary['not_flown']} of {summary['runs']} runs did not fly (cluster errors, not results; "
              f"--resume flies them); first: {summary['first_error']}", file=sys.stderr)
        return EXIT_NOT_FLOWN
    return 0


if __name__ == "__main__":
    sys.exit(main())
