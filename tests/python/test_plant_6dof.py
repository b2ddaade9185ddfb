"""UavPlant6Dof.fmu through fmpy: validation, the 60 s trim hold, the three step responses of
issue 12 (course 90 deg, altitude +20 m, airspeed +5 m/s: rise time, overshoot, limits), the
trim failures at initialization, and the controller configured for the Aerosonde
(scenarios/aerosonde_6dof.json) flying its orbit through uav_track.master.

The aircraft starts trimmed, level, heading north at 25 m/s and 100 m; commands are start
values, so each response is a step at t = 0. Figures are printed in the pytest summary
("measured figures") and quoted in docs/plants.md."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from uav_track.master import connect_by_name, inclined_orbit
from uav_track.parameter_sets import read_parameter_set
from uav_track.master import Slave
from support import expect_parameter_refused, wrap

ROOT = Path(__file__).resolve().parents[2]
SIGNALS = ["altitude", "airspeed", "course", "roll", "pitch", "sideslip", "surface.elevator",
           "surface.aileron", "surface.rudder", "throttle", "trim.residual", "velocity.north",
           "velocity.east", "velocity.down"]
DT = 0.05
SURFACE_LIMIT = math.pi / 4
MAX_ROLL = math.pi / 4
MAX_PITCH = math.pi / 12


def simulate(path: str, stop: float, start_values=None):
    messages = []
    r = simulate_fmu(path, stop_time=stop, output_interval=DT, start_values=dict(start_values or {}),
                     output=SIGNALS,
                     logger=lambda env, name, status, category, message: messages.append((status, message)))
    assert [m for s, m in messages if s >= 3] == []
    for name in SIGNALS:
        assert np.all(np.isfinite(r[name])), name
    return r


def step_figures(t, y, y0, y1):
    """Rise time 10 -> 90 % (s), overshoot (% of the step) and 2 % settling time (s)."""
    frac = (y - y0) / (y1 - y0)
    rise = t[np.argmax(frac >= 0.9)] - t[np.argmax(frac >= 0.1)]
    overshoot = max(0.0, 100.0 * (frac.max() - 1.0))
    outside = np.nonzero(np.abs(frac - 1.0) > 0.02)[0]
    settle = t[outside[-1] + 1] if len(outside) and outside[-1] + 1 < len(t) else (0.0 if not len(outside) else math.inf)
    return float(rise), float(overshoot), float(settle)


def assert_limits(r):
    assert np.max(np.abs(r["roll"])) <= MAX_ROLL + 0.02
    assert np.max(np.abs(r["pitch"])) <= MAX_PITCH + 0.02
    for s in ("surface.elevator", "surface.aileron", "surface.rudder"):
        assert np.max(np.abs(r[s])) <= SURFACE_LIMIT + 1e-12, s
    assert r["throttle"].min() >= 0.0 and r["throttle"].max() <= 1.0


def test_validates(plant_6dof_fmu):
    assert validate_fmu(plant_6dof_fmu) == []


def test_trimmed_level_flight_holds_60_s(plant_6dof_fmu, figures):
    r = simulate(plant_6dof_fmu, 60.0)
    dh = np.max(np.abs(r["altitude"] - 100.0))
    dv = np.max(np.abs(r["airspeed"] - 25.0))
    figures("max |altitude - 100| (m)", dh, "{:.2e}")
    figures("max |airspeed - 25| (m/s)", dv, "{:.2e}")
    figures("trim residual", r["trim.residual"][-1], "{:.1e}")
    assert dh <= 0.5 and dv <= 0.2
    assert r["trim.residual"][-1] < 1e-9
    # No wind: the ground speed is the airspeed.
    ground = np.sqrt(r["velocity.north"] ** 2 + r["velocity.east"] ** 2 + r["velocity.down"] ** 2)
    assert np.max(np.abs(ground - r["airspeed"])) < 1e-9


def test_course_step_of_90_degrees(plant_6dof_fmu, figures):
    r = simulate(plant_6dof_fmu, 40.0, {"command.course": math.pi / 2})
    course = np.unwrap(r["course"])
    rise, overshoot, settle = step_figures(r["time"], course, 0.0, math.pi / 2)
    for name, value in [("rise time 10-90 % (s)", rise), ("overshoot (%)", overshoot),
                        ("settling time 2 % (s)", settle),
                        ("max |roll| (deg)", np.degrees(np.max(np.abs(r["roll"])))),
                        ("max |sideslip| (deg)", np.degrees(np.max(np.abs(r["sideslip"]))))]:
        figures(name, value, "{:.2f}")
    assert rise <= 6.0 and overshoot <= 5.0 and settle <= 15.0
    assert_limits(r)
    # Banks into the turn (right, positive roll) up to the bank limit, then levels the wings.
    assert np.max(r["roll"]) > 0.9 * MAX_ROLL and abs(r["roll"][-1]) < 0.01
    assert np.max(np.abs(wrap(r["course"][-40:] - math.pi / 2))) < math.radians(0.5)


def test_altitude_step_of_20_m(plant_6dof_fmu, figures):
    r = simulate(plant_6dof_fmu, 40.0, {"command.altitude": 120.0})
    rise, overshoot, settle = step_figures(r["time"], r["altitude"], 100.0, 120.0)
    for name, value in [("rise time 10-90 % (s)", rise), ("overshoot (%)", overshoot),
                        ("settling time 2 % (s)", settle),
                        ("max pitch (deg)", np.degrees(np.max(r["pitch"]))),
                        ("min airspeed (m/s)", r["airspeed"].min())]:
        figures(name, value, "{:.2f}")
    assert rise <= 8.0 and overshoot <= 10.0 and settle <= 20.0
    assert_limits(r)
    # The climb is pitch-limited, and the airspeed loop keeps the speed within 1.5 m/s.
    assert np.max(r["pitch"]) > 0.95 * MAX_PITCH
    assert np.max(np.abs(r["airspeed"] - 25.0)) < 1.5


def test_airspeed_step_of_5_m_s(plant_6dof_fmu, figures):
    r = simulate(plant_6dof_fmu, 40.0, {"command.airspeed": 30.0})
    rise, overshoot, settle = step_figures(r["time"], r["airspeed"], 25.0, 30.0)
    for name, value in [("rise time 10-90 % (s)", rise), ("overshoot (%)", overshoot),
                        ("settling time 2 % (s)", settle),
                        ("max |altitude - 100| (m)", np.max(np.abs(r["altitude"] - 100.0)))]:
        figures(name, value, "{:.2f}")
    assert rise <= 5.0 and overshoot <= 5.0 and settle <= 10.0
    assert_limits(r)
    # Full throttle at first (saturated, no wind-up), the 30 m/s trim throttle at the end.
    assert r["throttle"].max() == 1.0 and 0.85 < r["throttle"][-1] < 0.98
    assert np.max(np.abs(r["altitude"] - 100.0)) < 1.0


@pytest.mark.parametrize("airspeed, condition", [
    (10.0, "below the stall speed"),
    (12.0, "elevator saturated"),
    (40.0, "throttle saturated"),
])
def test_no_trim_is_an_error_naming_the_condition(plant_6dof_fmu, airspeed, condition):
    with Slave(plant_6dof_fmu) as slave:
        slave.instantiate()
        message = expect_parameter_refused(slave, "initial.airspeed", airspeed)
        assert condition in message, message


def test_the_controller_configured_for_the_aerosonde_flies_its_orbit(plant_6dof_fmu, controller_fmu,
                                                                       figures):
    # scenarios/aerosonde_6dof.json: R = 400 m at 25 m/s, a start 320 m outside the orbit, 3 m/s
    # of wind from the west, the paper's 5 Hz link; uncompensated (the controller's defaults).
    params = read_parameter_set(str(ROOT / "scenarios" / "aerosonde_6dof.json"))
    plant_start = params.plant  # with the paper's wind
    r = connect_by_name(plant_6dof_fmu, controller_fmu, step=0.2, duration=400.0,
                        plant_start=plant_start, controller_start=params.controller)
    c = params.controller
    eta_d = inclined_orbit(r.time, radius=c["trajectory.radius"], ground_speed=c["trajectory.groundSpeed"],
                           altitude=c["trajectory.altitude"], amplitude=c["trajectory.altitudeAmplitude"])
    eta = np.column_stack([r.plant["position.north"], r.plant["position.east"], r.plant["position.down"]])
    distance = np.linalg.norm(eta - eta_d, axis=1)
    two_orbits = 4 * math.pi * c["trajectory.radius"] / c["trajectory.groundSpeed"]
    after = r.time >= two_orbits
    figures("max distance after two orbits (m)", distance[after].max(), "{:.2f}")
    figures("RMS distance after two orbits (m)", np.sqrt(np.mean(distance[after] ** 2)), "{:.2f}")
    figures("max |roll| after two orbits (deg)", np.degrees(np.max(np.abs(r.plant["roll"][after]))), "{:.1f}")
    assert distance[0] > 300.0, "a far start"
    assert distance[after].max() <= 3.0
    assert np.max(np.abs(r.plant["roll"])) <= MAX_ROLL + 0.02


def orbit_flight(plant_6dof_fmu, controller_fmu, plant_extra, controller_extra):
    """The Aerosonde parameter set's orbit: the result, and which samples are after two orbits
    with their distance to the orbit."""
    params = read_parameter_set(str(ROOT / "scenarios" / "aerosonde_6dof.json"))
    c = {**params.controller, **controller_extra}
    r = connect_by_name(plant_6dof_fmu, controller_fmu, step=0.2, duration=400.0,
                        plant_start={**params.plant, **plant_extra},
                        controller_start=c)
    eta_d = inclined_orbit(r.time, radius=c["trajectory.radius"], ground_speed=c["trajectory.groundSpeed"],
                           altitude=c["trajectory.altitude"], amplitude=c["trajectory.altitudeAmplitude"])
    eta = np.column_stack([r.plant["position.north"], r.plant["position.east"], r.plant["position.down"]])
    after = r.time >= 4 * math.pi * c["trajectory.radius"] / c["trajectory.groundSpeed"]
    return r, after, np.linalg.norm(eta - eta_d, axis=1)[after]


def orbit_distance(plant_6dof_fmu, controller_fmu, plant_extra, controller_extra):
    """Max and RMS distance after two orbits on the Aerosonde parameter set's orbit."""
    _, _, distance = orbit_flight(plant_6dof_fmu, controller_fmu, plant_extra, controller_extra)
    return float(distance.max()), float(np.sqrt(np.mean(distance ** 2)))


