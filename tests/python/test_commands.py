"""The README's commands meet bad arguments with one clear line and a non-zero exit."""

import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MAIN_JOB = [sys.executable, "-m", "uav_track", "fly"]


@pytest.mark.parametrize(
    "arguments, says",
    [
        (["--step", "-1"], "--step: '-1' must be > 0"),
        (["--step", "0"], "--step: '0' must be > 0"),
        (["--step", "abc"], "--step: 'abc' is not a number"),
        (["--duration", "nan"], "--duration: 'nan' is not finite"),
        (["--wind", "-3"], "--wind: '-3' must be >= 0"),
        (["--ell", "inf"], "--ell: 'inf' is not finite"),
        (["--step", "400"], "--step 400 is longer than --duration 300"),
        (["--fmu-dir", "/nonexistent"], "/nonexistent/UavPlant.fmu not found"),
        (["--no-such-option"], "unrecognized arguments: --no-such-option"),
        (["--latency", "-0.5"], "--latency: '-0.5' must be >= 0"),
        (["--latency", "6"], "--latency 6 is longer than the 5 s both FMUs accept"),
        (["--autopilot", "slow"], "argument --autopilot: invalid choice: 'slow'"),
        (["--plant", "7dof"], "--plant: invalid choice: '7dof'"),
        (["--plant", "6dof", "--autopilot", "fast"], "the 6dof plant has its own"),
        (["--plant", "6dof", "--fmu-dir", "/nonexistent"], "/nonexistent/UavPlant6Dof.fmu not found"),
        (["--trajectory", "spiral"], "argument --trajectory: invalid choice: 'spiral'"),
        (["--trajectory", "file"], "--trajectory file needs --trajectory-file PATH"),
        (["--trajectory-file", "/no/such.csv"], "--trajectory-file /no/such.csv: no such file"),
        (["--trajectory", "line", "--trajectory-file", os.path.abspath(__file__)], "--trajectory-file flies --trajectory file, not line"),
    ],
)
def test_main_job_refuses_bad_arguments_in_one_line(arguments, says):
    run = subprocess.run([*MAIN_JOB, *arguments], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1, run.stderr
    assert says in lines[0]
    assert run.stdout == ""


def test_parameter_set_round_trips(tmp_path):
    from uav_track.parameter_sets import ParameterSet, read_parameter_set, write_parameter_set

    written = ParameterSet(
        controller={"ell": 0.2, "useVelocityInput": False},
        plant={"environment.windEast": 3.0, "environment.turbulenceSeed": 4},
        comment="test",
    )
    path = tmp_path / "set.json"
    write_parameter_set(str(path), written)
    assert read_parameter_set(str(path)) == written


@pytest.mark.parametrize(
    "text, says",
    [
        ("{", "line 1: not JSON"),
        ('{"controllers": {}}', "unknown section 'controllers'"),
        ('{"plant": [1, 2]}', "'plant' must be an object"),
        ('{"plant": {"environment.windEast": NaN}}', "plant.environment.windEast = nan is not a finite number"),
        ('{"controller": {"ell": null}}', "controller.ell = None is not a finite number"),
        ('{"extends": 3}', "'extends' must be a string"),
    ],
)
def test_bad_parameter_files_are_named(tmp_path, text, says):
    from uav_track.parameter_sets import ParameterSetError, read_parameter_set

    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(ParameterSetError) as error:
        read_parameter_set(str(path))
    assert str(error.value).startswith(str(path))
    assert says in str(error.value)
    run = subprocess.run([*MAIN_JOB, "--params", str(path)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1 and says in run.stderr


def test_a_parameter_file_extends_another_and_a_cycle_is_named(tmp_path):
    from uav_track.parameter_sets import ParameterSetError, paper_scenario, read_parameter_set, scenario_file

    turbulent = read_parameter_set(scenario_file("light_turbulence"))
    paper = paper_scenario()
    assert turbulent.controller == paper.controller
    assert turbulent.plant == {**paper.plant, "environment.turbulence": True, "environment.turbulenceSeed": 1,
                               "environment.turbulenceW20": 7.716}
    assert "turbulence" in turbulent.comment and paper.wind() == {
        "environment.windNorth": 0.0, "environment.windEast": 3.0, "environment.windDown": 0.0}
    (tmp_path / "a.json").write_text('{"extends": "b.json"}')
    (tmp_path / "b.json").write_text('{"extends": "a.json"}')
    with pytest.raises(ParameterSetError, match="a cycle"):
        read_parameter_set(str(tmp_path / "a.json"))
    (tmp_path / "c.json").write_text('{"extends": "nowhere.json"}')
    with pytest.raises(ParameterSetError, match="nowhere.json: cannot read"):
        read_parameter_set(str(tmp_path / "c.json"))


def test_main_job_flies_a_parameter_file(tmp_path, built_fmus):
    path = tmp_path / "calm.json"
    path.write_text('{"plant": {"environment.windNorth": 2.0, "environment.windEast": 0.0}, "controller": {"ell": 0.2}}')
    run = subprocess.run(
        [*MAIN_JOB, "--params", str(path), "--duration", "4", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=120,
    )
    assert run.returncode == 0, run.stderr
    # The file's wind (2 m/s towards the north = from 180 deg) replaced the paper's default.
    assert "wind 2 m/s from 180 deg" in run.stdout
    assert (tmp_path / "paper_scenario.csv").exists()


def test_main_job_flies_the_6dof_plant_with_its_parameter_set(tmp_path, built_fmus):
    run = subprocess.run(
        [*MAIN_JOB, "--plant", "6dof", "--duration", "4", "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert "parameters from scenarios/aerosonde_6dof.json" in run.stdout
    header = (tmp_path / "paper_scenario.csv").read_text().splitlines()[0]
    # The 6-DOF plant's own outputs were recorded.
    assert "angleOfAttack" in header and "surface.elevator" in header, header


def test_main_job_names_a_bad_waypoint_file_in_one_line(tmp_path, built_fmus):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,north,east,altitude\n0,0,0,100\n1,x,0,100\n")
    run = subprocess.run([*MAIN_JOB, "--trajectory-file", str(bad), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 1 and "Traceback" not in run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1, run.stderr
    assert f'trajectory.file {bad}: line 3: north = "x" is not a number' in lines[0]


def test_main_job_flies_another_trajectory(tmp_path, built_fmus):
    run = subprocess.run([*MAIN_JOB, "--trajectory", "racetrack", "--duration", "60",
                          "--out", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "paper_scenario.png").stat().st_size > 10_000


# ---- the console script ----------------------------------------------------------------------

UAV_TRACK = os.path.join(os.path.dirname(sys.executable), "uav-track")


@pytest.mark.parametrize("command", [[], ["fly"], ["identify"], ["identify-check"], ["campaign"],
                                     ["campaign", "run"], ["campaign", "check"], ["campaign", "report"]])
def test_the_console_script_and_each_command_have_help(command):
    run = subprocess.run([UAV_TRACK, *command, "--help"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith(" ".join(["usage: uav-track", *command])), run.stdout


@pytest.mark.parametrize("arguments, says", [
    ([], "uav-track: error: the following arguments are required: COMMAND"),
    (["fy"], "uav-track: error: argument COMMAND: invalid choice: 'fy'"),
    (["fly", "--step", "x"], "uav-track fly: error: argument --step: 'x' is not a number"),
    (["identify", "--no-such-option"], "uav-track identify: error: unrecognized arguments: --no-such-option"),
    (["campaign", "walk"], "uav-track campaign: error: argument command: invalid choice: 'walk'"),
    (["campaign", "run"], "uav-track campaign run: error: the following arguments are required: spec"),
])
def test_the_console_script_refuses_bad_arguments_in_one_line(arguments, says):
    run = subprocess.run([UAV_TRACK, *arguments], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(says), run.stderr
    assert run.stdout == ""


def test_the_example_script_is_the_main_job():
    script = os.path.join(ROOT, "examples", "fly_paper_scenario.py")
    helped = subprocess.run([sys.executable, script, "--help"], capture_output=True, text=True, timeout=60)
    flown = subprocess.run([*MAIN_JOB, "--help"], capture_output=True, text=True, timeout=60)
    assert helped.returncode == 0 and helped.stdout.split("\n\n", 1)[1] == flown.stdout.split("\n\n", 1)[1]
    bad = subprocess.run([sys.executable, script, "--step", "0"], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and bad.stderr == "fly_paper_scenario.py: error: argument --step: '0' must be > 0 (see --help)\n"
