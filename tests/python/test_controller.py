"""TrackingController.fmu on its own (issue 3).

(a) Lemma 1 with an "ideal autopilot": with ell = 0 a hand-written master feeds the controller
its own design-model position and velocity as measurements each step, so the loop is the
design model alone; its error to the orbit must vanish, inside the flight envelope.
(b) Invalid parameters are refused at fmi2ExitInitializationMode, naming the parameter.
(c) Non-finite inputs are refused and change nothing.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from uav_track.master import Slave
from support import PAPER, expect_error, expect_parameter_refused, initialized, real_outputs

H = 0.2
POSITION = ["position.north", "position.east", "position.down"]
VELOCITY = ["velocity.north", "velocity.east", "velocity.down"]
MODEL_POSITION = ["model.north", "model.east", "model.down"]
MODEL_VELOCITY = ["model.velocity.north", "model.velocity.east", "model.velocity.down"]

# The default orbit, the paper's (trajectory.* parameters of scenarios/paper.json: R = 200 m,
# V_g = 15 m/s, h0 = 100 m, h_c = 5 m), so eta_d(0) = (0, R, -h0) and eta_d'(0) = (R w0, 0,
# h_c w0) with w0 = V_g / R.
R, VG, H0, HC = (PAPER.controller[f"trajectory.{n}"] for n in ("radius", "groundSpeed", "altitude", "altitudeAmplitude"))
W0 = VG / R
ETA_D0 = (0.0, R, -H0)
ETA_D0_DOT = (R * W0, 0.0, HC * W0)


def ideal_autopilot(path: str, position, velocity, duration: float, parameters=None):
    """Runs the controller with ell = 0 closing its loop over its own design model; returns
    (t, outputs by name) with one row per communication point (t = 0 included)."""
    with Slave(path) as s:
        s.instantiate()
        s.setup_experiment(0.0)
        s.set_many({"ell": 0.0, **(parameters or {}),
                    **dict(zip(POSITION, position)), **dict(zip(VELOCITY, velocity))})
        s.enter_initialization_mode()
        s.exit_initialization_mode()
        names = real_outputs(s)
        rows, times = [s.get_many(names)], [0.0]
        for _ in range(int(round(duration / H))):
            model = s.get_many(MODEL_POSITION + MODEL_VELOCITY)
            s.set_many(dict(zip(POSITION + VELOCITY, model)))
            s.step(H)
            times.append(s.time)
            rows.append(s.get_many(names))
        assert s.errors() == []
        envelope = s.get_dict(["envelope.maxRoll", "envelope.maxFlightPathAngle"])
    data = np.asarray(rows)
    return np.asarray(times), {n: data[:, i] for i, n in enumerate(names)}, envelope


def time_below(t: np.ndarray, error: np.ndarray, threshold: float) -> float:
    """First time from which error stays below threshold (inf if never)."""
    above = np.nonzero(error >= threshold)[0]
    if len(above) == 0:
        return float(t[0])
    return float(t[above[-1] + 1]) if above[-1] + 1 < len(t) else math.inf


def check_envelope(out, envelope, figures):
    va = out["command.airspeed"]
    roll = np.abs(out["model.roll"])
    gamma = np.abs(out["model.flightPathAngle"])
    figures("command.airspeed range (m/s)", f"[{va.min():.4f}, {va.max():.4f}]")
    figures("max |model.roll| (deg)", np.degrees(roll.max()))
    figures("max |model.flightPathAngle| (deg)", np.degrees(gamma.max()))
    for name, values in out.items():
        assert np.all(np.isfinite(values)), f"{name} is not finite"
    assert np.all((va >= 10.0) & (va <= 25.0))
    assert envelope["envelope.maxRoll"] == pytest.approx(math.radians(45.0))
    assert envelope["envelope.maxFlightPathAngle"] == pytest.approx(math.radians(15.0))
    assert np.all(roll <= math.radians(45.0) + 1e-9)
    assert np.all(gamma <= math.radians(15.0) + 1e-9)


# trajectory.blendTime = 0 is Lemma 1 on the orbit itself; the default (60 s) fades the start
# offset out of the reference, but error.model is always measured to the orbit eta_d.
BLENDS = [pytest.param({}, id="default-blend"), pytest.param({"trajectory.blendTime": 0.0}, id="no-blend")]


@pytest.mark.parametrize("parameters", BLENDS)
def test_ideal_autopilot_from_12_m_outside_the_orbit(controller_fmu, figures, parameters):
    start = (ETA_D0[0], ETA_D0[1] + 12.0, ETA_D0[2])  # 12 m radially outside, on the east
    t, out, envelope = ideal_autopilot(controller_fmu, start, ETA_D0_DOT, 60.0, parameters)
    error = out["error.model"]
    assert error[0] == pytest.approx(12.0, abs=1e-9)
    figures("error.model stays < 0.05 m from (s)", time_below(t, error, 0.05))
    figures("error.model at 60 s (m)", error[-1])
    assert time_below(t, error, 0.05) <= 60.0
    assert error[-1] < 0.05
    check_envelope(out, envelope, figures)


@pytest.mark.slow
@pytest.mark.parametrize("parameters", BLENDS)
def test_ideal_autopilot_from_the_papers_far_start(controller_fmu, figures, parameters):
    t, out, envelope = ideal_autopilot(controller_fmu, (-60.0, -40.0, -100.0), (15.0, 0.0, 0.0),
                                       150.0, parameters)
    error = out["error.model"]
    figures("error.model at 0 s (m)", error[0])
    figures("error.model stays < 0.5 m from (s)", time_below(t, error, 0.5))
    figures("error.model at 150 s (m)", error[-1])
    assert time_below(t, error, 0.5) <= 150.0
    check_envelope(out, envelope, figures)
    # The reference output is the orbit of eq. (16).
    phase = W0 * t
    assert out["reference.north"] == pytest.approx(R * np.sin(phase), abs=1e-6)
    assert out["reference.east"] == pytest.approx(R * np.cos(phase), abs=1e-6)
    assert out["reference.down"] == pytest.approx(-H0 + HC * np.sin(phase), abs=1e-6)


INVALID = [
    ("k1", 0.0), ("k1", -0.2), ("k2", 0.0), ("k2", -1.0), ("k3", 0.0), ("k3", -10.0),
    ("ell", -0.1), ("trajectory.radius", 0.0), ("trajectory.radius", -200.0),
    ("trajectory.groundSpeed", 0.0), ("trajectory.groundSpeed", -15.0),
    ("airframe.mass", 0.0), ("airframe.mass", -1.56),
]


@pytest.mark.parametrize("name,value", INVALID, ids=[f"{n}={v}" for n, v in INVALID])
def test_an_invalid_parameter_is_refused(controller_fmu, name, value):
    """fmi2Error with a message naming the parameter: at fmi2ExitInitializationMode, or already
    at fmi2SetReal where the model description's declared range excludes the value."""
    with Slave(controller_fmu) as s:
        s.instantiate()
        expect_parameter_refused(s, name, value)


def test_ell_zero_is_valid(controller_fmu):
    with initialized(controller_fmu, {"ell": 0.0}, steps=1) as s:
        assert s.errors() == []


# NaN and +-Inf on every controller input: test_fmi_errors.py
# (test_non_finite_input_is_refused_and_changes_nothing runs on both FMUs).