def test_the_identified_compensation_recovers_the_orbit_behind_a_latency(plant_6dof_fmu, controller_fmu, figures):
    # Issue 8's chain on the 6-DOF plant behind a 0.8 s link: identify (shortened flights), tell
    # the controller what was identified, fly the orbit.
    from uav_track.identify import autopilot as ident

    plant = {"environment.windEast": 3.0, "link.latency": 0.8}
    identified = ident.identify(plant_6dof_fmu, {}, plant, turn_rates=(0.0625,), step_duration=20.0,
                                ramp_duration=20.0).controller_parameters()
    for name, value in identified.items():
        figures(f"identified {name}", str(value))
    assert abs(identified["link.latency"] - 0.8) <= 0.1
    # The course and altitude loops have integral action (type 2 on a ramp): nothing to lead.
    assert identified["autopilot.courseTimeConstant"] < 0.1 and identified["autopilot.altitudeTimeConstant"] < 0.1
    worst, rms = orbit_distance(plant_6dof_fmu, controller_fmu, {"link.latency": 0.8}, {})
    worst_c, rms_c = orbit_distance(plant_6dof_fmu, controller_fmu, {"link.latency": 0.8}, identified)
    figures("0.8 s latency, uncompensated: max / RMS distance after two orbits (m)", f"{worst:.2f} / {rms:.2f}")
    figures("0.8 s latency, identified compensation: max / RMS distance after two orbits (m)",
            f"{worst_c:.2f} / {rms_c:.2f}")
    assert worst > 5.0, "the latency costs metres uncompensated"
    assert worst_c <= 3.0
    # Without the latency, the identified airspeed lag alone: the orbit of the uncompensated test
    # (1.65 m), a little tighter.
    worst_0, rms_0 = orbit_distance(plant_6dof_fmu, controller_fmu, {},
                                    {**identified, "link.latency": 0.0})
    figures("no latency, identified airspeed lag led: max / RMS distance after two orbits (m)",
            f"{worst_0:.2f} / {rms_0:.2f}")
    assert worst_0 <= 3.0


