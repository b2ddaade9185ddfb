"""The paper's scenario end to end through the packaged FMUs (closed-loop issue).

Inclined orbit R = 200 m, V_g = 15 m/s, h0 = 100 m, h_c = 5 m; k1 = 0.2, k2 = 1, k3 = 10,
ell = 0.1; wind 3 m/s from the west; UAV from (-60, -40) m, 100 m, heading north, 15 m/s.
Targets after the transient (from 170 s = two orbits, to 300 s): at 5 Hz the 3-D distance
|eta - eta_d| <= 10 m (inside the paper's ultimate bound, where the paper measured ~15 m); at
50 Hz <= 2 m; the design model on the reference, error.model <= 0.5 m; no command outside the
plant's envelope and no NaN at any time. The distance is computed here from the plant's position
and eq. (16), never read back from the controller.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uav_track.master import CoSimulationError, connect_by_name, inclined_orbit, wind_vector

from support import PAPER_WIND  # scenarios/paper.json

TWO_ORBITS = 170.0
ULTIMATE_BOUND = 10.0  # N/ell with N = 1 m/s, ell = 0.1 1/s (paper, Section III-A)


def distance(t, north, east, down):
    return np.linalg.norm(np.column_stack([north, east, down]) - inclined_orbit(t), axis=1)


def plant_distance(result):
    p = result.plant
    return distance(result.time, p["position.north"], p["position.east"], p["position.down"])


def assert_flyable_everywhere(result):
    c = result.controller
    for fmu in (result.plant, result.controller):
        for name, values in fmu.items():
            assert np.all(np.isfinite(values.astype(float))), name
    assert c["command.airspeed"].min() >= 10.0 and c["command.airspeed"].max() <= 25.0
    assert np.all(np.abs(c["model.roll"]) <= math.radians(45.0) + 1e-12)
    assert np.all(np.abs(c["model.flightPathAngle"]) <= math.radians(15.0) + 1e-12)
    # What the plant flew is what the controller commanded.
    assert np.array_equal(result.plant["command.airspeed"][1:], c["command.airspeed"][1:])


def fly(plant_fmu, controller_fmu, step, plant_start=PAPER_WIND, duration=300.0, **kw):
    return connect_by_name(plant_fmu, controller_fmu, step=step, duration=duration,
                           plant_start=plant_start, **kw)


def model_distance(result):
    """|eta_hat - eta_d| from the controller's model.* outputs and eq. (16) computed here."""
    c = result.controller
    return distance(result.time, c["model.north"], c["model.east"], c["model.down"])


# Bounds at what the law does (docs/closed-loop-bounds.md), besides the paper's 10 m: measured
# 1.01 m / 0.97 m RMS at 5 Hz, 0.225 m / 0.19 m at 50 Hz, design model 8 mm / 4 mm; ~30 % margin
# on the tracking error (set by the link's sampling), 0.02 m on the design model
# (2.5 times its 8 mm).
@pytest.mark.parametrize("step, bound, tight, rms", [(0.2, ULTIMATE_BOUND, 1.3, 1.25), (0.02, 2.0, 0.35, 0.3)],
                         ids=["5Hz", "50Hz"])
def test_fmpy_master_meets_the_paper_targets(plant_fmu, controller_fmu, figures, step, bound, tight, rms):
    result = fly(plant_fmu, controller_fmu, step)
    t = result.time
    d = plant_distance(result)
    after = t >= TWO_ORBITS
    figures("max |eta - eta_d| 170-300 s (m)", d[after].max())
    figures("rms |eta - eta_d| 170-300 s (m)", math.sqrt(np.mean(d[after] ** 2)))
    figures("max |eta_hat - eta_d| 170-300 s (m)", model_distance(result)[after].max())
    assert d[after].max() <= bound
    assert d[after].max() <= tight
    assert math.sqrt(np.mean(d[after] ** 2)) <= rms
    assert model_distance(result)[after].max() <= 0.02
    assert np.allclose(result.controller["error.model"], model_distance(result), atol=1e-9)
    # The controller's own diagnostic agrees with the independent computation.
    assert np.allclose(result.controller["error.tracking"], d, atol=1e-9)
    assert_flyable_everywhere(result)


