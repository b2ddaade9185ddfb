"""Step responses of UavPlant.fmu's autopilot, run by fmpy's own master (simulate_fmu), and a
course ramp run by a hand-written master. The initial state flies level north at 15 m/s at
100 m (heading 0); commands are set as start values, so each response is a step at t = 0."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from support import initialized, settling_time, wrap

SIGNALS = ["position.north", "position.east", "altitude", "airspeed", "course", "heading",
           "flightPathAngle", "roll", "velocity.north", "velocity.east", "velocity.down"]
DT = 0.05


def simulate(path: str, stop: float, start_values=None, dt: float = DT):
    messages = []
    result = simulate_fmu(
        path,
        stop_time=stop,
        output_interval=dt,
        start_values=dict(start_values or {}),
        output=SIGNALS,
        logger=lambda env, name, status, category, message: messages.append((status, message)),
    )
    assert [m for s, m in messages if s >= 3] == []
    assert result["time"][0] == 0.0 and math.isclose(result["time"][-1], stop)
    for name in SIGNALS:
        assert np.all(np.isfinite(result[name])), name
    return result


def test_level_flight_holds_altitude(plant_fmu, figures):
    r = simulate(plant_fmu, 60.0)
    deviation = np.max(np.abs(r["altitude"] - 100.0))
    figures("max |altitude - 100| (m)", deviation)
    assert deviation <= 1.0
    assert np.max(np.abs(np.degrees(wrap(r["course"])))) <= 1.0
    assert np.max(np.abs(r["airspeed"] - 15.0)) <= 0.5
    # It flies north at 15 m/s: 900 m in 60 s from initial.north = -60.
    assert r["position.north"][-1] - r["position.north"][0] == pytest.approx(900.0, rel=0.01)


def step_figures(figures, r, error, band: str, limited: str):
    """The settling time of `error` into `band` ("3 deg"), recorded with its overshoot and the
    largest |r[limited]| (an angle, in degrees); returns (settling time, that largest angle)."""
    tolerance, unit = band.split()
    settle = settling_time(r["time"], error, float(tolerance))
    largest = np.degrees(np.max(np.abs(r[limited])))
    figures(f"settling time to {band} (s)", settle)
    figures(f"overshoot ({unit})", float(np.max(error)))
    figures(f"max |{limited}| (deg)", largest)
    return settle, largest


def test_course_step_of_90_degrees(plant_fmu, figures):
    r = simulate(plant_fmu, 60.0, {"command.course": math.pi / 2})
    error = np.degrees(wrap(r["course"] - math.pi / 2))
    settle, max_roll = step_figures(figures, r, error, "3 deg", "roll")
    assert settle <= 20.0
    assert max_roll <= 45.0 + 1e-6
    # It turns the short way, to the right (positive roll first).
    assert r["roll"][np.argmax(np.abs(r["roll"]))] > 0


def test_altitude_step_of_20_m(plant_fmu, figures):
    r = simulate(plant_fmu, 80.0, {"command.altitude": 120.0})
    error = r["altitude"] - 120.0
    settle, max_gamma = step_figures(figures, r, error, "2 m", "flightPathAngle")
    assert settle <= 40.0
    assert max_gamma <= 15.0 + 1e-6
    # Climbing means a negative down velocity.
    assert np.min(r["velocity.down"]) < -1.0


def test_airspeed_step_of_3_m_per_s(plant_fmu, figures):
    r = simulate(plant_fmu, 60.0, {"command.airspeed": 18.0})
    error = r["airspeed"] - 18.0
    settle = settling_time(r["time"], error, 0.5)
    figures("settling time to 0.5 m/s (s)", settle)
    figures("overshoot (m/s)", float(np.max(error)))
    assert settle <= 20.0
    # Speeding up in level flight: altitude disturbed by at most a few metres.
    assert np.max(np.abs(r["altitude"] - 100.0)) <= 5.0


def test_crosswind_course_hold_while_crabbing(plant_fmu, figures):
    wind = 3.0
    r = simulate(plant_fmu, 60.0, {"environment.windEast": wind, "command.course": 0.0})
    t = r["time"]
    course = np.degrees(wrap(r["course"]))
    crab = np.degrees(wrap(r["heading"] - r["course"]))
    held = t >= 20.0
    figures("settling time to 2 deg (s)", settling_time(t, course, 2.0))
    figures("max |course| after 20 s (deg)", float(np.max(np.abs(course[held]))))
    figures("crab angle after 20 s (deg)", float(np.mean(crab[held])))
    assert np.max(np.abs(course[held])) <= 2.0
    assert np.min(np.abs(crab[held])) > 5.0
    # The wind triangle: heading into the wind (west, negative) by asin(w / Va); ground speed
    # along the track sqrt(Va^2 - w^2), no drift east.
    expected_crab = -math.degrees(math.asin(wind / 15.0))
    assert np.mean(crab[held]) == pytest.approx(expected_crab, abs=1.0)
    assert np.mean(r["velocity.north"][held]) == pytest.approx(math.sqrt(15.0**2 - wind**2), abs=0.3)
    assert np.max(np.abs(r["velocity.east"][held])) <= 0.6


@pytest.mark.parametrize("h", [0.05, 0.2])
def test_course_ramp_is_followed(plant_fmu, figures, h):
    """A hand-written master commands command.course = 0.075 t (sample and hold each step);
    once settled (t >= 30 s) the course follows within 5 degrees."""
    rate = 0.075
    times, courses, rolls = [], [], []
    with initialized(plant_fmu) as plant:
        t = 0.0
        for _ in range(int(round(90.0 / h))):
            plant.set("command.course", rate * t)
            plant.step(h)
            t = plant.time
            times.append(t)
            c, phi = plant.get_many(["course", "roll"])
            courses.append(c)
            rolls.append(phi)
        assert plant.errors() == []
    t = np.asarray(times)
    error = np.degrees(wrap(np.asarray(courses) - rate * t))
    settled = t >= 30.0
    figures("max |course error| after 30 s (deg)", float(np.max(np.abs(error[settled]))))
    assert np.max(np.abs(error[settled])) <= 5.0
    # A steady coordinated turn at 0.075 rad/s and 15 m/s needs roll atan(V omega / g).
    steady_roll = math.degrees(math.atan(15.0 * rate / 9.81))
    mean_roll = float(np.degrees(np.mean(np.asarray(rolls)[settled])))
    figures("mean roll after 30 s (deg)", mean_roll)
    assert mean_roll == pytest.approx(steady_roll, abs=1.5)


def fly_in_turbulence(path: str, seed: int, enabled: bool = True, steps: int = 300):
    with initialized(path, {"environment.turbulence": enabled, "environment.turbulenceSeed": seed}) as plant:
        assert plant.get("environment.turbulence") is enabled
        assert plant.get("environment.turbulenceSeed") == seed
        rows = []
        for _ in range(steps):
            plant.step(0.2)
            rows.append(plant.get_many(["altitude", "course", "airspeed"]))
        return np.asarray(rows)


def test_turbulence_is_seeded_and_the_autopilot_rides_it_out(plant_fmu, figures):
    first, again, other = (fly_in_turbulence(plant_fmu, s) for s in (1, 1, 2))
    calm = fly_in_turbulence(plant_fmu, 1, enabled=False)
    assert np.array_equal(first, again)  # equal seeds, identical gusts
    assert not np.array_equal(first, other)
    altitude_error = np.max(np.abs(first[:, 0] - 100.0))
    course_error = np.degrees(np.max(np.abs(wrap(first[:, 1]))))
    figures("max |altitude - 100| in light turbulence, 60 s (m)", altitude_error)
    figures("max |course| in light turbulence, 60 s (deg)", course_error)
    assert np.max(np.abs(calm[:, 0] - 100.0)) < altitude_error  # the gusts do act
    assert altitude_error > 0.1
    assert altitude_error <= 5.0 and course_error <= 10.0


@pytest.mark.parametrize("turbulence", [False, True], ids=["steady-wind", "turbulence"])
def test_the_position_moves_by_the_integrated_velocity(plant_fmu, figures, turbulence):
    """Through the FMU: Δp = ∫ velocity dt (trapezoid on the 0.01 s outputs, the plant's internal
    step), in a wind with w_n ≠ w_e (a north/east swap anywhere between the wind and the
    position shows as 5 m/s x 60 s), with and without turbulence; and the drift relative to the
    air-mass path V_a (cos psi cos gamma, sin psi cos gamma, -sin gamma) equals w T in steady wind."""
    wind = (2.0, -3.0)
    start = {"environment.windNorth": wind[0], "environment.windEast": wind[1],
             "command.course": 1.0, "command.airspeed": 17.0,
             "environment.turbulence": turbulence, "environment.turbulenceSeed": 3}
    r = simulate(plant_fmu, 60.0, start, dt=0.01)
    t = r["time"]
    p = np.stack([r["position.north"], r["position.east"], -r["altitude"]], axis=1)
    v = np.stack([r["velocity.north"], r["velocity.east"], r["velocity.down"]], axis=1)
    moved, integrated = p[-1] - p[0], np.trapezoid(v, t, axis=0)
    error = np.linalg.norm(moved - integrated)
    figures("|Δp - ∫v dt| over 60 s (m)", error)
    # Trapezoid error ~1e-5 m in steady wind; the gust held per internal step adds a few mm.
    assert error < (0.05 if turbulence else 1e-3), (moved, integrated)
    if not turbulence:
        g, psi, va = r["flightPathAngle"], r["heading"], r["airspeed"]
        air = np.stack([va * np.cos(psi) * np.cos(g), va * np.sin(psi) * np.cos(g), -va * np.sin(g)], axis=1)
        drift = moved - np.trapezoid(air, t, axis=0)
        assert np.linalg.norm(drift - np.array([wind[0], wind[1], 0.0]) * 60.0) < 1e-2, drift
