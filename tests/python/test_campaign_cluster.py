"""Campaigns on a Dask cluster started the ordinary way: `dask scheduler` and two `dask worker`
processes (default threads: one per core) on 127.0.0.1, the workers flying with the installed
package and the scheduler importing none of it; a worker killed mid-run; runs that did not fly (not results, a non-zero exit, retried
by --resume); several flights at once in one process (an FMU instance pair per thread)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from uav_track.campaign import run as campaign_run
from uav_track.campaign import runner as campaign
from uav_track.campaign import spec as campaign_spec
from test_campaign import CLI, N_SMALL, SMALL, _wait_for_rows, rows_of, write_spec

BIN = Path(sys.executable).parent
# The small campaign of test_campaign.py (48 runs, half of them refused by the plant) with
# 200 s flights, so that a worker can be killed while runs are in flight.
SPEC = SMALL.replace("duration = 120.0", "duration = 200.0")


@pytest.fixture(scope="module")
def reference(tmp_path_factory, plant_fmu, controller_fmu):
    """The campaign flown on this process's 2-worker LocalCluster: the table every cluster run
    must give byte for byte."""
    folder = tmp_path_factory.mktemp("cluster")
    spec = write_spec(folder, plant_fmu, controller_fmu, SPEC)
    out = folder / "local.csv"
    campaign.run_campaign(campaign_spec.load(str(spec)), str(out), workers=2, progress=False, log=lambda s: None)
    return spec, out


def _stop(process: subprocess.Popen) -> None:
    if process.poll() is None:
        try:
            os.killpg(process.pid, signal.SIGKILL)  # the process and its children (a worker's nanny's)
        except ProcessLookupError:
            pass
    process.wait(timeout=30)


@pytest.fixture
def dask_cluster(tmp_path, request):
    """`dask scheduler` + two `dask worker` processes on 127.0.0.1 (free ports), started in an
    empty folder with a clean environment (no PYTHONPATH: the workers import the installed package).
    Returns (scheduler address, the two worker processes); every process is killed at the end."""
    return _start_cluster(tmp_path, request, workers=2)[:3]


def _start_cluster(tmp_path, request, workers: int):
    home = tmp_path / "cluster-home"
    home.mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "DASK_"))}
    scheduler_file = home / "scheduler.json"
    processes: list[subprocess.Popen] = []
    request.addfinalizer(lambda: [_stop(p) for p in reversed(processes)])

    def start(*args: str, log: str) -> subprocess.Popen:
        with open(home / log, "wb") as f:
            p = subprocess.Popen([str(BIN / "dask"), *args], cwd=home, env=env, stdout=f, stderr=subprocess.STDOUT,
                                 start_new_session=True)
        processes.append(p)
        return p

    start("scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(scheduler_file),
          log="scheduler.log")
    deadline = time.monotonic() + 60
    while not scheduler_file.exists() or not scheduler_file.read_text().strip().endswith("}"):
        assert time.monotonic() < deadline, "the scheduler wrote no scheduler file in 60 s"
        assert processes[0].poll() is None, (home / "scheduler.log").read_text()
        time.sleep(0.1)
    address = json.loads(scheduler_file.read_text())["address"]
    assert address.startswith("tcp://127.0.0.1:")
    processes_of_workers = [start("worker", "--scheduler-file", str(scheduler_file), "--host", "127.0.0.1", "--no-dashboard",
                     "--death-timeout", "60", "--local-directory", str(home / f"w{k}"), log=f"worker{k}.log")
               for k in range(workers)]
    from distributed import Client

    with Client(address, timeout="30s") as client:
        if workers:
            client.wait_for_workers(workers, timeout=60)
        threads = sorted(w["nthreads"] for w in client.scheduler_info()["workers"].values())
    from dask.system import CPU_COUNT

    assert threads == [CPU_COUNT] * workers, threads  # dask worker's default: a thread per core
    return address, processes_of_workers, home, processes[0]


def test_a_scheduler_without_workers_is_refused_in_one_line_and_leaves_no_results(tmp_path, request, plant_fmu,
                                                                                   controller_fmu):
    """`dask scheduler` alone: the runner does not wait for ever; after --wait-for-workers it exits
    with status 2 and one line that says what to start, and leaves no results file behind."""
    address = _start_cluster(tmp_path, request, workers=0)[0]
    spec = write_spec(tmp_path, plant_fmu, controller_fmu, SPEC)
    out = tmp_path / "nobody.csv"
    begin = time.monotonic()
    done = subprocess.run(CLI + ["run", str(spec), "--out", str(out), "--scheduler", address, "--quiet",
                                 "--wait-for-workers", "2"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "has no worker after 2 s" in lines[0] and f"dask worker {address}" in lines[0], lines
    assert time.monotonic() - begin < 60
    assert not out.exists() and not Path(str(out) + ".json").exists()


def test_a_dask_cluster_started_the_ordinary_way_flies_the_campaign_through_a_killed_worker(reference, dask_cluster):
    spec, local = reference
    address, workers, home = dask_cluster
    out = home.parent / "cluster.csv"
    process = subprocess.Popen(CLI + ["run", str(spec), "--out", str(out), "--scheduler", address, "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        written = _wait_for_rows(out, 4, process, timeout=60)
        os.killpg(workers[0].pid, signal.SIGKILL)  # one `dask worker` (nanny and worker process), mid-run
        assert written < N_SMALL
        stdout, stderr = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    assert workers[0].wait(timeout=10) == -signal.SIGKILL
    assert process.returncode == 0, stderr
    assert f"{N_SMALL} runs ({N_SMALL} flown now on 2 workers" in stdout
    # The runs of the killed worker were flown again on the other: the LocalCluster's table.
    assert out.read_bytes() == local.read_bytes()
    rows = rows_of(out)
    assert sum(r["status"] == "failed" and "maxThrust" in r["message"] for r in rows) == N_SMALL // 2
    # The surviving worker flew with the installed package; the scheduler never imported it.
    from distributed import Client

    from uav_track.campaign import run, ship

    with Client(address, timeout="30s") as client:
        flown_by = client.run(ship.ByValue(lambda: __import__("sys").modules["uav_track.campaign.run"].__file__))
        assert list(flown_by.values()) == [run.__file__], flown_by
        assert client.run_on_scheduler(ship.ByValue(lambda: "uav_track" in __import__("sys").modules)) is False


def test_runs_that_did_not_fly_are_no_results_exit_non_zero_and_resume_flies_them(reference, tmp_path):
    """A cluster that retries nothing (allowed-failures = 0) loses the runs of a killed worker:
    they are not written (no `failed` rows), the command exits 3 naming how many and why, and
    --resume flies exactly those, giving the uninterrupted table."""
    import dask
    from distributed import Client, LocalCluster

    spec, local = reference
    out = tmp_path / "lossy.csv"
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}), \
            LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        pids = list(client.run(os.getpid).values())
        process = subprocess.Popen(CLI + ["run", str(spec), "--out", str(out), "--scheduler", cluster.scheduler_address,
                                          "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            _wait_for_rows(out, 4, process, timeout=60)
            os.kill(pids[0], signal.SIGKILL)
            stdout, stderr = process.communicate(timeout=120)
        finally:
            if process.poll() is None:
                process.kill()
                process.communicate()
    assert process.returncode == campaign.EXIT_NOT_FLOWN, (stdout, stderr)
    kept = rows_of(out)
    lost = N_SMALL - len(kept)
    assert lost >= 1
    assert stderr.count("\n") == 1 and "Traceback" not in stderr
    assert f"campaign: {lost} of {N_SMALL} runs did not fly" in stderr and "KilledWorker" in stderr, stderr
    # What was written are flights: every plant refusal is there with its message, no cluster error.
    assert all(r["status"] == "ok" or "maxThrust" in r["message"] for r in kept)
    resumed = subprocess.run(CLI + ["run", str(spec), "--out", str(out), "--workers", "2", "--resume", "--quiet"],
                             capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert f"resuming: {len(kept)} of {N_SMALL} runs" in resumed.stdout and f"({lost} flown now" in resumed.stdout
    assert out.read_bytes() == local.read_bytes()


def test_threads_of_one_process_fly_at_once_each_with_its_own_instance_pair(plant_fmu, controller_fmu):
    blobs = campaign_run.FmuBlob.of(plant_fmu), campaign_run.FmuBlob.of(controller_fmu)
    scenario = {"step": 0.2, "duration": 60.0, "settle": 30.0, "bound": 10.0}
    tasks = [{"run": k, "plant": {"environment.windEast": float(k), "environment.turbulence": True,
                                  "environment.turbulenceSeed": k + 1}, "controller": {}, "name_map": {},
              "scenario": scenario} for k in range(6)]
    try:
        alone = [campaign_run.fly(*blobs, t) for t in tasks]
        before = campaign_run.counters["instantiations"]
        results: dict[int, dict] = {}
        barrier = threading.Barrier(3)

        def worker(mine):
            barrier.wait()
            for t in mine:
                results[t["run"]] = campaign_run.fly(*(b.wire() for b in blobs), t)

        threads = [threading.Thread(target=worker, args=(tasks[k::3],)) for k in range(3)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=120)
        assert not any(t.is_alive() for t in threads)
        # One new pair per thread (the main thread's is kept), and every flight as flown alone.
        assert campaign_run.counters["instantiations"] - before == 3
        for k, want in enumerate(alone):
            got = results[k]
            assert got["status"] == "ok", got
            assert {m: got[m] for m in campaign_run.METRICS} == {m: want[m] for m in campaign_run.METRICS}
        assert len({alone[k]["max_distance"] for k in range(6)}) == 6
    finally:
        campaign_run.forget()


def test_a_worker_whose_package_is_not_the_clients_flies_nothing():
    """A task as the scheduler and a worker receive it (pickled by value) checks the client's
    code version against the worker's installed package before it flies."""
    import pickle

    from uav_track.campaign import ship

    fly = pickle.loads(pickle.dumps(ship.remote("fly")))
    with pytest.raises(RuntimeError, match=r"this worker's uav_track \(.*\) is not the client's \(code 000000000000\)"):
        fly("0" * 64, None, None, {})
    assert len(ship.code_version()) == 64 and ship.code_version() == ship.code_version(ship.PACKAGE)