def test_libcosim_by_name_meets_the_5hz_targets(plant_fmu, controller_fmu, figures):
    from test_libcosim import Execution

    ex = Execution.paper_pair(plant_fmu, controller_fmu, 0.2)
    for name in ("position.north", "position.east", "position.down"):
        ex.watch("plant", name)
    for name in ("command.airspeed", "error.model"):
        ex.watch("controller", name)
    ex.run_until(300.0)
    n = 1500
    t, north = ex.samples("plant", "position.north", n + 10)
    _, east = ex.samples("plant", "position.east", n + 10)
    _, down = ex.samples("plant", "position.down", n + 10)
    _, model_error = ex.samples("controller", "error.model", n + 10)
    _, airspeed = ex.samples("controller", "command.airspeed", n + 10)
    assert len(t) == n and t[-1] == pytest.approx(300.0 - 0.2)
    d = distance(t, north, east, down)
    after = t >= TWO_ORBITS
    figures("libcosim max |eta - eta_d| 170-300 s (m)", d[after].max())
    assert np.all(np.isfinite(d))
    assert d[after].max() <= ULTIMATE_BOUND
    assert d[after].max() <= 1.3  # measured 0.94 m (libcosim exchanges in its own order)
    assert model_error[after].max() <= 0.02
    assert airspeed.min() >= 10.0 and airspeed.max() <= 25.0


WINDS = [(speed, frm) for speed in (0.0, 3.0, 6.0) for frm in (0.0, 90.0, 180.0, 270.0)]


@pytest.mark.parametrize("speed, frm", WINDS, ids=[f"{s:g}mps-from{f:g}" for s, f in WINDS])
def test_wind_sweep_stays_bounded(plant_fmu, controller_fmu, figures, speed, frm):
    north, east = wind_vector(speed, frm)
    start = {"environment.windNorth": north, "environment.windEast": east}
    # At 6 m/s the feasibility check refuses the orbit (see below): flown on purpose here.
    allow = {"trajectory.allowInfeasible": True} if speed > 5.0 else None
    result = fly(plant_fmu, controller_fmu, 0.2, plant_start=start, controller_start=allow)
    d = plant_distance(result)
    after = result.time >= TWO_ORBITS
    figures("max |eta - eta_d| 170-300 s (m)", d[after].max())
    # At 6 m/s the downwind leg needs ~9 m/s of airspeed, below the design model's 10 m/s
    # floor: the envelope saturates and the error grows, but stays inside the 10 m bound.
    assert d[after].max() <= ULTIMATE_BOUND
    # What the law does: <= 1.02 m at 0 and 3 m/s, 8.1-8.3 m at 6 m/s (~10-30 % margin).
    assert d[after].max() <= (1.3 if speed < 5.0 else 9.0)
    assert model_distance(result)[after].max() <= (0.02 if speed < 5.0 else 8.7)
    assert_flyable_everywhere(result)
    margin = result.controller["trajectory.feasibilityMargin"][0]
    assert (margin < 0) == (speed > 5.0), margin


def test_the_orbit_in_6_m_per_s_of_wind_is_refused_before_flight(plant_fmu, controller_fmu):
    """15 m/s over ground with a 6 m/s tailwind is 9 m/s of airspeed: below
    envelope.minAirspeed = 10, so fmi2ExitInitializationMode refuses it, naming the limit."""
    north, east = wind_vector(6.0, 0.0)
    with pytest.raises(CoSimulationError, match=r"trajectory needs 9\.9\d m/s airspeed at t = [\d.]+ s; "
                       r"envelope.minAirspeed = 10 \(0\.0\d m/s under\); worst at t = [\d.]+ s: "
                       r"trajectory needs 9\.\d\d m/s airspeed"):
        fly(plant_fmu, controller_fmu, 0.2,
            plant_start={"environment.windNorth": north, "environment.windEast": east})


@pytest.mark.parametrize("seed", [1, 2, 4])
def test_dryden_turbulence_stays_bounded(plant_fmu, controller_fmu, figures, seed):
    # Light turbulence (W20 = 15 kt, MIL-F-8785C low altitude) on the paper's wind. Gusts are
    # an unknown disturbance N of about 1 m/s rms, so the paper's bound N/ell = 10 m holds only
    # on average; peaks reach ~16 m (seed 4). The design model must stay near the reference.
    start = dict(PAPER_WIND, **{"environment.turbulence": True, "environment.turbulenceSeed": seed})
    result = fly(plant_fmu, controller_fmu, 0.2, plant_start=start)
    d = plant_distance(result)
    after = result.time >= TWO_ORBITS
    figures("max |eta - eta_d| 170-300 s (m)", d[after].max())
    figures("rms |eta - eta_d| 170-300 s (m)", math.sqrt(np.mean(d[after] ** 2)))
    figures("max error.model 170-300 s (m)", result.controller["error.model"][after].max())
    assert d[after].max() <= 20.0
    assert math.sqrt(np.mean(d[after] ** 2)) <= ULTIMATE_BOUND
    assert math.sqrt(np.mean(d[after] ** 2)) <= 6.0  # seeds 1-10: RMS 2.2-5.3 m
    assert model_distance(result)[after].max() <= 3.5  # seeds 1-10: <= 2.9 m
    assert_flyable_everywhere(result)
