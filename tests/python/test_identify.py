"""The identify command (``uav-track identify``, uav_track.identify.autopilot) on the packaged UavPlant through fmpy:
it recovers the plant's link latency and the general-aviation autopilot's course time constant,
tells the heading-rate form from the course form in wind, writes a parameter set the controller
accepts, and refuses bad input with one line. Flights are shortened to keep CI cheap."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from uav_track.master import Slave
from uav_track.parameter_sets import read_parameter_set

from uav_track.identify import autopilot as ident

SHORT = {"turn_rates": (0.1,), "step_duration": 20.0, "ramp_duration": 20.0}


@pytest.mark.parametrize("latency", [0.0, 0.8, 1.6])
def test_recovers_the_plant_latency(plant_fmu, latency):
    r = ident.identify(plant_fmu, {}, {"link.latency": latency}, **SHORT)
    print(f"plant link.latency {latency} s: identified {r.latency:.3f} s")
    assert abs(r.latency - latency) <= 0.1
    # Each channel's own dead time contains the latency.
    assert all(fit.delay >= r.latency - 1e-9 for fit in r.steps.values())
    # Today's autopilot has integral action: no steady lag to lead on any channel.
    p = r.controller_parameters()
    assert p["autopilot.courseTimeConstant"] < 0.1
    assert p["autopilot.airspeedTimeConstant"] < 0.1 and p["autopilot.altitudeTimeConstant"] < 0.1


def test_recovers_the_general_aviation_course_time_constant_and_form_in_wind(plant_fmu):
    plant = {"autopilot.kind": 1, "environment.windEast": 3.0, "link.latency": 0.8}
    r = ident.identify(plant_fmu, {}, plant, **SHORT)
    p = r.controller_parameters()
    print("identified:", p, {k: (f.time_constant, f.residual) for k, f in r.course_forms.items()})
    assert abs(p["link.latency"] - 0.8) <= 0.1
    # T = V/(g K) = 5 s by the plant's defaults.
    assert p["autopilot.courseTimeConstant"] == pytest.approx(5.0, rel=0.2)
    # The bank turns the heading: the heading-rate form fits the turns in wind far better.
    assert p["autopilot.headingRateForm"] is True
    assert p["autopilot.courseReferenceAirspeed"] == pytest.approx(15.0)  # T holds at the trim airspeed
    assert r.course_forms["heading-rate"].residual < 0.2 * r.course_forms["course"].residual
    # Climb command 0.2 1/s -> 5 s; throttle 0.5 1/s -> 2 s (+ the motor's 0.2 s at most).
    assert p["autopilot.altitudeTimeConstant"] == pytest.approx(5.0, rel=0.1)
    assert 1.8 <= p["autopilot.airspeedTimeConstant"] <= 2.3
    # The step fits are first order: gain 1, residual small against the step.
    assert r.steps["course"].gain == pytest.approx(1.0, abs=0.02)
    assert r.steps["course"].residual < 0.01 * r.step_sizes["course"]


def run(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "uav_track", "identify", *args],
                          capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("kind", [0, 1])
def test_the_command_writes_a_parameter_set_the_controller_accepts_and_a_plot(plant_fmu, controller_fmu, tmp_path, kind):
    out, png = tmp_path / "p.json", tmp_path / "p.png"
    done = run("--fmu", plant_fmu, "--plant", f"autopilot.kind={kind}", "--plant", "link.latency=0.4",
               "--turn-rates", "0.1", "--step-duration", "20", "--ramp-duration", "20",
               "--out", str(out), "--plot", str(png))
    assert done.returncode == 0, done.stderr
    assert "autopilot.courseTimeConstant" in done.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    params = read_parameter_set(str(out))
    lags = {"link.latency", "autopilot.airspeedTimeConstant", "autopilot.courseTimeConstant",
            "autopilot.altitudeTimeConstant", "autopilot.headingRateForm"}
    assert lags <= set(params.controller)
    # What the aircraft with its autopilot can do: the bank limit (45 deg, kind 0; 30 deg, kind 1,
    # reached by the 150 deg probe) and the climb-rate limit, at 80 %, where tighter than the
    # controller's defaults (45 deg bank, 15 deg flight path).
    extra = set(params.controller) - lags
    assert extra == {"envelope.maxRoll", "envelope.maxFlightPathAngle"}, done.stdout
    # Its altitude hold holds in the orbit's turn: no outer loop (C12), which would only cost margin.
    assert "no outer loop" in done.stdout and "autopilot.altitudeFeedback" not in params.controller
    bank = math.radians(45.0 if kind == 0 else 30.0)
    assert params.controller["envelope.maxRoll"] == pytest.approx(math.atan(0.8 * math.tan(bank)), abs=0.01)
    climb = 2.0 if kind == 1 else 3.89  # the general-aviation autopilot's maxClimbRate; kind 0 measured
    assert params.controller["envelope.maxFlightPathAngle"] == pytest.approx(math.asin(0.8 * climb / 15.0), abs=0.01)
    assert params.plant == {"autopilot.kind": kind, "link.latency": 0.4}
    assert abs(params.controller["link.latency"] - 0.4) <= 0.1
    with Slave(controller_fmu) as c:
        c.initialize(params.controller)  # every name exists and every value is accepted
        assert c.errors() == []


def test_values_beyond_the_declared_range_are_clipped_with_a_note(controller_fmu):
    from uav_track.identify import write as writing

    declared = writing.Declared(controller_fmu)
    notes = []
    assert declared.clip("autopilot.airspeedTimeConstant", 31.45, notes) == 30.0
    assert notes == ["autopilot.airspeedTimeConstant: identified 31.45, above the controller's declared maximum 30: "
                     "written as 30"]
    assert declared.clip("autopilot.courseTimeConstant", 7.0, notes) == 7.0 and len(notes) == 1


def test_a_turn_beyond_the_bank_limit_is_left_out(plant_fmu):
    # General-aviation autopilot, 30 deg bank at 15 m/s: at most g tan(30 deg)/15 = 0.377 rad/s.
    plant = {"autopilot.kind": 1}
    r = ident.identify(plant_fmu, {}, plant, turn_rates=(0.1, 0.6), step_duration=20.0, ramp_duration=20.0)
    assert r.limits["course"].saturated
    assert r.limits["course"].value == pytest.approx(9.80665 * math.tan(math.radians(30.0)) / 15.0, rel=0.03)
    assert [d.split(":")[0] for d in r.dropped] == ["turn at 0.6 rad/s"], r.dropped
    assert "the lag grows without bound" in r.dropped[0]
    assert list(r.turns) == ["turn 0.1"]
    # The kept turn alone gives the time constant the controller leads with.
    assert r.controller_parameters()["autopilot.courseTimeConstant"] == pytest.approx(5.0, rel=0.05)


@pytest.mark.parametrize("args,match", [
    (["--step", "-1"], "--step"),
    (["--plant", "link.latency"], "NAME=VALUE"),
    (["--plant", "no.such=1"], "no parameter 'no.such'"),
    (["--plant", "autopilot.kind=1.5"], "Integer"),
    (["--turn-rates", "0.1,x"], "turn-rates"),
    (["--fmu", "/nonexistent.fmu"], "not found"),
    (["--controller", "/nonexistent.fmu"], "--controller /nonexistent.fmu not found"),
    (["--params", "/nonexistent.json"], "/nonexistent.json: cannot read"),
])
def test_bad_arguments_get_one_line_and_exit_2(plant_fmu, args, match):
    done = run("--fmu", plant_fmu, *args)
    assert done.returncode == 2
    assert match in done.stderr and len(done.stderr.strip().splitlines()) == 1, done.stderr


def test_a_missing_variable_gets_one_line_and_exit_1(plant_fmu, tmp_path):
    done = run("--fmu", plant_fmu, "--map", "course=chi", "--out", str(tmp_path / "x.json"))
    assert done.returncode == 1
    assert "has no variable 'chi' (for course" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1, done.stderr


def test_a_plant_that_never_settles_is_refused(plant_fmu):
    # Severe turbulence: the hold commands cannot hold the course within 1 deg over 10 s, ever.
    plant = {"environment.turbulence": True, "environment.turbulenceW20": 40.0}
    with pytest.raises(ident.IdentificationError, match="does not settle: its (course|altitude|airspeed) still moves by .* "
                                                        "after 300 s"):
        ident.identify(plant_fmu, {}, plant, **SHORT)


def test_a_settled_plant_is_not_held_longer_than_the_window(plant_fmu):
    r = ident.identify(plant_fmu, {}, {"autopilot.kind": 1}, **SHORT)
    assert r.settle_times and all(t == pytest.approx(10.0, abs=0.05) for t in r.settle_times)


def test_a_plant_that_refuses_its_parameters_or_diverges_is_reported():
    with pytest.raises(ident.IdentificationError, match=r"diverged at t = 3 s \(course is nan\)"):
        ident.Plant._check("x", 3.0, {"airspeed": 15.0, "course": math.nan, "altitude": 100.0},
                           {"airspeed": 15.0, "course": 0.0, "altitude": 100.0})
    with pytest.raises(ident.IdentificationError, match="diverged at t = 4 s \\(airspeed 80"):
        ident.Plant._check("x", 4.0, {"airspeed": 80.0, "course": 0.0, "altitude": 100.0},
                           {"airspeed": 15.0, "course": 0.0, "altitude": 100.0})


def test_refused_parameters_are_one_line(plant_fmu, tmp_path):
    done = run("--fmu", plant_fmu, "--plant", "link.latency=7", "--out", str(tmp_path / "x.json"))
    assert done.returncode == 1
    assert "refused its parameters" in done.stderr and "link.latency" in done.stderr


def test_a_set_the_controller_refuses_is_named(controller_fmu):
    # What the command checks before it writes: the controller's exitInitializationMode in the
    # plant's wind. A bank limit the paper's orbit (6.5 deg of bank) cannot be flown within.
    from uav_track.identify import write as writing

    assert writing.try_on_controller(controller_fmu, {"envelope.maxRoll": 0.3}, (0.0, 3.0)) is None
    refused = writing.try_on_controller(controller_fmu, {"envelope.maxRoll": 0.05}, (0.0, 3.0))
    assert refused is not None and "not flyable" in refused, refused


def test_a_steady_turn_fit_that_does_not_describe_the_plant_is_refused():
    # Issue 17's faster twin: turns beyond its bank limit, the lag growing without bound, fitted
    # anyway (residual 40 deg) into T = 19.4 s. Such a fit is refused in one line.
    import numpy as np

    t = np.linspace(0.0, 60.0, 601)
    rate = np.full_like(t, 0.08)  # the aircraft turns at its limit ...
    runaway = np.radians(10.0) + 0.02 * t  # ... while the lag grows
    form = ident.fit_course_forms(runaway, {"course": rate})["course"]
    with pytest.raises(ident.IdentificationError, match=r"steady turns: the best fit \(course form, T = .* s\) leaves .* "
                                                       "unexplained: a lag does not describe this course loop"):
        ident.refuse_poor_turn_fit(form)
    steady = ident.fit_course_forms(5.0 * rate, {"course": rate})["course"]
    ident.refuse_poor_turn_fit(steady)  # a lag T x rate is kept
    assert steady.time_constant == pytest.approx(5.0)


def test_an_acceleration_limit_maps_to_a_thrust_limit_written_only_when_asked(controller_fmu):
    # maxThrust = D(V0) + m 0.8 a_max with the design model's own level-flight drag; reported, and
    # written only with --thrust-limit (held to it the design model saturates on the JSBSim aircraft).
    from uav_track.identify import fits
    from uav_track.identify import write as writing

    declared = writing.Declared(controller_fmu)
    airframe = {"airframe.mass": 1124.9, "airframe.wingArea": 16.165, "airframe.wingSpan": 10.973,
                "airframe.airDensity": 1.1117, "airframe.parasiticDrag": 0.036, "airframe.oswaldEfficiency": 1.0,
                "airframe.maxThrust": 1750.0}
    limits = {"airspeed": fits.Limit("airspeed", 0.2, 0.54, 5.6, saturated=True)}
    drag = writing.level_drag(airframe, 45.0)
    q = 0.5 * 1.1117 * 45.0 ** 2
    cl = 1124.9 * 9.80665 / (q * 16.165)
    assert drag == pytest.approx(q * 16.165 * (0.036 + cl ** 2 / (math.pi * 10.973 ** 2 / 16.165)))
    notes = []
    assert writing.envelope(limits, 45.0, airframe, declared, notes) == {}
    assert "airframe.maxThrust" in notes[0] and "not written" in notes[0]
    written = writing.envelope(limits, 45.0, airframe, declared, [], write_thrust=True)
    assert written["airframe.maxThrust"][0] == pytest.approx(drag + 1124.9 * 0.8 * 0.54, rel=1e-4)
    # A limit looser than the base is never written: identification does not make the model faster.
    assert writing.envelope(limits, 45.0, {**airframe, "airframe.maxThrust": 1000.0}, declared, [], True) == {}


def test_a_slow_channel_with_integral_action_is_told_its_step_lag():
    # A PI autothrottle follows a ramp without steady lag, but with a 21 s step the observer loop
    # s (T s + 1) + ell = 0 is underdamped unled (ell T = 2.1 > 1/4: the c172x's limit cycle);
    # a fast PI loop (0.66 s, UavPlant6Dof) keeps the ramp's lag.
    def identification(step_t, ramp_t):
        fit = ident.FirstOrderFit(gain=1.0, time_constant=step_t, delay=0.0, residual=0.0)
        return ident.Identification(latency=0.0, steps={"airspeed": fit, "course": fit, "altitude": fit},
                                    onsets={}, ramp_time_constants={"airspeed": ramp_t, "altitude": ramp_t},
                                    course_forms={}, heading_rate_form=False, calm=True, trim_airspeed=45.0)

    notes = []
    slow = identification(21.2, -0.5).controller_parameters(notes=notes, ell=0.1)
    assert slow["autopilot.airspeedTimeConstant"] == pytest.approx(21.2)
    assert any("the step's T = 21.2 s" in n and "underdamped" in n for n in notes)
    assert identification(21.2, None).controller_parameters(ell=0.1)["autopilot.airspeedTimeConstant"] == pytest.approx(21.2)
    fast = identification(0.66, 0.44).controller_parameters(ell=0.1)
    assert fast["autopilot.airspeedTimeConstant"] == pytest.approx(0.44)
    # The rule follows the observer gain: ell = 0.01 damps even the 21 s loop (ell T = 0.21).
    assert identification(21.2, -0.5).controller_parameters(ell=0.01)["autopilot.airspeedTimeConstant"] == 0.0
