"""uav_track.master with FMI 3.0 FMUs: Slave speaks the version its model description names, so
connect_by_name flies FMI 3.0 pairs and mixed pairs on exactly the FMI 2.0 flight; an FMI 3.0
unit's refusal arrives as FMICallException with the unit's message in Slave.log; Boolean, Int32
and String variables and FMU states work as in FMI 2.0."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

from uav_track.master import CoSimulationError, FMICallException, Slave, StepResult, connect_by_name, inclined_orbit

from support import PAPER_WIND  # scenarios/paper.json

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"
FMI3_ERROR = 3

pytestmark = pytest.mark.slow  # several 300 s paper flights (about a second each)


@pytest.fixture(scope="module")
def fmus(built_fmus) -> dict[tuple[str, str], str]:
    """(version, name) -> path, for the plant and the controller in both versions."""
    files = {}
    for name in ("UavPlant", "TrackingController"):
        files["2.0", name] = str(FMU_DIR / f"{name}.fmu")
        files["3.0", name] = str(FMU_DIR / "fmi3" / f"{name}.fmu")
    for path in files.values():
        assert Path(path).is_file(), f"fmu-build did not write {path}"
    return files


def paper(fmus, plant_version, controller_version, duration=300.0, plant_start=PAPER_WIND, **kw):
    return connect_by_name(fmus[plant_version, "UavPlant"], fmus[controller_version, "TrackingController"],
                           step=0.2, duration=duration, plant_start=plant_start, **kw)


@pytest.fixture(scope="module")
def fmi2_flight(fmus):
    return paper(fmus, "2.0", "2.0")


def assert_same_flight(a, b):
    """Every recorded signal of both FMUs equal to the bit, with the same types and names."""
    assert np.array_equal(a.time, b.time)
    for side in ("plant", "controller"):
        x, y = getattr(a, side), getattr(b, side)
        assert list(x) == list(y), side
        for name in x:
            assert x[name].dtype == y[name].dtype, name
            assert np.array_equal(x[name], y[name]), name
    assert [str(c) for c in a.connections] == [str(c) for c in b.connections]
    assert a.unconnected == b.unconnected


def error_figures(result) -> dict[str, float]:
    """The figures the README and docs/closed-loop-bounds.md give for the paper's flight."""
    t, p = result.time, result.plant
    eta = np.column_stack([p[f"position.{a}"] for a in ("north", "east", "down")])
    d = np.linalg.norm(eta - inclined_orbit(t), axis=1)
    after = t >= 170.0
    return {
        "max |eta - eta_d| 170-300 s": d[after].max(),
        "rms |eta - eta_d| 170-300 s": math.sqrt(np.mean(d[after] ** 2)),
        "max error.tracking after 120 s": result.controller["error.tracking"][t >= 120.0].max(),
        "max error.model 170-300 s": result.controller["error.model"][after].max(),
    }


def test_the_paper_flight_of_two_fmi3_units_is_the_fmi2_flight(fmus, fmi2_flight, figures):
    fmi3 = paper(fmus, "3.0", "3.0")
    assert len(fmi3) == 1501
    assert_same_flight(fmi3, fmi2_flight)
    got, want = error_figures(fmi3), error_figures(fmi2_flight)
    assert got == want
    for name, value in got.items():
        figures(f"{name} (m)", value)
    assert got["max |eta - eta_d| 170-300 s"] <= 1.3  # the paper's scenario, as flown in FMI 2.0
    # FMI 3.0's independent variable is not a signal; Boolean and Int32 outputs keep their types.
    assert "time" not in fmi3.plant and "time" not in fmi3.controller
    assert fmi3.controller["saturated"].dtype == bool and fmi3.controller["saturation"].dtype == np.int64
    assert fmi3.plant_log == [] and fmi3.controller_log == []


@pytest.mark.parametrize("plant_version, controller_version", [("2.0", "3.0"), ("3.0", "2.0")],
                         ids=["fmi2-plant-fmi3-controller", "fmi3-plant-fmi2-controller"])
def test_a_mixed_pair_flies_the_fmi2_flight(fmus, fmi2_flight, plant_version, controller_version):
    mixed = paper(fmus, plant_version, controller_version)
    assert_same_flight(mixed, fmi2_flight)
    assert error_figures(mixed) == error_figures(fmi2_flight)


def test_boolean_int32_and_string_start_values_fly_as_in_fmi2(fmus):
    """Turbulence switched on (Boolean) with another seed (Int32) on the plant; the controller's
    link hold (String) and a clockwise orbit (Boolean): every version pair flies one flight."""
    plant_start = {**PAPER_WIND, "environment.turbulence": True, "environment.turbulenceSeed": 7}
    controller_start = {"link.hold": "sameStep", "trajectory.clockwise": True}
    flights = {(p, c): paper(fmus, p, c, duration=60.0, plant_start=plant_start, controller_start=controller_start)
               for p in ("2.0", "3.0") for c in ("2.0", "3.0")}
    reference = flights["2.0", "2.0"]
    calm = paper(fmus, "2.0", "2.0", duration=60.0, controller_start=controller_start)
    assert not np.array_equal(reference.plant["wind.north"], calm.plant["wind.north"])  # the gusts are on
    for flight in flights.values():
        assert_same_flight(flight, reference)


