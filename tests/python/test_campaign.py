"""Campaigns on Dask (examples/campaign*.py): spec validation with line numbers, sampling, the
results table, determinism, --resume after a kill, a worker killed mid-run, a run the plant
refuses, the report and its replay command. Short flights on 2-worker LocalClusters."""

from __future__ import annotations

import csv
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from uav_track.campaign import run as campaign_run
from uav_track.campaign import runner as campaign
from uav_track.campaign import spec as campaign_spec
from uav_track.campaign.spec import SpecError
from uav_track.master import inclined_orbit, wind_vector
from uav_track.parameter_sets import read_parameter_set

ROOT = Path(__file__).resolve().parents[2]
CLI = [sys.executable, "-m", "uav_track", "campaign"]
MAIN_JOB = [sys.executable, "-m", "uav_track", "fly"]

# 2 thrust limits (0.1 N: the plant refuses to trim, a failure) x 2 wind speeds x 4 directions
# x 3 seeds = 48 runs of 120 s.
SMALL = """\
[fmus]
plant = "{plant}"
controller = "{controller}"

[scenario]
step = 0.2
duration = 120.0
settle = 90.0
bound = 10.0

[sampling]
method = "grid"
seed = 11

[fixed]
"plant.environment.turbulence" = true

[factors]
"plant.airframe.maxThrust" = {{ values = [10.0, 0.1] }}
"wind.speed" = {{ values = [2, 5] }}
"wind.from" = {{ range = [0, 270], step = 90 }}
"plant.environment.turbulenceSeed" = {{ range = [1, 3] }}
"""
N_SMALL = 48


def write_spec(folder: Path, plant_fmu: str, controller_fmu: str, text: str = SMALL, name: str = "spec.toml") -> Path:
    path = folder / name
    path.write_text(text.format(plant=plant_fmu, controller=controller_fmu))
    return path


