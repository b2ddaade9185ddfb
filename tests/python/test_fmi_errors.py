"""The FMI layer refuses what the standard forbids, with fmi2Error and a logged message, and
leaves the instance as it was: call sequence, value references, non-finite values, step sizes,
communication points, invalid parameters; fmi2Reset and fmi2SetFMUstate leave the error state."""

from __future__ import annotations

import math
import re

import pytest

from uav_track.master import FMICallException, Slave
from support import FMI2_ERROR, expect_error, expect_parameter_refused, initialized

ILLEGAL = "illegal call sequence"


@pytest.fixture(params=["plant", "controller"])
def fmu(request, plant_fmu, controller_fmu) -> str:
    return {"plant": plant_fmu, "controller": controller_fmu}[request.param]


def an_input(slave: Slave) -> str:
    return slave.names("input")[0]


def a_fixed_parameter(slave: Slave) -> str:
    return next(n for n in slave.names("parameter")
                if slave.variables[n].variability == "fixed" and slave.type_of(n) == "Real")


def an_output(slave: Slave) -> str:
    return next(n for n in slave.names("output") if slave.type_of(n) == "Real")


# ---- call sequence ---------------------------------------------------------------------------


def test_do_step_before_initialization(fmu):
    with Slave(fmu) as s:
        s.instantiate()
        expect_error(s, s.do_step, 0.0, 0.2, match=rf"fmi2DoStep: {ILLEGAL}.*Instantiated")
        s.setup_experiment(0.0)
        s.enter_initialization_mode()
        expect_error(s, s.do_step, 0.0, 0.2, match=rf"fmi2DoStep: {ILLEGAL}.*InitializationMode")
        # A refused call has no effect: initialization still completes and steps work.
        s.exit_initialization_mode()
        s.step(0.2)


def test_get_real_before_initialization_mode(fmu):
    with Slave(fmu) as s:
        s.instantiate()
        expect_error(s, s.get, an_output(s), match=rf"fmi2Get(Real|Boolean|Integer): {ILLEGAL}.*Instantiated")
        s.setup_experiment(0.0)
        s.enter_initialization_mode()
        assert math.isfinite(s.get(an_output(s)))  # allowed from initialization mode on


def test_exit_initialization_mode_twice(fmu):
    with initialized(fmu) as s:
        expect_error(s, s.exit_initialization_mode, match=rf"fmi2ExitInitializationMode: {ILLEGAL}")


def test_enter_initialization_mode_twice_and_setup_after_it(fmu):
    with Slave(fmu) as s:
        s.instantiate()
        s.setup_experiment(0.0)
        s.enter_initialization_mode()
        expect_error(s, s.enter_initialization_mode, match=ILLEGAL)
        expect_error(s, s.setup_experiment, 0.0, match=ILLEGAL)


def test_set_real_on_an_output(fmu):
    with initialized(fmu) as s:
        name = an_output(s)
        before = s.get(name)
        expect_error(s, s.set, name, 1.0, match=rf"{name}.*output.*cannot be set")
        assert s.get(name) == before


def test_set_real_on_a_fixed_parameter_after_initialization(fmu):
    with initialized(fmu) as s:
        name = a_fixed_parameter(s)
        before = s.get(name)
        expect_error(s, s.set, name, before + 1.0, match=rf"{name}.*fixed parameter.*cannot be set")
        assert s.get(name) == before


def test_set_and_do_step_after_terminate(fmu):
    with initialized(fmu, steps=2) as s:
        s.terminate()
        expect_error(s, s.do_step, s.time, 0.2, match=rf"fmi2DoStep: {ILLEGAL}.*Terminated")
        expect_error(s, s.terminate, match=ILLEGAL)
        assert math.isfinite(s.get(an_output(s)))  # values can still be read


# ---- value references and types --------------------------------------------------------------


@pytest.mark.parametrize("operation", ["get", "set"])
def test_unknown_value_reference(fmu, operation):
    with initialized(fmu) as s:
        vr = max(v.valueReference for v in s.variables.values()) + 1
        call = s.fmu.getReal if operation == "get" else (lambda vrs: s.fmu.setReal(vrs, [0.0]))
        expect_error(s, call, [vr], match=rf"unknown valueReference {vr}")