def test_a_killed_scheduler_stops_the_campaign_non_zero_and_resume_flies_the_rest(reference, tmp_path, request):
    """The scheduler dies mid-run: the runner stops with a non-zero status instead of waiting for
    ever, every row it wrote is a whole result, and --resume on another cluster flies the rest to
    the LocalCluster's table."""
    spec, local = reference
    address, _, _, scheduler = _start_cluster(tmp_path, request, workers=2)
    out = tmp_path / "cut.csv"
    process = subprocess.Popen(CLI + ["run", str(spec), "--out", str(out), "--scheduler", address, "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        written = _wait_for_rows(out, 4, process, timeout=60)
        os.killpg(scheduler.pid, signal.SIGKILL)
        stdout, stderr = process.communicate(timeout=240)
    finally:
        if process.poll() is None:
            process.kill()
            process.communicate()
    # Exit 3 and one line: how many did not fly and why (the lost scheduler), as for any run
    # that never flew.
    assert process.returncode == 3, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and "did not fly" in lines[0] and "scheduler" in lines[0], lines
    kept = rows_of(out)
    assert written <= len(kept) < N_SMALL
    done = subprocess.run(CLI + ["run", str(spec), "--out", str(out), "--resume", "--workers", "2", "--quiet"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    by_run = lambda rows: sorted(rows, key=lambda r: int(r["run"]))  # noqa: E731
    assert by_run(rows_of(out)) == by_run(rows_of(local))
