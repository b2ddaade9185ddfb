"""Issue 21: the link's sample-and-hold compensated inside TrackingController (`link.hold`,
docs/autopilot-compensation.md section 4), per master kind and per FMI version.

A master hands the command the controller outputs at t_k to the plant either for the coming step
(parallel / Jacobi: libcosim, SSP runners, a real link -> `nextStep`) or for the step that ends
at t_k (Gauss-Seidel with the controller stepped first, uav_track.master -> `sameStep`). The
paper's scenario in its 3 m/s wind; max |eta - eta_d| after two orbits, from the plant's position
and eq. (16), never read from the controller (whose error.tracking a Jacobi master reads one
step stale).
"""

from __future__ import annotations

import numpy as np
import pytest

from uav_track.master import Slave, inclined_orbit
from support import expect_error
from test_fmi3 import COMMANDS, FMI3_DIR, MEASURED, PAPER_WIND, Unit
from test_libcosim import NS, Execution

TWO_ORBITS = 170.0
DURATION = 300.0


class Controller(Unit):
    """A Unit that also sets String parameters (link.hold)."""

    def set(self, values: dict) -> None:
        strings = {k: v for k, v in values.items() if self.types[k] == "String"}
        for name, value in strings.items():
            self.fmu.setString([self.vrs[name]], [value])
        super().set({k: v for k, v in values.items() if k not in strings})


def fly(plant_path, controller_path, step, order, controller_start, duration=DURATION, plant_start=None):
    """Max |eta - eta_d| after two orbits of the paper's scenario, one master of either order."""
    plant, controller = Unit(plant_path, "plant"), Controller(controller_path, "controller")
    n = int(round(duration / step))
    worst = 0.0
    try:
        plant.set({**PAPER_WIND, **(plant_start or {})})
        plant.enter(0.0, n * step)
        plant.fmu.exitInitializationMode()
        controller.enter(0.0, n * step)
        controller.set(controller_start)
        controller.set(dict(zip(MEASURED, plant.get(MEASURED))))
        controller.fmu.exitInitializationMode()
        plant.set(dict(zip(COMMANDS, controller.get(COMMANDS))))
        for k in range(n):
            t = k * step
            if order == "controller-first":
                controller.step(t, step)
                plant.set(dict(zip(COMMANDS, controller.get(COMMANDS))))
                plant.step(t, step)
                controller.set(dict(zip(MEASURED, plant.get(MEASURED))))
            else:  # Jacobi: both step on the values exchanged at t
                measured, commands = plant.get(MEASURED), controller.get(COMMANDS)
                controller.set(dict(zip(MEASURED, measured)))
                plant.set(dict(zip(COMMANDS, commands)))
                controller.step(t, step)
                plant.step(t, step)
            if (k + 1) * step >= TWO_ORBITS:
                position = np.asarray(plant.get(MEASURED[:3]))
                worst = max(worst, float(np.linalg.norm(position - inclined_orbit([(k + 1) * step])[0])))
        return worst
    finally:
        plant.close()
        controller.close()


def files(version, plant_fmu, controller_fmu):
    if version == "2.0":
        return plant_fmu, controller_fmu
    return FMI3_DIR / "UavPlant.fmu", FMI3_DIR / "TrackingController.fmu"


# Each version at 1 Hz, FMI 2.0 also at 5 Hz (the 5 Hz figures with the hold off are asserted by
# test_compensation.py and test_ssp.py); the untold flight only at 1 Hz, where the hold matters most.
@pytest.mark.parametrize("version, step, bound, untold", [
    ("2.0", 0.2, 0.25, None), ("2.0", 1.0, 0.3, (3.9, 5.2)), ("3.0", 1.0, 0.3, None),
], ids=["FMI2-5Hz", "FMI2-1Hz", "FMI3-1Hz"])
@pytest.mark.parametrize("order, hold", [("controller-first", "sameStep"), ("jacobi", "nextStep")])
def test_the_hold_told_flies_a_slow_link_like_a_fast_one(
        plant_fmu, controller_fmu, figures, version, order, hold, step, bound, untold):
    plant, controller = files(version, plant_fmu, controller_fmu)
    error = fly(plant, controller, step, order, {"link.hold": hold})
    figures(f"FMI {version}, {order}, {1 / step:g} Hz, link.hold = {hold}: max |eta - eta_d| (m)", error)
    assert error <= bound
    if untold is not None:
        off = fly(plant, controller, step, order, {})
        figures(f"FMI {version}, {order}, {1 / step:g} Hz, link.hold = off: max |eta - eta_d| (m)", off)
        assert untold[0] <= off <= untold[1]


@pytest.mark.parametrize("order, wrong", [("controller-first", "nextStep"), ("jacobi", "sameStep")])
def test_the_wrong_order_told_is_worse_than_off(plant_fmu, controller_fmu, figures, order, wrong):
    # Why off is the default: the FMU cannot see the master's order, and telling the other one
    # doubles the hold's error (off sits halfway between the two).
    off = fly(plant_fmu, controller_fmu, 1.0, order, {})
    told = fly(plant_fmu, controller_fmu, 1.0, order, {"link.hold": wrong})
    figures(f"{order}, 1 Hz, link.hold = {wrong} (the wrong order): max |eta - eta_d| (m)", told)
    assert told > 1.5 * off


def test_a_hold_told_with_a_latency_compensates_both(plant_fmu, controller_fmu, figures):
    # docs/results.md's 1.6 s link at 1 Hz through a Jacobi master: latency and hold told.
    error = fly(plant_fmu, controller_fmu, 1.0, "jacobi", {"link.latency": 1.6, "link.hold": "nextStep"},
                plant_start={"link.latency": 1.6})
    figures("Jacobi, 1 Hz, 1.6 s link, latency and hold told: max |eta - eta_d| (m)", error)
    assert error <= 0.3


def test_libcosim_with_the_hold_told(plant_fmu, controller_fmu, figures):
    # libcosim's fixed-step algorithm is a parallel (Jacobi) master: nextStep.
    results = {}
    for hold in ("off", "nextStep"):
        ex = Execution.paper_pair(plant_fmu, controller_fmu, step=1.0)
        c = ex.slaves["controller"]
        assert ex.execution.string_initial_value(c, ex.ref("controller", "link.hold"), hold)
        for name in MEASURED[:3]:
            ex.watch("plant", name)
        ex.run_until(DURATION)
        count = int(DURATION) + 2
        series = [ex.samples("plant", name, count) for name in MEASURED[:3]]
        times = series[0][0]
        position = np.column_stack([s[1] for s in series])
        after = times >= TWO_ORBITS
        results[hold] = float(np.linalg.norm(position[after] - inclined_orbit(times[after]), axis=1).max())
        figures(f"libcosim, 1 Hz, link.hold = {hold}: max |eta - eta_d| (m)", results[hold])
    assert results["nextStep"] <= 0.3
    assert results["off"] >= 3.0


def test_an_unknown_hold_is_refused_naming_the_holds(controller_fmu):
    with Slave(controller_fmu, "controller") as c:
        c.instantiate()
        c.setup_experiment(0.0)
        c.set("link.hold", "everyStep")
        c.enter_initialization_mode()
        message = expect_error(c, c.exit_initialization_mode, match=r"link\.hold")
    assert all(name in message for name in ("off", "nextStep", "sameStep")), message