def test_value_reference_of_another_type(fmu):
    with initialized(fmu) as s:
        name = an_input(s)
        expect_error(s, s.fmu.getBoolean, [s.vr(name)], match=rf"{name}.*Real, not Boolean")


# ---- non-finite and out-of-range values --------------------------------------------------------


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_input_is_refused_and_changes_nothing(fmu, value):
    with Slave(fmu) as probe:
        inputs = probe.names("input")
    for name in inputs:
        with initialized(fmu, steps=5) as s:
            outputs = s.names("output")
            before = s.get_many(outputs)
            inputs_before = s.get_many(inputs)
            expect_error(s, s.set, name, value, match=rf"{re.escape(name)} = .*refused.*finite")
            after = s.get_many(outputs)
            assert after == before, name
            assert all(math.isfinite(x) for x in after if not isinstance(x, bool)), name
            assert s.get_many(inputs) == inputs_before, name


def test_out_of_range_input_is_refused(plant_fmu):
    with initialized(plant_fmu) as s:
        expect_error(s, s.set, "command.course", 1e9, match=r"command.course = .*outside the declared range")
        assert s.get("command.course") == 0.0


def test_a_set_is_all_or_nothing(fmu):
    """One refused value in an fmi2SetReal call leaves every variable of the call unchanged."""
    with initialized(fmu) as s:
        a, b = s.names("input")[:2]
        before = s.get_many([a, b])
        with pytest.raises(FMICallException):
            s.fmu.setReal([s.vr(a), s.vr(b)], [before[0] + 1.0, math.nan])
        assert s.get_many([a, b]) == before


def test_a_long_set_is_all_or_nothing(controller_fmu):
    """The same for a call with more values than the layer's 32-value conversion buffer: all
    Real inputs and parameters of the controller in one fmi2SetReal, the last one NaN."""
    with Slave(controller_fmu) as s:
        s.instantiate()
        s.setup_experiment(0.0)
        names = [n for n in s.names(("input", "parameter")) if s.type_of(n) == "Real"]
        assert len(names) > 32
        vrs = [s.vr(n) for n in names]
        starts = [float(s.variables[n].start) for n in names]
        with pytest.raises(FMICallException) as failure:
            s.fmu.setReal(vrs, [x + 0.5 for x in starts[:-1]] + [math.nan])
        assert failure.value.status == FMI2_ERROR
        # Readable in the error state: nothing may have been written.
        changed = [n for n, x, y in zip(names, starts, s.fmu.getReal(vrs)) if x != y]
        assert changed == [], f"a refused fmi2SetReal still wrote {len(changed)} values: {changed[:5]}..."


# ---- step size and communication points --------------------------------------------------------


@pytest.mark.parametrize("h", [0.0, -0.2, math.nan, math.inf])
def test_non_positive_or_non_finite_step_is_refused(fmu, h):
    with initialized(fmu, steps=1) as s:
        before = s.get_many(s.names("output"))
        expect_error(s, s.do_step, s.time, h, match=r"communicationStepSize must be finite and > 0")
        assert s.get_many(s.names("output")) == before


@pytest.mark.parametrize("current", [0.4, 0.0, 0.2 - 1e-6, math.nan])
def test_a_skipped_or_repeated_communication_point_is_refused(fmu, current):
    # The FMU is at t = 0.2 after one step: 0.4 skips a point, 0.0 goes back.
    with initialized(fmu, steps=1) as s:
        before = s.get_many(s.names("output"))
        expect_error(s, s.do_step, current, 0.2, match=r"does not match the FMU's time 0.2")
        assert s.get_many(s.names("output")) == before


def test_a_step_beyond_stop_time_is_refused(fmu):
    with Slave(fmu) as s:
        s.initialize(stop_time=0.4)
        s.step(0.2)
        s.step(0.2)
        expect_error(s, s.step, 0.2, match=r"beyond stopTime")


# ---- the error state and leaving it ------------------------------------------------------------