def test_estimating_the_lags_online_leaves_the_type_2_loops_unled(plant_6dof_fmu, controller_fmu, figures):
    # Issue 8c: the course and altitude loops integrate their error (no steady lag behind a ramp).
    # The estimator once ran the altitude constant to its 30 s limit (237 m max / 164 m RMS); it
    # must find no lag there and fly close to the uncompensated orbit (1.65 m).
    params = read_parameter_set(str(ROOT / "scenarios" / "aerosonde_6dof.json"))
    c = {**params.controller, "autopilot.estimateLag": True}
    r = connect_by_name(plant_6dof_fmu, controller_fmu, step=0.2, duration=400.0,
                        plant_start=params.plant, controller_start=c)
    eta_d = inclined_orbit(r.time, radius=c["trajectory.radius"], ground_speed=c["trajectory.groundSpeed"],
                           altitude=c["trajectory.altitude"], amplitude=c["trajectory.altitudeAmplitude"])
    eta = np.column_stack([r.plant["position.north"], r.plant["position.east"], r.plant["position.down"]])
    after = r.time >= 4 * math.pi * c["trajectory.radius"] / c["trajectory.groundSpeed"]
    distance = np.linalg.norm(eta - eta_d, axis=1)[after]
    worst, rms = float(distance.max()), float(np.sqrt(np.mean(distance ** 2)))
    t = {n: r.controller[f"estimate.{n}TimeConstant"] for n in ("airspeed", "course", "altitude")}
    figures("estimateLag: max / RMS distance after two orbits (m)", f"{worst:.2f} / {rms:.2f}")
    figures("estimateLag: largest T_V, T_chi, T_h over the flight (s)",
            " ".join(f"{t[n].max():.2f}" for n in t))
    assert max(t["course"].max(), t["altitude"].max()) <= 1.0, "no lag invented on a type-2 loop"
    assert worst <= 3.0