def test_an_fmi3_refusal_is_an_fmi_call_exception_with_the_units_message(fmus):
    with Slave(fmus["3.0", "TrackingController"], "controller") as s:
        assert s.fmi_version == "3.0"
        s.instantiate()
        s.setup_experiment(0.0, 300.0)
        s.set("ell", -1.0)  # accepted here, checked when initialization ends
        s.enter_initialization_mode()
        with pytest.raises(FMICallException) as refused:
            s.exit_initialization_mode()
        assert (refused.value.function, refused.value.status) == ("fmi3ExitInitializationMode", FMI3_ERROR)
        [message] = [m for m in s.log if m.status == FMI3_ERROR]
        assert (message.instance, message.status_name) == ("controller", "Error")
        assert message.message.startswith("fmi3ExitInitializationMode: invalid parameter: ell = -1.0 refused")
        assert s.errors() == [message.message]
        # The instance is in the error state: the next step is refused with a message too.
        with pytest.raises(FMICallException) as again:
            s.do_step(0.0, 0.2)
        assert again.value.function == "fmi3DoStep" and "illegal call sequence" in s.errors()[-1]


def test_an_fmi3_refusal_in_connect_by_name_carries_the_message_as_in_fmi2(fmus):
    failures = {}
    for version in ("2.0", "3.0"):
        with pytest.raises(CoSimulationError) as failed:
            paper(fmus, version, version, controller_start={"ell": -1.0})
        assert isinstance(failed.value.__cause__, FMICallException) and failed.value.time == 0.0
        [logged] = [m.message for m in failed.value.controller_log if m.status == FMI3_ERROR]
        assert logged in str(failed.value)
        failures[version] = logged
    # The same refusal, in each version's function names.
    assert failures["3.0"] == failures["2.0"].replace("fmi2", "fmi3")


def test_boolean_int32_and_string_variables_of_an_fmi3_instance(fmus):
    with Slave(fmus["3.0", "UavPlant"]) as plant, Slave(fmus["3.0", "TrackingController"]) as controller:
        assert [plant.type_of(n) for n in ("environment.turbulence", "environment.turbulenceSeed", "airspeed")] == \
            ["Boolean", "Int32", "Float64"]
        assert controller.type_of("link.hold") == "String"
        # The declared start values, as values of their types.
        assert [plant.start(n) for n in ("environment.turbulence", "environment.turbulenceSeed", "autopilot.kind")] == \
            [False, 1, 0]
        assert (controller.start("link.hold"), controller.start("useVelocityInput")) == ("off", True)
        assert controller.start("saturated") is None  # an output: calculated, no start
        for s in (plant, controller):
            s.instantiate()
            s.setup_experiment(0.0, 10.0)
        # Set in the instantiated state, read in initialization mode (the units refuse reads before).
        plant.set_many({"environment.turbulence": True, "environment.turbulenceSeed": 12345,
                        "environment.windEast": 3.0})
        controller.set_many({"link.hold": "nextStep", "trajectory.clockwise": True})
        for s in (plant, controller):
            s.enter_initialization_mode()
        seed_wind_turbulence = ["environment.turbulenceSeed", "environment.windEast", "environment.turbulence"]
        assert plant.get_many(seed_wind_turbulence) == [12345, 3.0, True]
        assert plant.get("autopilot.kind") == 0
        assert controller.get_dict(["link.hold", "trajectory.kind", "trajectory.clockwise", "useVelocityInput"]) == {
            "link.hold": "nextStep", "trajectory.kind": "inclinedOrbit", "trajectory.clockwise": True,
            "useVelocityInput": True}
        controller.set("link.hold", "sameStep")
        assert controller.get("link.hold") == "sameStep"
        with pytest.raises(KeyError, match="no variable 'nope'"):
            plant.get("nope")
        # An Int32 outside the declared range is refused when initialization ends, naming it.
        plant.set("autopilot.kind", 2)
        with pytest.raises(FMICallException) as refused:
            plant.exit_initialization_mode()
        assert refused.value.function == "fmi3ExitInitializationMode"
        assert "autopilot.kind = 2.0 refused: outside the declared range" in plant.errors()[-1]
        controller.exit_initialization_mode()
        controller.step(0.2)
        saturated, saturation = controller.get_many(["saturated", "saturation"])
        assert type(saturated) is bool and type(saturation) is int
        assert saturated == (saturation > 0)  # the bit set and its summary, read in one call each


def north_after_steps(slave: Slave, n: int) -> list[float]:
    out = []
    for _ in range(n):
        slave.step(0.2)
        out.append(slave.get("position.north"))
    return out


def test_fmi3_steps_report_their_flags_and_states_restore_the_time(fmus):
    with Slave(fmus["3.0", "UavPlant"]) as s, Slave(fmus["2.0", "UavPlant"]) as fmi2:
        for slave in (s, fmi2):
            slave.initialize({"command.course": 0.3}, 0.0, 10.0)
        assert fmi2.step(0.2) is None
        assert s.step(0.2) == StepResult(False, False, False, pytest.approx(0.2)) and s.time == 0.2
        state = s.get_state()
        blob = s.serialize_state(state)
        after = north_after_steps(s, 5)
        assert s.time == pytest.approx(1.2) and s.get("time") == pytest.approx(1.2)
        s.set_state(state)  # the time read back from the unit's independent variable
        assert s.time == pytest.approx(0.2)
        assert north_after_steps(s, 5) == after
        restored = s.deserialize_state(blob)
        s.set_state(restored)
        assert s.time == pytest.approx(0.2)
        assert north_after_steps(s, 5) == after
        s.set_state(state, time=0.2)
        assert s.time == 0.2
        s.free_state(state)
        s.free_state(restored)
        # The same flight as the FMI 2.0 unit's.
        assert north_after_steps(fmi2, 5) == after
