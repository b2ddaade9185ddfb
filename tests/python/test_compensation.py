"""Issue 8, section 4: latency and autopilot-lag compensation inside TrackingController, on the
packaged FMUs through fmpy (docs/autopilot-compensation.md).

The paper's scenario at 5 Hz, UavPlant with its command link (`link.latency`) and, where named,
the general-aviation autopilot; max |eta - eta_d| after two orbits (170 s), the distance
computed here from the plant's position and eq. (16), never read back from the controller.
"""

from __future__ import annotations

import math

import numpy as np

import pytest

from uav_track.master import Slave, connect_by_name
from support import assert_state_restores_bit_for_bit, expect_parameter_refused
from test_closed_loop import PAPER_WIND, TWO_ORBITS, plant_distance

WARNING = 1  # fmi2Warning


def fly(plant_fmu, controller_fmu, plant=None, controller=None, duration=300.0):
    return connect_by_name(plant_fmu, controller_fmu, step=0.2, duration=duration,
                           plant_start={**PAPER_WIND, **(plant or {})},
                           controller_start=controller or {})


def max_after(result, start=TWO_ORBITS):
    d = plant_distance(result)
    return d[result.time >= start].max()


@pytest.mark.parametrize("latency, told, today, bound", [
    (1.6, 1.6, (13.0, 17.0), 2.0),
    (1.0, 1.0, (7.5, 10.5), 1.5),
    (1.6, 1.2, None, 5.0),
    (1.6, 2.0, None, 5.0),
], ids=["1.6s-told", "1.0s-told", "1.6s-told-1.2s", "1.6s-told-2.0s"])
def test_a_link_latency_told_to_the_controller_is_compensated(
        plant_fmu, controller_fmu, figures, latency, told, today, bound):
    plant = {"link.latency": latency}
    compensated = fly(plant_fmu, controller_fmu, plant, {"link.latency": told})
    error = max_after(compensated)
    figures(f"latency {latency} s, told {told} s: max |eta - eta_d| 170-300 s (m)", error)
    assert error <= bound
    c = compensated.controller
    assert not c["saturated"][compensated.time >= TWO_ORBITS].any()
    # error.observer compares eta with the model as it was tau ago: Theorem 1's bound.
    assert c["error.observer"][compensated.time >= TWO_ORBITS].max() <= 10.0
    if today is not None:
        uncompensated = max_after(fly(plant_fmu, controller_fmu, plant))
        figures(f"latency {latency} s, not told: max |eta - eta_d| 170-300 s (m)", uncompensated)
        assert today[0] <= uncompensated <= today[1]


def test_nothing_told_is_todays_controller(plant_fmu, controller_fmu, figures):
    error = max_after(fly(plant_fmu, controller_fmu))
    figures("tau = 0, T = 0: max |eta - eta_d| 170-300 s (m)", error)
    assert error == pytest.approx(1.01, abs=0.02)


def fly_logged(plant_fmu, controller_fmu, plant, controller, duration):
    """fly() with the controller's logging on (warnings are logged under logStatusWarning)."""
    with Slave(controller_fmu, "controller") as logged:
        logged.instantiate(logging_on=True)
        result = connect_by_name(plant_fmu, logged, step=0.2, duration=duration,
                                 plant_start={**PAPER_WIND, **plant}, controller_start=controller)
    return result, [m.message for m in result.controller_log if m.status == WARNING]


def test_a_latency_beyond_the_observer_margin_is_warned_once(plant_fmu, controller_fmu):
    # ell * tau = 0.3 * 1.6 = 0.48 > 1/e: the bound N/ell no longer holds (docs (C4)).
    _, warnings = fly_logged(plant_fmu, controller_fmu, {"link.latency": 1.6},
                             {"link.latency": 1.6, "ell": 0.3}, duration=20.0)
    assert len(warnings) == 1, warnings
    assert "ell * link.latency > 1/e" in warnings[0]


def test_a_lead_cut_by_a_limit_is_saturated_and_warned_once(plant_fmu, controller_fmu):
    # T = 30 s on the orbit asks for a course lead of 30 * 0.075 rad/s = 2.25 rad > pi/2.
    result, warnings = fly_logged(plant_fmu, controller_fmu, {},
                                  {"autopilot.courseTimeConstant": 30.0,
                                   "autopilot.headingRateForm": True}, duration=120.0)
    assert len(warnings) == 1, warnings
    assert "compensation hit a limit" in warnings[0]
    assert result.controller["saturated"][result.time >= 60.0].any()