def test_in_turbulence_the_estimator_still_leaves_the_type_2_loops_unled(plant_6dof_fmu, controller_fmu, figures):
    # docs (C7): the instrumental fit's cost on loops with integral action. Light Dryden
    # turbulence, seeds 1-5: course and altitude (type 2) stay refused, and estimating costs
    # nothing against the uncompensated orbit.
    for seed in range(1, 6):
        turbulent = {"environment.turbulence": True, "environment.turbulenceSeed": seed}
        r, after, distance = orbit_flight(plant_6dof_fmu, controller_fmu, turbulent, {"autopilot.estimateLag": True})
        largest = [r.controller[f"estimate.{n}TimeConstant"][after].max() for n in ("airspeed", "course", "altitude")]
        worst, rms = float(distance.max()), float(np.sqrt(np.mean(distance ** 2)))
        worst_off, rms_off = orbit_distance(plant_6dof_fmu, controller_fmu, turbulent, {})
        figures(f"light turbulence seed {seed}: max / RMS off, estimateLag (m); largest T_V T_chi T_h (s)",
                f"{worst_off:.2f} / {rms_off:.2f}, {worst:.2f} / {rms:.2f}; " + " ".join(f"{t:.2f}" for t in largest))
        assert max(largest[1:]) <= 1.0, "no lag invented on a type-2 loop in turbulence"
        assert worst <= worst_off + 1.0 and rms <= rms_off + 0.5