def test_after_an_error_stepping_and_setting_are_refused_but_reading_is_not(fmu):
    with initialized(fmu, steps=1) as s:
        expect_error(s, s.set, an_input(s), math.nan, match="finite")
        expect_error(s, s.do_step, s.time, 0.2, match=rf"fmi2DoStep: {ILLEGAL}.*Error")
        expect_error(s, s.set, an_input(s), 1.0, match=rf"{ILLEGAL}.*Error")
        assert math.isfinite(s.get(an_output(s)))


def test_reset_recovers_from_the_error_state(fmu):
    with Slave(fmu, "reference") as fresh:
        fresh.initialize()
        for _ in range(10):
            fresh.step(0.2)
        expected = fresh.get_many(fresh.names("output"))
    with Slave(fmu) as s:
        s.instantiate()
        s.setup_experiment(0.0)
        parameter = a_fixed_parameter(s)
        s.set(parameter, float(s.variables[parameter].start) + 0.25)  # undone by the reset
        s.enter_initialization_mode()
        s.exit_initialization_mode()
        s.step(0.2)
        expect_error(s, s.do_step, 0.0, 0.2, match="does not match")
        n_errors = len(s.errors())
        s.reset()
        s.initialize()  # defaults again: the reset restored the start values
        assert s.get(parameter) == float(s.variables[parameter].start)
        for _ in range(10):
            s.step(0.2)
        assert s.get_many(s.names("output")) == expected
        assert len(s.errors()) == n_errors


def test_set_fmu_state_recovers_from_the_error_state(fmu):
    with initialized(fmu, steps=3) as s:
        state = s.get_state()
        before = s.get_many(s.names("output"))
        expect_error(s, s.set, an_input(s), math.inf, match="finite")
        s.set_state(state)
        assert s.get_many(s.names("output")) == before
        s.do_step(0.6, 0.2)  # stepping works again
        s.free_state(state)


@pytest.mark.parametrize("name,value", [
    ("initial.airspeed", 2.0),
    ("initial.airspeed", 100.0),
    # Below the airframe's stall speed sqrt(2 m g / (rho S CLmax)) = 8.8 m/s: a check that
    # needs the other parameters, so it can only happen at fmi2ExitInitializationMode.
    ("initial.airspeed", 8.0),
    ("airframe.mass", 0.0),
    ("airframe.mass", -1.0),
])
def test_an_invalid_plant_parameter_is_refused(plant_fmu, name, value):
    """Refused with a message naming it, at fmi2SetReal if the model description's range
    excludes it, else at fmi2ExitInitializationMode; fmi2Reset then allows a valid start."""
    with Slave(plant_fmu) as s:
        s.instantiate()
        expect_parameter_refused(s, name, value)
        s.reset()
        s.initialize({"initial.airspeed": 18.0, "command.airspeed": 18.0})
        s.step(0.2)
        assert s.get("airspeed") == pytest.approx(18.0, abs=0.05)


def test_a_valid_initial_airspeed_is_accepted(plant_fmu):
    with Slave(plant_fmu) as s:
        s.initialize({"initial.airspeed": 10.0, "command.airspeed": 10.0})
        s.step(0.2)
        assert s.errors() == []
        assert s.get("airspeed") == pytest.approx(10.0, abs=0.05)


def test_errors_are_logged_without_debug_logging_and_calls_only_with_it(plant_fmu):
    with Slave(plant_fmu) as s:
        s.instantiate(logging_on=False)
        s.initialize()
        s.step(0.2)
        assert s.log == []  # nothing below error is logged when logging is off
        s.fmu.setDebugLogging(True, ["logCalls"])
        s.step(0.2)
        assert any("fmi2DoStep" in m.message and m.category == "logCalls" for m in s.log)
        s.fmu.setDebugLogging(False, [])
        n = len(s.log)
        s.step(0.2)
        assert len(s.log) == n
        expect_error(s, s.do_step, 0.0, 0.2, match="does not match")
        assert s.log[-1].category == "logStatusError"
        assert s.log[-1].instance == s.instance_name


def test_an_unknown_log_category_is_refused(plant_fmu):
    with initialized(plant_fmu) as s:
        expect_error(s, s.fmu.setDebugLogging, True, ["noSuchCategory"], match="unknown log category")