@pytest.mark.parametrize("name, value", [
    ("link.latency", 5.5), ("link.latency", -0.1),
    ("autopilot.courseTimeConstant", 31.0), ("autopilot.airspeedTimeConstant", -1.0),
    ("autopilot.altitudeTimeConstant", 1e9),
    ("autopilot.altitudeIntegralGain", 0.5), ("autopilot.altitudeIntegralGain", -0.01),
    ("autopilot.airspeedToAltitudeGain", 101.0), ("autopilot.airspeedToAltitudeFrequency", 0.0),
    ("autopilot.airspeedToAltitudeFrequency", 2.0), ("autopilot.airspeedToAltitudeDamping", 0.01),
])
def test_out_of_range_compensation_parameters_are_refused_naming_them(controller_fmu, name, value):
    with Slave(controller_fmu) as s:
        s.instantiate()
        expect_parameter_refused(s, name, value)


def test_a_compensating_controller_restores_its_state_bit_for_bit(plant_fmu, controller_fmu):
    # The integral outer loop (C13) and the airspeed coupling's band-pass (C14) too: their
    # states are part of the FMU state.
    start = {"link.latency": 1.6, "autopilot.courseTimeConstant": 5.0,
             "autopilot.headingRateForm": True, "autopilot.estimateLag": True,
             "autopilot.altitudeIntegralGain": 0.05, "autopilot.airspeedToAltitudeGain": 5.0,
             "autopilot.airspeedToAltitudeFrequency": 0.1}

    def drive(s: Slave, k: int) -> list:
        t = 0.2 * k
        s.set_many({"position.north": 200 * math.sin(0.075 * t), "position.east": 200 * math.cos(0.075 * t),
                    "position.down": -100.0, "velocity.north": 15 * math.cos(0.075 * t),
                    "velocity.east": -15 * math.sin(0.075 * t), "velocity.down": 0.0, "wind.east": 3.0})
        s.step(0.2)
        return s.get_many(["command.airspeed", "command.course", "command.altitude",
                           "estimate.courseTimeConstant", "error.observer"])

    with Slave(controller_fmu, "first") as s:
        s.initialize(start)
        for k in range(20):  # 4 s: the 1.6 s history is full
            drive(s, k)
        assert_state_restores_bit_for_bit(s, controller_fmu, lambda s: [drive(s, k) for k in range(20, 40)])


GENERAL_AVIATION = {"autopilot.kind": 1}
# UavPlant's general-aviation autopilot: T_V = 1/k_V = 2 s, T_chi = V/(g K) = 5 s at 15 m/s
# (bank proportional to course error), T_h = 1/K_h = 5 s.
TOLD_LAGS = {"autopilot.airspeedTimeConstant": 2.0, "autopilot.courseTimeConstant": 5.0,
             "autopilot.altitudeTimeConstant": 5.0, "autopilot.headingRateForm": True}


def test_a_general_aviation_autopilot_told_its_lags_is_led(plant_fmu, controller_fmu, figures):
    untold = max_after(fly(plant_fmu, controller_fmu, GENERAL_AVIATION))
    figures("general aviation, nothing told: max |eta - eta_d| 170-300 s (m)", untold)
    led = fly(plant_fmu, controller_fmu, GENERAL_AVIATION, TOLD_LAGS)
    error = max_after(led)
    figures("general aviation, T told: max |eta - eta_d| 170-300 s (m)", error)
    assert untold > 30.0
    assert error <= 3.0
    c = led.controller
    assert c["estimate.courseTimeConstant"][-1] == 5.0  # the told value, not estimated


def test_a_general_aviation_autopilot_estimated_online(plant_fmu, controller_fmu, figures):
    result = fly(plant_fmu, controller_fmu, GENERAL_AVIATION,
                 {"autopilot.headingRateForm": True, "autopilot.estimateLag": True}, duration=420.0)
    error = max_after(result, 300.0)
    c = result.controller
    estimates = [c[f"estimate.{n}TimeConstant"][-1] for n in ("airspeed", "course", "altitude")]
    figures("general aviation, estimated online: max |eta - eta_d| 300-420 s (m)", error)
    figures("general aviation, estimates T_V, T_chi, T_h at 420 s (s)", " ".join(f"{t:.2f}" for t in estimates))
    assert error <= 5.0
    assert estimates == pytest.approx([2.0, 5.0, 5.0], rel=0.2)
    # Its altitude does not answer the airspeed command: no coupling is estimated (C14).
    assert c["estimate.airspeedToAltitudeGain"].max() == 0.0


def test_estimating_on_todays_autopilot_changes_little(plant_fmu, controller_fmu, figures):
    # A PI course hold has no steady lag: the estimate must not invent one that hurts.
    result = fly(plant_fmu, controller_fmu, {}, {"autopilot.estimateLag": True})
    error = max_after(result)
    figures("fast autopilot, estimated online: max |eta - eta_d| 170-300 s (m)", error)
    c = result.controller
    largest = [c[f"estimate.{n}TimeConstant"].max() for n in ("airspeed", "course", "altitude")]
    figures("fast autopilot, estimated online: largest T_V, T_chi, T_h (s)", " ".join(f"{t:.2f}" for t in largest))
    # Its course and altitude loops are type 2: the estimator must see (almost) no lag there.
    assert max(largest[1:]) <= 1.0
    assert error <= 1.5
    assert c["estimate.airspeedToAltitudeGain"].max() == 0.0