def rows_of(path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def fresh(tmp_path_factory, plant_fmu, controller_fmu):
    """The small campaign flown once, uninterrupted, in this process's 2-worker LocalCluster."""
    folder = tmp_path_factory.mktemp("campaign")
    spec = write_spec(folder, plant_fmu, controller_fmu)
    out = folder / "fresh.csv"
    summary = campaign.run_campaign(campaign_spec.load(str(spec)), str(out), workers=2, progress=False, log=lambda s: None)
    return spec, out, summary


# ---- the spec -----------------------------------------------------------------------------------


BAD_SPECS = [
    # (what is wrong, replace this line of SMALL, with this, the message must match, on this line)
    ("unknown parameter", '"wind.speed" = {{ values = [2, 5] }}', '"plant.environment.windSpeed" = [1, 2]',
     r"plant FMU has no variable 'environment.windSpeed'", 20),
    ("unknown controller parameter", '"wind.speed" = {{ values = [2, 5] }}', '"controller.elll" = [0.1]',
     r"controller FMU has no variable 'elll'", 20),
    ("low > high", '"wind.from" = {{ range = [0, 270], step = 90 }}', '"wind.from" = {{ range = [270, 0], step = 90 }}',
     r"bad range \[270, 0\]", 21),
    ("outside the declared range", '"plant.airframe.maxThrust" = {{ values = [10.0, 0.1] }}',
     '"plant.initial.airspeed" = {{ range = [2, 20], count = 3 }}', r"initial.airspeed = 2.0 is outside its declared range \[8, 40\]", 19),
    ("missing FMU", 'plant = "{plant}"', 'plant = "no/such/UavPlant.fmu"', r"plant FMU .*no/such/UavPlant.fmu not found", 2),
    ("Integer given a fraction", '"plant.environment.turbulenceSeed" = {{ range = [1, 3] }}',
     '"plant.environment.turbulenceSeed" = [1.5]', r"turbulenceSeed is Integer, got 1.5", 22),
    ("Boolean given a number", '"plant.environment.turbulence" = true', '"plant.environment.turbulence" = 1',
     r"turbulence is Boolean", 16),
    ("a distribution in a grid", '"wind.speed" = {{ values = [2, 5] }}', '"wind.speed" = {{ distribution = "uniform", low = 0, high = 6 }}',
     r"a distribution needs sampling.method", 20),
    ("wind speed without direction", '"wind.from" = {{ range = [0, 270], step = 90 }}', '',
     r"wind.speed and wind.from go together", 20),
    ("a derived factor fighting its parameter", '"wind.from" = {{ range = [0, 270], step = 90 }}',
     '"wind.from" = [90]\n"plant.environment.windEast" = [1.0]', r"wind.speed sets plant.environment.windEast, which is given too", 20),
    ("not TOML", 'bound = 10.0', 'bound = = 10', r"not valid TOML", 9),
    ("unknown section", '[fixed]', '[fixd]', r"unknown section \[fixd\]", 15),
    ("a parameter that is an output", '"wind.speed" = {{ values = [2, 5] }}', '"plant.position.north" = [1.0]',
     r"plant.position.north is an output, not a parameter", 20),
]


@pytest.mark.parametrize("what,old,new,message,line", BAD_SPECS, ids=[b[0] for b in BAD_SPECS])
def test_bad_specs_are_rejected_naming_the_line(tmp_path, plant_fmu, controller_fmu, what, old, new, message, line):
    assert old in SMALL
    spec = write_spec(tmp_path, plant_fmu, controller_fmu, SMALL.replace(old, new))
    with pytest.raises(SpecError, match=message) as error:
        campaign_spec.load(str(spec))
    assert str(error.value).startswith(f"{spec}:{line}: "), str(error.value)


def test_the_command_rejects_a_bad_spec_in_one_line_before_any_run(tmp_path, plant_fmu, controller_fmu):
    spec = write_spec(tmp_path, plant_fmu, controller_fmu, SMALL.replace('"wind.speed"', '"wind.sped"'))
    out = tmp_path / "out.csv"
    run = subprocess.run(CLI + ["run", str(spec), "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
    assert f"{spec}:20: 'wind.sped' is neither" in run.stderr
    assert not out.exists()  # nothing flown, nothing written
    bad = subprocess.run(CLI + ["run", str(spec), "--workers", "0"], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "--workers" in bad.stderr


def test_grid_typing_derived_factors_and_seeds(tmp_path, plant_fmu, controller_fmu):
    c = campaign_spec.load(str(write_spec(tmp_path, plant_fmu, controller_fmu)))
    assert len(c.runs) == N_SMALL and [r.run for r in c.runs] == list(range(N_SMALL))
    # The last factor varies fastest; values are typed by the model description.
    assert [r.inputs["plant.environment.turbulenceSeed"] for r in c.runs[:4]] == [1, 2, 3, 1]
    assert all(type(r.plant["environment.turbulenceSeed"]) is int and r.plant["environment.turbulence"] is True for r in c.runs)
    r = c.runs[3]  # 10 N, 2 m/s from 90 deg (east): blowing west
    assert r.inputs == {"plant.airframe.maxThrust": 10.0, "wind.speed": 2.0, "wind.from": 90.0, "plant.environment.turbulenceSeed": 1}
    assert (r.plant["environment.windNorth"], r.plant["environment.windEast"]) == pytest.approx(wind_vector(2.0, 90.0))
    assert r.plant["environment.windEast"] == pytest.approx(-2.0)
    assert len({r.seed for r in c.runs}) == N_SMALL
    assert [r.seed for r in c.runs] == [r.seed for r in campaign_spec.load(str(tmp_path / "spec.toml")).runs]
    assert [r.seed for r in campaign_spec.load(str(tmp_path / "spec.toml"), seed=12).runs] != [r.seed for r in c.runs]


LHS = """\
[fmus]
plant = "{plant}"
controller = "{controller}"
[sampling]
method = "lhs"
seed = 5
runs = 40
seed_to = ["plant.environment.turbulenceSeed"]
[factors]
"controller.ell" = {{ distribution = "uniform", low = 0.05, high = 0.25 }}
"mismatch.mass" = {{ distribution = "normal", mean = 1.0, std = 0.1 }}
"plant.initial.heading" = {{ range = [-3.14, 3.14] }}
"controller.trajectory.radius" = [150.0, 200.0, 250.0, 300.0]
"""


def test_latin_hypercube_is_stratified_seeded_and_sets_derived_mismatch(tmp_path, plant_fmu, controller_fmu):
    spec = write_spec(tmp_path, plant_fmu, controller_fmu, LHS)
    c = campaign_spec.load(str(spec))
    assert len(c.runs) == 40
    # Plain Python values: the table writes them as numbers (a numpy float's repr is not one).
    assert {type(v) for r in c.runs for v in [*r.inputs.values(), *r.plant.values(), *r.controller.values()]} <= {float, int}
    assert campaign._cell(np.float64(0.25)) == "0.25"
    ell = np.array([r.controller["ell"] for r in c.runs])
    # One sample in each of the 40 equal-probability strata of [0.05, 0.25].
    assert sorted(np.floor((ell - 0.05) / 0.2 * 40).astype(int)) == list(range(40))
    heading = np.array([r.plant["initial.heading"] for r in c.runs])
    assert sorted(np.floor((heading + 3.14) / 6.28 * 40).astype(int)) == list(range(40))
    radii = [r.controller["trajectory.radius"] for r in c.runs]
    assert all(radii.count(v) == 10 for v in (150.0, 200.0, 250.0, 300.0))
    # mismatch.mass scales the design model's mass (1.56 kg, the controller's start value).
    for r in c.runs:
        assert r.plant["airframe.mass"] == pytest.approx(r.inputs["mismatch.mass"] * 1.56)
        assert r.plant["environment.turbulenceSeed"] == r.seed
    again = campaign_spec.load(str(spec))
    assert [(r.plant, r.controller) for r in again.runs] == [(r.plant, r.controller) for r in c.runs]
    other = campaign_spec.load(str(spec), seed=6)
    assert [r.controller["ell"] for r in other.runs] != list(ell)
    random = campaign_spec.load(str(write_spec(tmp_path, plant_fmu, controller_fmu, LHS.replace('"lhs"', '"random"'))))
    assert all(0.05 <= r.controller["ell"] <= 0.25 for r in random.runs)


# ---- flying -------------------------------------------------------------------------------------


def test_the_table_one_row_per_run_with_inputs_metrics_seed_and_guids(fresh, plant_fmu, controller_fmu):
    spec, out, summary = fresh
    c = campaign_spec.load(str(spec))
    rows = rows_of(out)
    assert [int(r["run"]) for r in rows] == list(range(N_SMALL))
    assert list(rows[0]) == campaign.columns(c)
    assert list(rows[0])[:8] == ["run", "seed", "status", "pass", "plant.airframe.maxThrust", "wind.speed", "wind.from",
                                 "plant.environment.turbulenceSeed"]
    from fmpy import read_model_description

    guids = read_model_description(plant_fmu).guid, read_model_description(controller_fmu).guid
    for row, run in zip(rows, c.runs):
        assert int(row["seed"]) == run.seed
        assert (row["plant_guid"], row["controller_guid"]) == guids
        assert float(row["plant.environment.windEast"]) == pytest.approx(run.plant["environment.windEast"])
        if float(row["plant.airframe.maxThrust"]) < 1.0:
            # The plant cannot trim at 15 m/s with 0.1 N: a recorded failure with the FMU's message.
            assert row["status"] == "failed" and row["pass"] == "false"
            assert "airframe.maxThrust" in row["message"] and "fmi2ExitInitializationMode" in row["message"]
            assert all(row[m] == "" for m in campaign_run.METRICS)
        else:
            assert row["status"] == "ok" and row["message"] == "" and row["reference"] == "eq16"
            assert row["pass"] == ("true" if float(row["max_distance"]) <= 10.0 else "false")
            assert 0.0 <= float(row["rms_distance"]) <= float(row["max_distance"])
            assert 10.0 - 1e-9 <= float(row["airspeed_command_min"]) <= float(row["airspeed_command_max"]) <= 25.0 + 1e-9
    assert sum(r["status"] == "failed" for r in rows) == N_SMALL // 2
    assert 0 < sum(r["pass"] == "true" for r in rows) <= N_SMALL // 2
    # Each worker process extracted each FMU once and reused its instances (fmi2Reset).
    assert summary["workers"] == 2 and summary["flown"] == N_SMALL
    assert all(p["extractions"] == 2 for p in summary["processes"].values())
    # ... into the worker's Dask scratch folder, removed with the worker when the cluster stops.
    folders = [f for p in summary["processes"].values() for f in p["folders"]]
    assert len(folders) == 4 and all("dask-scratch" in f and not os.path.exists(f) for f in folders), folders
    assert sum(p["runs"] for p in summary["processes"].values()) == N_SMALL // 2


def test_the_same_spec_and_seed_give_the_same_table(fresh, tmp_path):
    spec, out, _ = fresh
    again = tmp_path / "again.csv"
    campaign.run_campaign(campaign_spec.load(str(spec)), str(again), workers=2, progress=False, log=lambda s: None)
    assert again.read_bytes() == out.read_bytes()
    with pytest.raises(campaign.CampaignError, match="exists: --resume"):
        campaign.run_campaign(campaign_spec.load(str(spec)), str(again), workers=1, progress=False)
    with pytest.raises(campaign.CampaignError, match="another campaign"):
        campaign.run_campaign(campaign_spec.load(str(spec), seed=99), str(again), workers=1, progress=False, resume=True)


def _wait_for_rows(path: Path, n: int, process, timeout=120.0) -> int:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists():
            k = path.read_bytes().count(b"\n") - 1
            if k >= n:
                return k
        assert process.poll() is None, "the campaign ended before it could be interrupted"
        time.sleep(0.02)
    raise AssertionError(f"fewer than {n} rows in {path} after {timeout} s")


def test_resume_after_the_command_is_killed_loses_no_run_and_repeats_none(fresh, tmp_path):
    spec, reference, _ = fresh
    out = tmp_path / "killed.csv"
    process = subprocess.Popen(CLI + ["run", str(spec), "--out", str(out), "--workers", "2", "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:
        _wait_for_rows(out, 6, process)
    finally:
        os.killpg(process.pid, signal.SIGKILL)  # the command, its cluster and workers, at once
        process.communicate(timeout=60)
    before = [int(r["run"]) for r in rows_of(out) if r.get("campaign")]
    assert 6 <= len(before) < N_SMALL and len(set(before)) == len(before)
    resumed = subprocess.run(CLI + ["run", str(spec), "--out", str(out), "--workers", "2", "--resume", "--quiet"],
                             capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert f"resuming: {len(before)} of {N_SMALL} runs" in resumed.stdout
    assert f"({N_SMALL - len(before)} flown now" in resumed.stdout  # the runs already there were not flown again
    assert [int(r["run"]) for r in rows_of(out)] == list(range(N_SMALL))
    assert out.read_bytes() == reference.read_bytes()


def test_a_worker_killed_mid_run_has_its_run_retried_and_the_campaign_finishes(fresh, tmp_path):
    """An existing cluster (--scheduler): the FMUs and the worker code reach it with the tasks."""
    from distributed import Client, LocalCluster

    spec, reference, _ = fresh
    out = tmp_path / "scheduler.csv"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        pids = list(client.run(os.getpid).values())
        process = subprocess.Popen(CLI + ["run", str(spec), "--out", str(out), "--scheduler", cluster.scheduler_address,
                                          "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            _wait_for_rows(out, 4, process)
            os.kill(pids[0], signal.SIGKILL)  # a worker this test started, busy with a run
            stdout, stderr = process.communicate(timeout=300)
        finally:
            if process.poll() is None:
                process.kill()
    assert process.returncode == 0, stderr
    assert [int(r["run"]) for r in rows_of(out)] == list(range(N_SMALL))
    # The interrupted run was flown again: the table equals the uninterrupted one.
    assert out.read_bytes() == reference.read_bytes()


def test_a_non_finite_flight_is_a_recorded_failure(plant_fmu, controller_fmu, monkeypatch):
    real = campaign_run.connect_by_name

    def corrupted(*args, **kwargs):
        result = real(*args, **kwargs)
        result.plant["position.north"][7] = np.nan  # what a diverging plant would hand back
        return result

    monkeypatch.setattr(campaign_run, "connect_by_name", corrupted)
    blobs = campaign_run.FmuBlob.of(plant_fmu), campaign_run.FmuBlob.of(controller_fmu)
    task = {"run": 3, "plant": {}, "controller": {}, "name_map": {},
            "scenario": {"step": 0.2, "duration": 4.0, "settle": 2.0, "bound": 10.0}}
    try:
        row = campaign_run.fly(*blobs, task)
        assert row["status"] == "failed" and row["message"] == "non-finite position or command at t = 1.4 s"
        monkeypatch.setattr(campaign_run, "connect_by_name", real)
        assert campaign_run.fly(*blobs, task)["status"] == "ok"  # the next run on this process flies
    finally:
        campaign_run.forget()


# ---- the report ---------------------------------------------------------------------------------


def test_the_report_and_its_replay_command_reproduce_a_worst_run(fresh, tmp_path):
    spec, out, _ = fresh
    run = subprocess.run(CLI + ["report", str(out), "--out", str(tmp_path / "report")], capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr
    page = (tmp_path / "report" / "report.html").read_text()
    png = (tmp_path / "report" / "report.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    rows = rows_of(out)
    passed = sum(r["pass"] == "true" for r in rows)
    assert f"pass rate {100.0 * passed / N_SMALL:.1f} %" in page
    assert page.count("scripts/fly-paper-scenario.sh --params") == 10
    assert page.count("airframe.maxThrust = 0.1 N") >= 1  # the failures' message
    # The worst run that flew: its replay through the main job flies the same flight.
    ok = [r for r in rows if r["status"] == "ok"]
    worst = max(ok, key=lambda r: float(r["max_distance"]))
    params = tmp_path / "report" / "replay" / f"run-{int(worst['run']):05d}.json"
    assert params.exists() and f"--params {params}" in page
    p = read_parameter_set(str(params))
    assert p.plant["environment.turbulenceSeed"] == int(worst["plant.environment.turbulenceSeed"])
    command = page.split(f"run {worst['run']}: <code>")[1].split("</code>")[0].split()
    command[command.index("--out") + 1] = str(tmp_path / "replay")
    assert command[:2] == ["bash", "scripts/fly-paper-scenario.sh"]
    main_job = subprocess.run(MAIN_JOB + command[2:],
                              capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert main_job.returncode == 0, main_job.stderr
    with open(tmp_path / "replay" / "paper_scenario.csv", newline="") as f:
        last = list(csv.DictReader(f))[-1]
    eta = np.array([[float(last[f"plant:position.{a}"]) for a in ("north", "east", "down")]])
    assert float(last["time"]) == pytest.approx(120.0)
    distance = np.linalg.norm(eta - inclined_orbit([120.0]))
    assert distance == pytest.approx(float(worst["final_distance"]), rel=1e-12)
    assert (tmp_path / "replay" / "paper_scenario.png").exists()


def test_the_example_campaign_spec_is_valid(plant_fmu):
    c = campaign_spec.load(str(ROOT / "examples" / "campaign_winds.toml"))
    assert len(c.runs) == 7 * 8 * 5 and c.scenario == {"step": 0.2, "duration": 300.0, "settle": 170.0, "bound": 10.0}


def test_string_parameters_are_set_and_an_unknown_kind_is_a_recorded_failure(tmp_path, plant_fmu, controller_fmu):
    """``controller.trajectory.kind`` (a String parameter) typed from the model description; the
    FMU's refusal of a kind it does not know is the run's failure message."""
    spec = write_spec(tmp_path, plant_fmu, controller_fmu, SMALL.replace(
        '"plant.airframe.maxThrust" = {{ values = [10.0, 0.1] }}', '"controller.trajectory.kind" = ["inclinedOrbit", "noSuchKind"]'))
    c = campaign_spec.load(str(spec))
    assert c.runs[0].controller["trajectory.kind"] == "inclinedOrbit"
    with pytest.raises(SpecError, match="trajectory.kind is a String"):
        campaign_spec.load(str(write_spec(tmp_path, plant_fmu, controller_fmu, SMALL.replace(
            '"plant.airframe.maxThrust" = {{ values = [10.0, 0.1] }}', '"controller.trajectory.kind" = [3]'))))
    blobs = campaign_run.FmuBlob.of(plant_fmu), campaign_run.FmuBlob.of(controller_fmu)
    base = {"name_map": {}, "scenario": {"step": 0.2, "duration": 10.0, "settle": 5.0, "bound": 10.0}}
    try:
        known = campaign_run.fly(*blobs, {**base, "run": 0, "plant": {}, "controller": {"trajectory.kind": "inclinedOrbit"}})
        assert known["status"] == "ok" and known["reference"] == "eq16"
        unknown = campaign_run.fly(*blobs, {**base, "run": 1, "plant": {}, "controller": {"trajectory.kind": "noSuchKind"}})
        assert unknown["status"] == "failed" and "noSuchKind" in unknown["message"]
    finally:
        campaign_run.forget()


def test_another_plant_through_the_name_map_flies_the_same_runs(tmp_path, plant_fmu, controller_fmu):
    """A plant whose variables have other names (test_cosim's renamed copy of UavPlant) is
    flown through the spec's [name_map], as connect_by_name takes it; a map to a variable the
    plant lacks is a spec error on its line."""
    from test_cosim import RENAMES, renamed_plant

    other = renamed_plant(plant_fmu, tmp_path, RENAMES)
    table = "[name_map]\n" + "".join(f'"{ours}" = "{theirs}"\n' for ours, theirs in RENAMES.items()) + "\n[scenario]"
    spec = write_spec(tmp_path, other, controller_fmu, SMALL.replace("[scenario]", table))
    c = campaign_spec.load(str(spec))
    assert c.name_map == RENAMES
    blobs = campaign_run.FmuBlob.of(other), campaign_run.FmuBlob.of(controller_fmu)
    standard = campaign_run.FmuBlob.of(plant_fmu), blobs[1]
    try:
        for run in c.runs[:2]:
            task = {"run": run.run, "plant": run.plant, "controller": run.controller, "name_map": c.name_map,
                    "scenario": {**c.scenario, "duration": 30.0, "settle": 20.0}}
            got = campaign_run.fly(*blobs, task)
            want = campaign_run.fly(*standard, {**task, "name_map": {}})
            assert got["status"] == "ok" and got["max_distance"] == want["max_distance"], (got, want)
    finally:
        campaign_run.forget()
    bad = SMALL.replace("[scenario]", '[name_map]\n"position.north" = "noSuchOutput"\n\n[scenario]')
    with pytest.raises(SpecError, match=r"bad.toml:6: name_map maps 'position.north' to 'noSuchOutput'"):
        campaign_spec.load(str(write_spec(tmp_path, other, controller_fmu, bad, name="bad.toml")))


# ---- replays of other plants ----------------------------------------------------------------------

REPLAY_SPEC = """\
[fmus]
plant = "{plant}"
controller = "{controller}"
{name_map}
[scenario]
{parameters}step = 0.2
duration = 60.0
settle = 30.0
bound = 10.0

[sampling]
method = "grid"
seed = 4

[fixed]
{fixed}
[factors]
{factors}
"""


@pytest.fixture(scope="module")
def one_worker():
    """A LocalCluster of one 2-thread worker process, for the replay campaigns below."""
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=":0") as cluster:
        yield cluster.scheduler_address


@pytest.mark.parametrize("plant", ["point-mass", "6dof", "pythonfmu"])
def test_every_replay_command_flies_the_campaigns_plant_and_reproduces_its_figures(plant, tmp_path, one_worker,
                                                                                  plant_fmu, plant_6dof_fmu, controller_fmu):
    """The report's replay command carries the campaign's plant FMU, its name map and every
    parameter: the main job flies the same flight (the same metrics, computed here from its CSV
    the way the campaign computes them) for the point mass, the 6-DOF Aerosonde and a PythonFMU
    plant with other variable names."""
    from uav_track.campaign import report as campaign_report
    from uav_track.fly import orbit_of

    name_map, parameters = {}, ""
    if plant == "point-mass":
        fmu, fixed = plant_fmu, '"plant.environment.turbulence" = true\n'
        factors = '"wind.speed" = [2, 5]\n"wind.from" = [135]\n'
    elif plant == "6dof":
        # The Aerosonde's scenario file, its wind replaced by the factors'.
        fmu, fixed = plant_6dof_fmu, ""
        parameters = f'parameters = "{ROOT / "scenarios" / "aerosonde_6dof.json"}"\n'
        factors = '"wind.speed" = [1, 4]\n"wind.from" = [90]\n'
    else:
        pytest.importorskip("pythonfmu")
        from other_plant.build_plants import build
        from other_plant.test_other_plant import NAME_MAP

        fmu, fixed, name_map = str(build(tmp_path / "fmus")["point_mass_plant"]), "", NAME_MAP
        factors = '"plant.wind_east" = [1.0, 3.0]\n"plant.wind_north" = [-2.0]\n'
    table = "[name_map]\n" + "".join(f'"{k}" = "{v}"\n' for k, v in name_map.items()) if name_map else ""
    spec = tmp_path / "spec.toml"
    spec.write_text(REPLAY_SPEC.format(plant=fmu, controller=controller_fmu, name_map=table, fixed=fixed, factors=factors,
                                        parameters=parameters))
    out = tmp_path / "results.csv"
    c = campaign_spec.load(str(spec))
    summary = campaign.run_campaign(c, str(out), scheduler=one_worker, progress=False, log=lambda s: None)
    assert summary["not_flown"] == 0 and summary["failed"] == 0, rows_of(out)
    page = Path(campaign_report.write_report(str(out), str(tmp_path / "report"))).read_text()
    rows = rows_of(out)
    assert page.count("scripts/fly-paper-scenario.sh --params") == len(rows) == 2
    for row in rows:
        command = page.split(f"run {row['run']}: <code>")[1].split("</code>")[0].split()
        assert (ROOT / command[command.index("--plant-fmu") + 1]).resolve() == Path(fmu).resolve()
        assert ("--name-map" in command) == bool(name_map)
        command[command.index("--out") + 1] = str(tmp_path / f"replay-{row['run']}")
        main_job = subprocess.run(MAIN_JOB + command[2:],
                                  capture_output=True, text=True, timeout=300, cwd=ROOT)
        assert main_job.returncode == 0, main_job.stderr
        with open(tmp_path / f"replay-{row['run']}" / "paper_scenario.csv", newline="") as f:
            flown = list(csv.DictReader(f))
        column = lambda name: np.array([float(r[name]) for r in flown])  # noqa: E731
        t = column("time")
        eta = np.column_stack([column(f"plant:{name_map.get(f'position.{a}', f'position.{a}')}")
                               for a in ("north", "east", "down")])
        params = read_parameter_set(str(tmp_path / "report" / "replay" / f"run-{int(row['run']):05d}.json"))
        eta_d = inclined_orbit(t, **orbit_of(params.controller)[0])
        controller = {n: column(f"controller:{n}") for n in ("command.airspeed", "command.course", "command.altitude",
                                                              "saturated")}
        figures = campaign_run.measure(t, eta, eta_d, controller, c.scenario)
        for name, value in figures.items():
            want = row[name]
            assert (value is None and want == "") or value == pytest.approx(float(want), rel=1e-12, abs=1e-12), \
                (name, value, want)


def test_the_report_rounds_shows_each_worst_runs_envelope_and_maps_the_pass_rate_by_wind(fresh, tmp_path):
    import re

    from uav_track.campaign import report as campaign_report

    spec, out, _ = fresh
    page = Path(campaign_report.write_report(str(out), str(tmp_path / "report"))).read_text()
    rows = rows_of(out)
    worst = page.split("<h2>The ten worst runs that flew</h2>")[1].split("</table>")[0]
    header = re.findall(r"<th>(.*?)</th>", worst)
    # The inputs that vary, not the wind components the wind factors set, nor what every run shares.
    assert header == ["run", "max distance (m)", "RMS (m)", "inside the bound from (s)", "saturated (s)",
                      "airspeed command (m/s)", "plant.airframe.maxThrust", "wind.speed", "wind.from",
                      "plant.environment.turbulenceSeed"]
    assert "Set in every run: <code>plant.environment.turbulence = true</code>" in page
    table = [re.findall(r"<td>(.*?)</td>", line) for line in worst.split("<tr>")[2:]]
    assert len(table) == 10
    by_run = {r["run"]: r for r in rows}
    for cells in table:
        r = by_run[cells[0]]
        d = float(r["max_distance"])
        assert cells[1] == (f"{d:.1f}" if d >= 1 else f"{d:.2f}")
        assert cells[3] == ("never" if r["time_to_bound"] == "" else f"{float(r['time_to_bound']):.1f}")
        assert cells[4] == f"{float(r['saturation_time']):.1f}"
        assert cells[5] == f"{float(r['airspeed_command_min']):.1f}&ndash;{float(r['airspeed_command_max']):.1f}"
        assert cells[6:9] == [f"{float(r['plant.airframe.maxThrust']):g}", f"{float(r['wind.speed']):g}", f"{float(r['wind.from']):g}"]
    assert not re.search(r"\d\.\d{5}", worst)  # no float printed to its last digit
    # The wind map: pass rate per (speed, direction), from the table.
    speeds, directions, runs, passed = campaign_report.wind_map(rows, {"factors": ["wind.speed", "wind.from"]})
    assert (speeds, directions) == (["2", "5"], ["0", "90", "180", "270"]) and runs.sum() == N_SMALL
    section = page.split("<h3>pass rate by wind speed and direction</h3>")[1].split("</table>")[0]
    shown = [re.findall(r">(\d+) %</td>", line) for line in section.split("<tr>")[2:]]
    for i, speed in enumerate((2.0, 5.0)):
        for j, wind_from in enumerate((0.0, 90.0, 180.0, 270.0)):
            group = [r for r in rows if float(r["wind.speed"]) == speed and float(r["wind.from"]) == wind_from]
            assert runs[i, j] == len(group) == 6
            assert int(shown[i][j]) == round(100 * sum(r["pass"] == "true" for r in group) / 6)
    assert any("pass rate by wind speed" in line for line in campaign_report.summary_lines(str(out)))


def test_bad_replay_and_scheduler_arguments_are_one_line(tmp_path, plant_fmu, controller_fmu):
    main_job = MAIN_JOB
    bad_map = tmp_path / "map.json"
    bad_map.write_text('["position.north", "x"]')
    for args, message in [
        (["--plant-fmu", str(tmp_path / "no.fmu")], "no.fmu not found"),
        (["--plant-fmu", plant_fmu, "--name-map", str(tmp_path / "none.json")], "--name-map"),
        (["--plant-fmu", plant_fmu, "--name-map", str(bad_map)], "not a JSON object of names"),
    ]:
        run = subprocess.run(main_job + args + ["--duration", "1", "--out", str(tmp_path / "o")], capture_output=True,
                             text=True, timeout=60)
        assert run.returncode == 2 and run.stderr.count("\n") == 1 and message in run.stderr, (args, run.stderr)
    spec = write_spec(tmp_path, plant_fmu, controller_fmu)
    run = subprocess.run(CLI + ["run", str(spec), "--out", str(tmp_path / "o.csv"), "--scheduler", "nonsense://x"],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and run.stderr.count("\n") == 1 and "unknown address scheme" in run.stderr, run.stderr
    assert not (tmp_path / "o.csv").exists()  # no empty results file left to --resume or --overwrite