def test_a_general_aviation_autopilot_behind_a_latency_both_told(plant_fmu, controller_fmu, figures):
    result = fly(plant_fmu, controller_fmu, {**GENERAL_AVIATION, "link.latency": 1.0},
                 {**TOLD_LAGS, "link.latency": 1.0})
    error = max_after(result)
    figures("general aviation and latency 1 s, both told: max |eta - eta_d| 170-300 s (m)", error)
    assert error <= 4.0


def test_a_general_aviation_autopilot_led_with_the_identified_parameters(plant_fmu, controller_fmu, figures):
    # The identify command (uav_track.identify.autopilot, shortened flights as in its own
    # tests) on the same plant, then the paper's flight with what it found.
    from uav_track.identify import autopilot as ident

    plant = {**GENERAL_AVIATION, **PAPER_WIND}
    identified = ident.identify(plant_fmu, {}, plant, turn_rates=(0.1,), step_duration=20.0,
                                ramp_duration=20.0).controller_parameters()
    figures("identified controller parameters", " ".join(f"{k}={v}" for k, v in identified.items()))
    error = max_after(fly(plant_fmu, controller_fmu, GENERAL_AVIATION, identified))
    figures("general aviation, identified parameters: max |eta - eta_d| 170-300 s (m)", error)
    assert error <= 3.5


LIGHT_TURBULENCE = {"environment.turbulence": True}  # W20 = 15 kt, MIL-F-8785C low altitude
ESTIMATING = {"autopilot.headingRateForm": True, "autopilot.estimateLag": True}


def rms_after(result, start):
    d = plant_distance(result)
    return float(np.sqrt(np.mean(d[result.time >= start] ** 2)))


def test_the_online_estimate_is_not_shortened_by_turbulence(plant_fmu, controller_fmu, figures):
    # docs (C7): gusts are noise in the measured channel rate; the instrumental fit against the
    # design model's own rate is not attenuated by it (issue 8's least-squares fit led with
    # T_V 0.2, T_chi 3.0, T_h 0-1.5 s here and flew 23.7-26.3 m max; see
    # examples/lag_estimator_turbulence.rs). Seeds 1-10, 300-420 s, beside the lags told.
    rows = []
    for seed in range(1, 11):
        plant = {**GENERAL_AVIATION, **LIGHT_TURBULENCE, "environment.turbulenceSeed": seed}
        told = fly(plant_fmu, controller_fmu, plant, TOLD_LAGS, duration=420.0)
        estimated = fly(plant_fmu, controller_fmu, plant, ESTIMATING, duration=420.0)
        c = estimated.controller
        t_hat = [c[f"estimate.{n}TimeConstant"][-1] for n in ("airspeed", "course", "altitude")]
        rows.append((seed, max_after(told, 300.0), rms_after(told, 300.0),
                     max_after(estimated, 300.0), rms_after(estimated, 300.0), t_hat))
    for seed, told_max, told_rms, est_max, est_rms, t_hat in rows:
        figures(f"light turbulence seed {seed}: told max/rms, estimated max/rms (m); T_V T_chi T_h (s)",
                f"{told_max:.2f}/{told_rms:.2f} {est_max:.2f}/{est_rms:.2f}; "
                + " ".join(f"{t:.2f}" for t in t_hat))
    told_max, told_rms, est_max, est_rms = (np.array([r[i] for r in rows]) for i in range(1, 5))
    t_hat = np.array([r[5] for r in rows])
    # As good as telling the lags, seed by seed, up to the estimate's scatter.
    assert np.all(est_rms <= 1.25 * told_rms)
    assert np.all(est_max <= 1.4 * told_max)
    assert est_max.max() <= 15.0
    # T_chi within 10 % of 5 s on every seed, T_V within 35 % of 2 s; T_h is either refused (0,
    # too little excitation against the vertical gusts), within a factor of 2.5 of 5 s, or the
    # last fit that had held for a whole memory before the fit lost confidence (docs section 3;
    # seed 6 keeps 1.427 s), so never below 1 s.
    assert np.all(np.abs(t_hat[:, 1] - 5.0) <= 0.5)
    assert np.all(np.abs(t_hat[:, 0] - 2.0) <= 0.7)
    assert np.all((t_hat[:, 2] == 0.0) | ((t_hat[:, 2] >= 1.0) & (t_hat[:, 2] <= 12.5)))
