"""Hostile-master cases for the FMUs, one per function, each meant to run in its own process
(`python cases.py CASE`) so that a crash or a hang fails that case alone. `python cases.py --list`
lists them. A case passes by returning; it fails by raising (exit code 1) or by crashing.

Cases written with the helpers that fmi.Instance and fmi3.Instance share run against both
versions: `CASE_<FMU>` is the FMI 2.0 unit, `CASE_<FMU>_fmi3` the FMI 3.0 one. Cases of calls
only one version has are FMI 2.0 here and FMI 3.0 in cases_fmi3.py (registered below).

Driven by test_hostile_cases.py; usable by hand: `.venv/bin/python tests/python/hostile/cases.py
state_machine_UavPlant`.
"""

from __future__ import annotations

import ctypes as C
import math
import mmap
import os
import struct
import sys
import threading
from pathlib import Path

import fmi
import fmi3
from fmi import (
    CO_SIMULATION,
    CTRL_TO_PLANT,
    ERROR,
    NAMES,
    OK,
    other_fmu,
    PLANT_TO_CTRL,
    Library,
    Log,
    description,
    exchange_step,
    extracted,
    library_path,
    make_callbacks,
    paper_plant_params,
    real_array,
    vr_array,
)

# cases_fmi3.py imports this module by name; running it as a script must not make a second copy.
sys.modules.setdefault("cases", sys.modules[__name__])

CASES = {}
BINDINGS = {2: fmi, 3: fmi3}


def case(fn=None, *, per_fmu=False, versions=(2,)):
    """Registers a case. With versions=(2, 3) the case takes the FMI version as its last
    argument and is registered once per version (the FMI 3.0 one with the suffix _fmi3)."""
    def register(f):
        for v in versions:
            suffix = "" if v == 2 else "_fmi3"
            both = versions != (2,)
            if per_fmu:
                for name in NAMES:
                    CASES[f"{f.__name__}_{name}{suffix}"] = (
                        (lambda n=name, v=v: f(n, v)) if both else (lambda n=name: f(n)))
            else:
                CASES[f"{f.__name__}{suffix}"] = (lambda v=v: f(v)) if both else f
        return f

    return register(fn) if fn else register


_libs: dict = {}


def lib(name, v=2):
    """The library of FMU `name` in FMI version `v`, loaded once per process."""
    if (name, v) not in _libs:
        _libs[(name, v)] = BINDINGS[v].Library(name)
    return _libs[(name, v)]


def Instance(l, *args, **kwargs):  # noqa: N802  (stands for the class of the library's version)
    return BINDINGS[l.version].Instance(l, *args, **kwargs)


def state_got_and_freed(inst) -> int:
    """The status of getting a state of `inst` (the state it got, if any, freed)."""
    s, st = inst.get_state()
    if st:
        inst.free_state(st)
    return s


def bits(values):
    return struct.pack(f"<{len(values)}d", *values)


def expect_refused(status, log: Log, *needles, what=""):
    assert status == ERROR, f"{what}: expected Error (3), got {status}; log:\n{log}"
    errors = log.errors()
    assert errors, f"{what}: refused without a logged message"
    for n in needles:
        assert any(n in m for m in errors), f"{what}: no logged error mentions {n!r}; log:\n{log}"


def finite_outputs(inst: Instance):
    outs = [v.name for v in inst.md.of(causality="output", type_="Real")]
    s, v = inst.get_reals(outs)
    assert s == OK, f"get outputs = {s}: {inst.log}"
    bad = [n for n, x in zip(outs, v) if not math.isfinite(x)]
    assert not bad, f"non-finite outputs {bad}"
    return v


def raw_instantiate(l: Library, name=b"x", guid=None, resource=b"file:///tmp", callbacks="default",
                    fmu_type=CO_SIMULATION, log=None):
    log = log if log is not None else Log()
    keep = None
    if callbacks == "default":
        cb, keep = make_callbacks(log)
        ptr = C.byref(cb)
    elif callbacks == "null-logger":
        cb, keep = make_callbacks(None, logger=False)
        ptr = C.byref(cb)
    else:
        cb, ptr = None, None
    g = description(l.name).guid.encode() if guid is None else guid
    c = l.Instantiate(name, fmu_type, g, resource, ptr, 0, 0)
    return c, log, (cb, keep)


# ---------------------------------------------------------------------------------------------
# fmi2Instantiate


@case(per_fmu=True)
def instantiate_refusals(name):
    l = lib(name)
    guid = description(name).guid
    wrong = "{00000000-0000-0000-0000-000000000000}"
    for label, kwargs, needle in [
        ("wrong GUID", dict(guid=wrong.encode()), "GUID"),
        ("GUID of the other FMU", dict(guid=description(other_fmu(name)).guid.encode()), "GUID"),
        ("GUID without braces", dict(guid=guid.strip("{}").encode()), "GUID"),
        ("NULL GUID", dict(guid=C.c_char_p(None)), "GUID"),
        ("NULL instance name", dict(name=None), "instanceName"),
        ("empty instance name", dict(name=b""), "instanceName"),
        ("Model Exchange", dict(fmu_type=0), "Co-Simulation"),
        ("fmuType 7", dict(fmu_type=7), "Co-Simulation"),
    ]:
        c, log, _keep = raw_instantiate(l, **kwargs)
        assert not c, f"{label}: instance created"
        assert log.errors() and any(needle in m for m in log.errors()), f"{label}: no message: {log}"
    # NULL callbacks pointer: nothing to log to; must just refuse.
    c, log, _keep = raw_instantiate(l, callbacks=None)
    assert not c, "NULL callbacks: instance created"
    # NULL logger: wrong GUID refused silently, a good instance works and errors do not crash.
    c, log, keep = raw_instantiate(l, callbacks="null-logger", guid=wrong.encode())
    assert not c
    c, log, keep = raw_instantiate(l, callbacks="null-logger")
    assert c, "NULL logger: instantiation refused"
    assert l.DoStep(c, 0.0, 0.2, 1) == ERROR  # not initialized: refused, nothing to log to
    assert l.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK  # a refused call changes no state
    assert l.DoStep(c, 0.0, -0.2, 1) == ERROR  # now in Error, silently
    assert l.Reset(c) == OK
    assert l.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
    assert l.EnterInitializationMode(c) == OK and l.ExitInitializationMode(c) == OK
    assert l.DoStep(c, 0.0, 0.2, 1) == OK
    l.FreeInstance(c)


@case(per_fmu=True)
def instantiate_resource_locations(name):
    l = lib(name)
    d = Path("/tmp/a b")
    d.mkdir(exist_ok=True)
    for res in [b"file:///tmp/a%20b/resources", b"file:///tmp/a b/resources", b"file:/tmp/x",
                b"http://example.invalid/%zz%", b"", None, b"%s%n%s%n", b"\xff\xfe"]:
        c, log, keep = raw_instantiate(l, resource=res)
        assert c, f"resourceLocation {res!r} refused: {log}"
        inst_ok = [l.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), l.EnterInitializationMode(c),
                   l.ExitInitializationMode(c), l.DoStep(c, 0.0, 0.2, 1)]
        assert inst_ok == [OK] * 4, (res, inst_ok, str(log))
        l.FreeInstance(c)


@case(per_fmu=True)
def instance_names_with_format_characters(name):
    """The logger must get '%s' and the text, whatever the instance name or message holds."""
    l = lib(name)
    for nm in [b"%s%s%s%n%n", b"\xff\xfe\xfd", b"a" * 100000, "ünï€ode".encode()]:
        c, log, keep = raw_instantiate(l, name=nm)
        assert c
        cats = (C.c_char_p * 1)(b"%n%s%s%s%n")
        s = l.SetDebugLogging(c, 1, 1, cats)
        expect_refused(s, log, "%n%s%s%s%n", what="unknown category with % in it")
        assert log.records[-1][0] == nm.decode(errors="replace"), "instance name not passed back"
        l.FreeInstance(c)


@case(per_fmu=True)
def null_component(name):
    l = lib(name)
    z = C.c_size_t()
    v = C.c_double()
    st = C.c_void_p()
    calls = {
        "SetDebugLogging": lambda: l.SetDebugLogging(None, 1, 0, None),
        "SetupExperiment": lambda: l.SetupExperiment(None, 0, 0.0, 0.0, 0, 0.0),
        "EnterInitializationMode": lambda: l.EnterInitializationMode(None),
        "ExitInitializationMode": lambda: l.ExitInitializationMode(None),
        "Terminate": lambda: l.Terminate(None),
        "Reset": lambda: l.Reset(None),
        "GetReal": lambda: l.GetReal(None, vr_array([0]), 1, C.byref(v)),
        "SetReal": lambda: l.SetReal(None, vr_array([0]), 1, real_array([1.0])),
        "GetString": lambda: l.GetString(None, None, 0, None),
        "GetFMUstate": lambda: l.GetFMUstate(None, C.byref(st)),
        "SetFMUstate": lambda: l.SetFMUstate(None, None),
        "FreeFMUstate": lambda: l.FreeFMUstate(None, C.byref(st)),
        "SerializedFMUstateSize": lambda: l.SerializedFMUstateSize(None, None, C.byref(z)),
        "DoStep": lambda: l.DoStep(None, 0.0, 0.2, 1),
        "CancelStep": lambda: l.CancelStep(None),
        "GetStatus": lambda: l.GetStatus(None, 0, C.byref(C.c_int())),
        "GetRealStatus": lambda: l.GetRealStatus(None, 2, C.byref(v)),
        "GetDirectionalDerivative": lambda: l.GetDirectionalDerivative(None, None, 0, None, 0, None, None),
    }
    for fn, call in calls.items():
        s = call()
        assert s == ERROR, f"fmi2{fn}(NULL) = {s}"
    l.FreeInstance(None)  # must be a no-op
    assert l.GetVersion() == b"2.0" and l.GetTypesPlatform() == b"default"


# ---------------------------------------------------------------------------------------------
# The call-sequence state machine (FMI 2.0 section 4.2.4), written here from the standard's
# table, independently of src/fmi2/state.rs.

STATES = ["Instantiated", "InitializationMode", "StepComplete", "Terminated", "Error"]
A = set(STATES)
ALLOWED = {
    "SetDebugLogging": A,
    "SetupExperiment": {"Instantiated"},
    "EnterInitializationMode": {"Instantiated"},
    "ExitInitializationMode": {"InitializationMode"},
    "Terminate": {"StepComplete"},
    "Reset": A,
    "GetReal": A - {"Instantiated"},
    "GetInteger": A - {"Instantiated"},
    "GetBoolean": A - {"Instantiated"},
    "SetReal": {"Instantiated", "InitializationMode", "StepComplete"},
    "SetInteger": {"Instantiated", "InitializationMode", "StepComplete"},
    "SetBoolean": {"Instantiated", "InitializationMode", "StepComplete"},
    "GetFMUstate": A,
    "SetFMUstate": A,
    "FreeFMUstate": A,
    "SerializedFMUstateSize": A,
    "SerializeFMUstate": A,
    "DeSerializeFMUstate": A,
    "GetDirectionalDerivative": A - {"Instantiated"},
    "SetRealInputDerivatives": {"Instantiated", "InitializationMode", "StepComplete"},
    "GetRealOutputDerivatives": {"StepComplete", "Terminated", "Error"},
    "DoStep": {"StepComplete"},
    "CancelStep": set(),  # only in StepInProgress, which never occurs
    "GetStatus": {"StepComplete", "Terminated"},
    "GetRealStatus": {"StepComplete", "Terminated"},
    "GetIntegerStatus": {"StepComplete", "Terminated"},
    "GetBooleanStatus": {"StepComplete", "Terminated"},
    "GetStringStatus": {"StepComplete", "Terminated"},
}






def bring_to(inst: Instance, state: str):
    l, c = inst.lib, inst.c
    if state == "Instantiated":
        return
    assert l.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
    assert l.EnterInitializationMode(c) == OK
    if state == "InitializationMode":
        return
    assert l.ExitInitializationMode(c) == OK
    assert l.DoStep(c, 0.0, 0.2, 1) == OK
    inst.time = 0.2
    if state == "StepComplete":
        return
    if state == "Terminated":
        assert l.Terminate(c) == OK
        return
    if state == "Error":
        assert l.DoStep(c, 0.2, -1.0, 1) == ERROR
        return
    raise ValueError(state)


def still_in(inst: Instance, state: str) -> bool:
    """Probes the state with a call allowed there (and forbidden in Error, where possible)."""
    l, c = inst.lib, inst.c
    v = C.c_double()
    if state == "Instantiated":
        return l.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
    if state == "InitializationMode":
        return l.SetReal(c, vr_array([0]), 1, real_array([inst.md.variables[0].start and float(inst.md.variables[0].start) or 0.0])) == OK
    if state == "StepComplete":
        return l.GetRealStatus(c, 2, C.byref(v)) == OK and v.value == inst.time
    if state == "Terminated":
        return l.GetRealStatus(c, 2, C.byref(v)) == OK and l.Terminate(c) == ERROR
    if state == "Error":
        return l.DoStep(c, inst.time, 0.2, 1) == ERROR and l.Reset(c) == OK
    raise ValueError(state)


def call_any(inst: Instance, fn: str, state_ptr=None):
    """Calls `fn` with valid arguments (so that only the state can make it fail)."""
    l, c, md = inst.lib, inst.c, inst.md
    real_in = next((v for v in md.variables if v.causality == "input"), None)
    out = next(v for v in md.variables if v.causality == "output" and v.type == "Real")
    ivar = next((v for v in md.variables if v.type == "Integer"), None)
    bvar = next(v for v in md.variables if v.type == "Boolean")
    i = C.c_int()
    d = C.c_double()
    z = C.c_size_t()
    p = C.c_void_p()
    s = C.c_char_p()
    if fn == "SetDebugLogging":
        return l.SetDebugLogging(c, 0, 0, None)
    if fn == "SetupExperiment":
        return l.SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
    if fn in ("EnterInitializationMode", "ExitInitializationMode", "Terminate", "Reset", "CancelStep"):
        return getattr(l, fn)(c)
    if fn == "GetReal":
        return l.GetReal(c, vr_array([out.valueReference]), 1, C.byref(d))
    if fn == "GetInteger":
        if ivar is None:
            return l.GetInteger(c, None, 0, None) if "Instantiated" not in ALLOWED[fn] else ERROR
        return l.GetInteger(c, vr_array([ivar.valueReference]), 1, C.byref(i))
    if fn == "GetBoolean":
        return l.GetBoolean(c, vr_array([bvar.valueReference]), 1, C.byref(i))
    if fn == "SetReal":
        if real_in is None:  # no input (TrajectoryGenerator): an empty set, refused only by state
            return l.SetReal(c, None, 0, None)
        return l.SetReal(c, vr_array([real_in.valueReference]), 1, real_array([float(real_in.start)]))
    if fn == "SetInteger":
        return l.SetInteger(c, None, 0, None)
    if fn == "SetBoolean":
        return l.SetBoolean(c, None, 0, None)
    if fn == "GetFMUstate":
        return state_got_and_freed(inst)
    if fn == "SetFMUstate":
        return l.SetFMUstate(c, state_ptr)
    if fn == "FreeFMUstate":
        p = C.c_void_p(None)
        return l.FreeFMUstate(c, C.byref(p))
    if fn == "SerializedFMUstateSize":
        return l.SerializedFMUstateSize(c, state_ptr, C.byref(z))
    if fn == "SerializeFMUstate":
        buf = C.create_string_buffer(1 << 16)
        return l.SerializeFMUstate(c, state_ptr, buf, 1 << 16)
    if fn == "DeSerializeFMUstate":
        return l.DeSerializeFMUstate(c, None, 0, C.byref(p))  # refused by content, not state
    if fn == "GetDirectionalDerivative":
        return l.GetDirectionalDerivative(c, None, 0, None, 0, None, None)
    if fn == "SetRealInputDerivatives":
        return l.SetRealInputDerivatives(c, None, 0, None, None)
    if fn == "GetRealOutputDerivatives":
        return l.GetRealOutputDerivatives(c, None, 0, None, None)
    if fn == "DoStep":
        return l.DoStep(c, inst.time, 0.2, 1)
    if fn == "GetStatus":
        return l.GetStatus(c, 0, C.byref(i))
    if fn == "GetRealStatus":
        return l.GetRealStatus(c, 2, C.byref(d))
    if fn == "GetIntegerStatus":
        return l.GetIntegerStatus(c, 0, C.byref(i))
    if fn == "GetBooleanStatus":
        return l.GetBooleanStatus(c, 3, C.byref(i))
    if fn == "GetStringStatus":
        return l.GetStringStatus(c, 1, C.byref(s))
    raise ValueError(fn)


def every_call_in_every_state(l, states, calls, bring_to, call_any, snapshot_state, check):
    """Each function of `calls` (name -> the states it is allowed in) called in each of `states`
    on a fresh instance brought there with `bring_to`; `call_any(inst, fn, snap)` makes the call
    (`snap`: a state taken from a second, stepped instance, for the state functions) and
    `check(inst, state, fn, allowed, status)` judges it, returning 1 for a refusal it checked.
    Returns how many refusals were checked."""
    donor = Instance(l, "donor")
    bring_to(donor, snapshot_state)
    _, snap = donor.get_state()
    checked = 0
    for state in states:
        for fn, allowed in calls.items():
            inst = Instance(l, f"{state}-{fn}")
            bring_to(inst, state)
            inst.log.clear()
            s = call_any(inst, fn, snap)
            assert 0 <= s <= 4, f"fmi{l.version}{fn} in {state}: status {s}"
            checked += check(inst, state, fn, allowed, s)
            inst.free()
    donor.free_state(snap)
    donor.free()
    return checked


@case(per_fmu=True)
def state_machine(name):
    def check(inst, state, fn, allowed, s):
        if state in allowed:
            return 0
        expect_refused(s, inst.log, f"fmi2{fn}", what=f"fmi2{fn} in {state}")
        assert any("illegal call sequence" in m or "not supported" in m for m in inst.log.errors()), inst.log
        if fn not in ("Reset", "SetFMUstate"):
            assert still_in(inst, state), f"refused fmi2{fn} changed the state {state}: {inst.log}"
        return 1

    checked = every_call_in_every_state(lib(name), STATES, ALLOWED, bring_to, call_any, "StepComplete", check)
    assert checked > 50, checked


@case(per_fmu=True, versions=(2, 3))
def error_state_keeps_values_and_recovers(name, v):
    """After an Error: values readable and unchanged, stepping refused; Reset gives a fresh
    instance that reproduces a never-failed one bit for bit. (FMI 3.0: an Error leads to
    Terminated, where the getters stay allowed.)"""
    l = lib(name, v)
    ref = Instance(l, "ref")
    ref.init()
    for _ in range(5):
        assert ref.step(0.2) == OK
    ref_vals = ref.all_reals()[1]

    inst = Instance(l, "victim")
    inst.init()
    assert inst.step(0.2) == OK
    before = inst.all_reals()[1]
    expect_refused(inst.do_step(0.2, float("nan")), inst.log, "communicationStepSize")
    s, after = inst.all_reals()
    assert s == OK and bits(after) == bits(before), "values changed by a refused step"
    finite_outputs(inst)
    expect_refused(inst.do_step(0.2, 0.2), inst.log, "illegal call sequence")
    assert inst.reset() == OK
    inst.init()
    for _ in range(5):
        assert inst.step(0.2) == OK
    assert bits(inst.all_reals()[1]) == bits(ref_vals), "reset instance differs from a fresh one"


# ---------------------------------------------------------------------------------------------
# fmi2DoStep arguments


@case(per_fmu=True, versions=(2, 3))
def do_step_arguments(name, v):
    l = lib(name, v)
    inf, nan = float("inf"), float("nan")
    for label, current, h, needle in [
        ("negative step", 0.2, -0.2, "communicationStepSize"),
        ("zero step", 0.2, 0.0, "communicationStepSize"),
        ("NaN step", 0.2, nan, "communicationStepSize"),
        ("+Inf step", 0.2, inf, "communicationStepSize"),
        ("-Inf step", 0.2, -inf, "communicationStepSize"),
        ("subnormal step", 0.2, 5e-324, None),
        ("skip ahead", 0.4, 0.2, "does not match"),
        ("go back", 0.0, 0.2, "does not match"),
        ("NaN time", nan, 0.2, "does not match"),
        ("1e300 step", 0.2, 1e300, None),
        ("1e9 step", 0.2, 1e9, None),
    ]:
        inst = Instance(l, label)
        inst.init()
        assert inst.step(0.2) == OK
        before = inst.all_reals()[1]
        inst.log.clear()
        s = inst.do_step(current, h)
        if v == 3:
            # Never early, never an event or a request to stop; lastSuccessfulTime is where the
            # instance is: the end of the step, or (step refused and rolled back) its start.
            assert inst.last_step.flags() == (False, False, False), (label, inst.last_step.flags())
            want = 0.2 + h if s == OK else 0.2
            assert inst.last_step.last.value == want, (label, inst.last_step.last.value, want)
        if label == "subnormal step" or (name == "TrajectoryGenerator" and label.startswith("1e")):
            # Accepted (it is > 0) and must be harmless: one tiny substep. TrajectoryGenerator
            # evaluates a closed form, with no internal steps to count: any finite step is one.
            assert s == OK, inst.log
            finite_outputs(inst)
        else:
            expect_refused(s, inst.log, *( [needle] if needle else []), what=label)
            assert bits(inst.all_reals()[1]) == bits(before), f"{label}: values changed"
            finite_outputs(inst)
        inst.free()
    # A stop time is a promise: stepping beyond it is refused.
    inst = Instance(l, "stop")
    inst.init(stop=1.0)
    for _ in range(5):
        assert inst.step(0.2) == OK
    expect_refused(inst.step(0.2), inst.log, "stopTime")
    inst.free()


@case(per_fmu=True, versions=(2, 3))
def do_step_huge(name, v):
    """1000 s in one call: integrated with the same internal step (not one giant step), quickly."""
    import time

    l = lib(name, v)
    inst = Instance(l, "huge")
    if name.startswith("UavPlant"):
        inst.init(paper_plant_params())
    else:
        inst.init()
    t0 = time.perf_counter()
    s = inst.step(1000.0)
    dt = time.perf_counter() - t0
    assert s == OK, inst.log
    assert dt < 10, f"1000 s step took {dt:.1f} s"
    finite_outputs(inst)
    assert inst.step(0.2) == OK


# ---------------------------------------------------------------------------------------------
# Bad values

BAD = [float("nan"), float("inf"), float("-inf"), 1e300, -1e300]
# Strings no String parameter accepts (the layer refuses them): over the 4096-byte limit, not
# UTF-8. Values a model refuses (an unknown trajectory.kind) are in string_parameters.
BAD_STRINGS = [b"x" * 5000, b"\xff\xfe"]


@case(per_fmu=True, versions=(2, 3))
def bad_input_values(name, v):
    l = lib(name, v)
    md = BINDINGS[v].description(name)
    inputs = md.of(causality="input")
    ref = Instance(l, "ref")
    ref.init()
    assert ref.step(0.2) == OK
    for var in inputs:
        for x in BAD:
            for state in ("InitializationMode", "StepComplete"):
                inst = Instance(l, "bad")
                if state == "StepComplete":
                    inst.init()
                    assert inst.step(0.2) == OK
                else:
                    assert inst.setup() == OK and inst.enter() == OK
                before = inst.all_reals()[1]
                inst.log.clear()
                # Set together with a valid value: all or nothing.
                other = next(v for v in inputs if v.name != var.name)
                s = inst.set_reals({other.name: float(other.start) + 1.0, var.name: x})
                expect_refused(s, inst.log, var.name, what=f"{var.name} = {x} in {state}")
                assert bits(inst.all_reals()[1]) == bits(before), f"{var.name} = {x}: values changed"
                finite_outputs(inst)
                inst.free()


def try_parameter(l: Library, var, x):
    """Returns (refused_at, log): 'set', 'exit' or None (accepted)."""
    inst = Instance(l, "param")
    assert inst.setup() == OK
    s = inst.set_value(var, x)
    if s != OK:
        expect_refused(s, inst.log, var.name, what=f"set {var.name} = {x}")
        inst.free()
        return "set", inst.log
    assert inst.enter() == OK
    s = inst.exit()
    if s != OK:
        expect_refused(s, inst.log, var.name, what=f"{var.name} = {x} at exit")
        finite_outputs(inst)
        inst.free()
        return "exit", inst.log
    # Accepted: stepping must still be well defined.
    s = inst.step(0.2)
    assert s in (OK, ERROR), s
    finite_outputs(inst)
    inst.free()
    return None, inst.log


@case(per_fmu=True, versions=(2, 3))
def bad_parameter_values(name, v):
    l = lib(name, v)
    md = BINDINGS[v].description(name)
    accepted = []
    for var in md.of(causality="parameter"):
        values = (BAD if var.kind == "Real" else BAD_STRINGS if var.kind == "String"
                  else [-1, -2147483648, 2147483647])
        for x in values:
            if var.kind == "Boolean":
                continue  # any integer is a valid C boolean
            where, _ = try_parameter(l, var, x)
            if where is None and not (var.kind == "Integer" and x == 2147483647):
                accepted.append(f"{var.name} = {x}")
    assert not accepted, "absurd parameter values accepted:\n  " + "\n  ".join(accepted)


@case(per_fmu=True)
def type_and_reference_errors(name):
    l = lib(name)
    md = description(name)
    inst = Instance(l, "refs")
    inst.init()
    c = inst.c
    n = len(md.variables)
    real = next(v for v in md.variables if v.type == "Real" and v.causality in ("input", "parameter"))
    boolean = next(v for v in md.variables if v.type == "Boolean")
    d = (C.c_double * 4)()
    i = (C.c_int * 4)()
    sp = (C.c_char_p * 4)()
    for vr in [n, n + 1, 10**6, 2**31, 2**32 - 1]:
        for fn, arr in [("GetReal", d), ("GetInteger", i), ("GetBoolean", i), ("SetReal", d),
                        ("SetInteger", i), ("SetBoolean", i), ("GetString", sp), ("SetString", sp)]:
            fresh = Instance(l, "r")
            fresh.init()
            s = getattr(l, fn)(fresh.c, vr_array([vr]), 1, arr)
            expect_refused(s, fresh.log, "unknown valueReference", what=f"fmi2{fn}(vr={vr})")
            fresh.free()
    # nvr = 0 with NULL arrays: OK for every getter and setter.
    for fn in ["GetReal", "GetInteger", "GetBoolean", "GetString", "SetReal", "SetInteger",
               "SetBoolean", "SetString"]:
        assert getattr(l, fn)(c, None, 0, None) == OK, f"fmi2{fn}(nvr=0, NULL) refused: {inst.log}"
    # NULL arrays with nvr > 0: refused.
    for fn in ["GetReal", "GetInteger", "GetBoolean", "GetString", "SetReal", "SetInteger",
               "SetBoolean", "SetString"]:
        for vr_arg, val_arg in [(None, d if "Real" in fn else (sp if "String" in fn else i)),
                                (vr_array([real.valueReference] * 3), None), (None, None)]:
            fresh = Instance(l, "null")
            fresh.init()
            s = getattr(l, fn)(fresh.c, vr_arg, 3, val_arg)
            expect_refused(s, fresh.log, what=f"fmi2{fn}(vr={vr_arg is not None}, value={val_arg is not None}, nvr=3)")
            fresh.free()
    # Wrong type: a Real read as String, Integer or Boolean, and written as one; a Boolean as Real.
    for fn, vr, arr, needle in [
        ("GetString", real.valueReference, sp, "not a String"),
        ("SetString", real.valueReference, sp, "not a String"),
        ("GetInteger", real.valueReference, i, "type Real"),
        ("GetBoolean", real.valueReference, i, "type Real"),
        ("SetInteger", real.valueReference, i, "type Real"),
        ("GetReal", boolean.valueReference, d, "type Boolean"),
        ("SetReal", boolean.valueReference, d, "type Boolean"),
    ]:
        fresh = Instance(l, "type")
        fresh.init()
        s = getattr(l, fn)(fresh.c, vr_array([vr]), 1, arr)
        expect_refused(s, fresh.log, needle, what=f"fmi2{fn} on {md.variables[vr].name}")
        fresh.free()
    # Outputs cannot be set; fixed parameters cannot be set after initialization.
    out = next(v for v in md.variables if v.causality == "output" and v.type == "Real")
    par = next(v for v in md.variables if v.causality == "parameter" and v.type == "Real")
    for var in (out, par):
        fresh = Instance(l, "cannot")
        fresh.init()
        s = fresh.set_reals({var.name: 1.0})
        expect_refused(s, fresh.log, var.name, "cannot be set", what=f"set {var.name}")
        fresh.free()
    # Other NULL out-pointers and bad arguments.
    for label, call in [
        ("GetFMUstate(NULL)", lambda f: l.GetFMUstate(f.c, None)),
        ("SetFMUstate(NULL)", lambda f: l.SetFMUstate(f.c, None)),
        ("SerializedFMUstateSize(NULL state)", lambda f: l.SerializedFMUstateSize(f.c, None, C.byref(C.c_size_t()))),
        ("DeSerializeFMUstate(NULL bytes, 100)", lambda f: l.DeSerializeFMUstate(f.c, None, 100, C.byref(C.c_void_p()))),
        ("DeSerializeFMUstate(state NULL)", lambda f: l.DeSerializeFMUstate(f.c, None, 0, None)),
        ("GetRealStatus(NULL)", lambda f: l.GetRealStatus(f.c, 2, None)),
        ("GetStatus(NULL)", lambda f: l.GetStatus(f.c, 0, None)),
        ("SetDebugLogging(NULL, 2)", lambda f: l.SetDebugLogging(f.c, 1, 2, None)),
        ("SetDebugLogging([NULL])", lambda f: l.SetDebugLogging(f.c, 1, 1, (C.c_char_p * 1)(None))),
        ("SetupExperiment(NaN)", None),
        ("GetDirectionalDerivative", lambda f: l.GetDirectionalDerivative(f.c, None, 0, None, 0, None, None)),
        ("SetRealInputDerivatives", lambda f: l.SetRealInputDerivatives(f.c, None, 0, None, None)),
        ("GetRealOutputDerivatives", lambda f: l.GetRealOutputDerivatives(f.c, None, 0, None, None)),
    ]:
        fresh = Instance(l, "args")
        if call is None:
            for start, stop_def, stop in [(float("nan"), 0, 0.0), (float("inf"), 0, 0.0), (1.0, 1, 0.5),
                                          (0.0, 1, float("nan"))]:
                f2 = Instance(l, "setup")
                s = l.SetupExperiment(f2.c, 0, 0.0, start, stop_def, stop)
                expect_refused(s, f2.log, what=f"SetupExperiment({start}, {stop_def}, {stop})")
                f2.free()
            fresh.free()
            continue
        fresh.init()
        assert fresh.step(0.2) == OK
        s = call(fresh)
        expect_refused(s, fresh.log, what=label)
        fresh.free()
    # Status queries with kinds that have no answer: fmi2Discard, not a crash.
    fresh = Instance(l, "status")
    fresh.init()
    assert fresh.step(0.2) == OK
    v = C.c_double()
    assert l.GetRealStatus(fresh.c, 2, C.byref(v)) == OK and v.value == 0.2
    for kind in (0, 1, 3, -1, 99):
        assert l.GetRealStatus(fresh.c, kind, C.byref(v)) == 2
    inst.free()
    fresh.free()


# ---------------------------------------------------------------------------------------------
# Many instances, threads


def run_pair(plant: Instance, ctrl: Instance, steps: int, h=0.2):
    trace = []
    for _ in range(steps):
        sp, sc = exchange_step(plant, ctrl, h)
        assert sp == OK and sc == OK, f"plant {sp}: {plant.log}\ncontroller {sc}: {ctrl.log}"
        trace.append(bits(plant.all_reals()[1]) + bits(ctrl.all_reals()[1]))
    return trace


def pair_params(k):
    return ({"environment.windEast": 3.0 + 0.01 * k, "initial.north": -60.0 + k},
            {"k1": 0.2 + 0.001 * k})


def new_pair(k, lp, lc, tag=""):
    p = Instance(lp, f"plant{tag}{k}")
    c = Instance(lc, f"ctrl{tag}{k}")
    pp, cp = pair_params(k)
    p.init(pp)
    c.init(cp)
    return p, c


@case(versions=(2, 3))
def many_instances_interleaved(v):
    lp, lc = lib("UavPlant", v), lib("TrackingController", v)
    n, steps = 60, 50
    alone = []
    for k in range(n):
        p, c = new_pair(k, lp, lc, "alone")
        alone.append(run_pair(p, c, steps))
        p.free()
        c.free()
    pairs = [new_pair(k, lp, lc) for k in range(n)]
    traces = [[] for _ in range(n)]
    for _ in range(steps):
        for k, (p, c) in enumerate(pairs):
            traces[k] += run_pair(p, c, 1)
    for k in range(n):
        assert traces[k] == alone[k], f"pair {k} interleaved differs from alone"
    assert alone[0] != alone[1], "pairs should differ (parameters differ)"
    for p, c in pairs:
        p.free()
        c.free()


def fly_alone_then_on_threads(pairs: dict, n_threads: int, steps: int):
    """Each pair of `pairs` (key -> (k, plant library, controller library, thread)) flown alone,
    then all of them at once, each thread driving its own pairs from a common start (ctypes
    releases the GIL in foreign calls). Returns the outputs of both flights, by key."""
    alone = {}
    for key, (k, lp, lc, _) in pairs.items():
        p, c = new_pair(k, lp, lc, "alone")
        alone[key] = run_pair(p, c, steps)
        p.free()
        c.free()
    results, errors = {}, []
    barrier = threading.Barrier(n_threads)

    def worker(t):
        try:
            mine = [key for key, spec in pairs.items() if spec[3] == t]
            barrier.wait()
            flying = {key: new_pair(*pairs[key][:3], f"t{t}-") for key in mine}
            tr = {key: [] for key in mine}
            for _ in range(steps):
                for key, (p, c) in flying.items():
                    tr[key] += run_pair(p, c, 1)
            for p, c in flying.values():
                p.free()
                c.free()
            results.update(tr)
        except BaseException as e:  # noqa: BLE001
            errors.append(repr(e))

    ts = [threading.Thread(target=worker, args=(t,)) for t in range(n_threads)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors, errors
    return alone, results


@case(versions=(2, 3))
def threads(v):
    """8 threads, each driving 3 pairs of its own."""
    lp, lc = lib("UavPlant", v), lib("TrackingController", v)
    per = 3
    alone, results = fly_alone_then_on_threads({k: (k, lp, lc, k // per) for k in range(8 * per)}, 8, 60)
    for k in alone:
        assert results[k] == alone[k], f"pair {k} differs when run on a thread"


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * (os.sysconf("SC_PAGE_SIZE") // 1024)


def fly_through_fmpy(v, name, instance_name):
    """One life of FMU `name` (FMI version v) through fmpy's FMU2Slave / FMU3Slave: load,
    instantiate, initialize, 5 steps, a state got, serialized and freed, terminate, free and
    dlclose."""
    if v == 2:
        from fmpy.fmi2 import FMU2Slave as Slave
    else:
        from fmpy.fmi3 import FMU3Slave as Slave
    fmu = Slave(guid=BINDINGS[v].description(name).guid, unzipDirectory=str(extracted(name, version=v)),
                modelIdentifier=name, instanceName=instance_name)
    fmu.instantiate()
    if v == 2:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    for j in range(5):
        fmu.doStep(currentCommunicationPoint=0.2 * j, communicationStepSize=0.2)
    state = "FMUstate" if v == 2 else "FMUState"
    st = getattr(fmu, f"get{state}")()
    getattr(fmu, f"serialize{state}")(st)
    getattr(fmu, f"free{state}")(st)
    fmu.terminate()
    fmu.freeInstance()  # fmi2FreeInstance / fmi3FreeInstance + dlclose


@case(versions=(2, 3))
def load_unload_cycles(v):
    """200 x (load, instantiate, step, state, free, dlclose) of every unit of FMI version v through
    fmpy: resident size must not grow linearly."""
    rss = []
    for k in range(200):
        for name in NAMES:
            fly_through_fmpy(v, name, f"{name}{k}")
        rss.append(rss_kib())
    early, mid, late = rss[40], rss[120], rss[199]
    print(f"RSS KiB at cycles 40/120/200: {early} {mid} {late}")
    growth1, growth2 = mid - early, late - mid
    assert late - early < 4096, f"RSS grew {late - early} KiB over 160 cycles: {rss[::20]}"
    assert growth2 <= max(1024, 2 * growth1 + 512), f"RSS growth not levelling off: {rss[::20]}"
    with open("/proc/self/maps") as f:
        still = [line for line in f if any(f"{n}.so" in line for n in NAMES)]
    print("libraries still mapped after the last unload:", len(still))


# ---------------------------------------------------------------------------------------------
# FMU state


@case(versions=(2, 3))
def state_roundtrip_closed_loop(v):
    lp, lc = lib("UavPlant", v), lib("TrackingController", v)
    p, c = new_pair(0, lp, lc)
    run_pair(p, c, 100)
    sp, stp = p.get_state()
    sc, stc = c.get_state()
    assert sp == sc == OK
    t = p.time
    first = run_pair(p, c, 50)
    assert p.set_state(stp) == OK and c.set_state(stc) == OK
    p.time = c.time = t
    second = run_pair(p, c, 50)
    assert first == second, "getFMUstate/step/setFMUstate/step is not reproducible"
    # Restoring a state also leaves the Error state.
    assert p.do_step(p.time, -1.0) == ERROR
    assert p.set_state(stp) == OK
    p.time = t
    # Overwriting an existing state (the standard lets the master pass it back).
    s, stp2 = p.get_state(stp)
    assert s == OK and stp2 == stp
    # Serialized in one instance, deserialized into another (fresh, not even initialized).
    for fresh_state in ("Instantiated", "StepComplete"):
        sp, blob_p = p.serialize(stp)
        sc, blob_c = c.serialize(stc)
        assert sp == sc == OK and blob_p and blob_c
        p2, c2 = Instance(lp, "p2"), Instance(lc, "c2")
        if fresh_state == "StepComplete":
            p2.init()
            c2.init()
        s1, st1 = p2.deserialize(blob_p)
        s2, st2 = c2.deserialize(blob_c)
        assert s1 == s2 == OK, (p2.log, c2.log)
        assert p2.set_state(st1) == OK and c2.set_state(st2) == OK
        assert p.set_state(stp) == OK and c.set_state(stc) == OK
        p.time = c.time = p2.time = c2.time = t
        a = run_pair(p, c, 30)
        b = run_pair(p2, c2, 30)
        assert a == b, f"deserialized copy ({fresh_state}) diverges"
        assert a == first[:30]
        # Serialization is deterministic.
        assert p2.serialize(st1)[1] == blob_p
        for inst, st in ((p2, st1), (c2, st2)):
            assert inst.free_state(st) == OK
            inst.free()
    for inst, st in ((p, stp), (c, stc)):
        assert inst.free_state(st) == OK
        inst.free()


class Guarded:
    """A blob placed so that its last byte is the last byte of a readable page, followed by an
    inaccessible page: any read past the end segfaults (and fails the case)."""

    libc = C.CDLL(None, use_errno=True)

    def __init__(self, blob: bytes):
        page = mmap.PAGESIZE
        n = (len(blob) + page - 1) // page + 1
        self.map = mmap.mmap(-1, n * page, prot=mmap.PROT_READ | mmap.PROT_WRITE)
        base = C.addressof(C.c_char.from_buffer(self.map))
        self.libc.mprotect.argtypes = [C.c_void_p, C.c_size_t, C.c_int]
        assert self.libc.mprotect(base + (n - 1) * page, page, 0) == 0
        start = (n - 1) * page - len(blob)
        self.map[start:start + len(blob)] = blob
        self.address = base + start
        self.size = len(blob)


def deserialize_guarded(inst: Instance, blob: bytes):
    g = Guarded(blob)
    return inst.deserialize_at(g.address, g.size)


def fnv(b: bytes) -> int:
    """The state checksum: the low 64 bits of FNV-1a 128 (src/fmi2/hash.rs)."""
    h = 0x6C62272E07BB014262B821756295C58D
    for x in b:
        h = ((h ^ x) * 0x0000000001000000000000000000013B) & ((1 << 128) - 1)
    return h & 0xFFFFFFFFFFFFFFFF


@case(per_fmu=True, versions=(2, 3))
def corrupted_state_blobs(name, v):
    l = lib(name, v)
    other = lib(other_fmu(name), v)
    src = Instance(l, "src")
    src.init()
    for _ in range(10):
        assert src.step(0.2) == OK
    _, st = src.get_state()
    s, blob = src.serialize(st)
    assert s == OK
    osrc = Instance(other, "osrc")
    osrc.init()
    _, ost = osrc.get_state()
    _, foreign = osrc.serialize(ost)
    n = len(blob)
    # The good blob, guarded, is accepted.
    dst = Instance(l, "dst")
    dst.init()
    s, good = deserialize_guarded(dst, blob)
    assert s == OK, dst.log
    cases = []
    for k in sorted({0, 1, 7, 8, 12, 49, 50, 57, 58, 65, 66, 67, n // 2, n - 9, n - 1}):
        cases.append((f"truncated to {k}", blob[:k], None))
    cases.append(("padded by one byte", blob + b"\0", "truncated or padded"))
    for off in sorted({0, 7, 8, 11, 12, 30, 49, 50, 55, 57, 58, 65, 66, 70, n // 3, n // 2, n - 8, n - 1}):
        b = bytearray(blob)
        b[off] ^= 0x5A
        cases.append((f"byte {off} flipped", bytes(b), None))
    cases.append(("blob of the other FMU", foreign, "written by FMU"))
    for label, b, needle in cases:
        dst.log.clear()
        s, ptr = deserialize_guarded(dst, b) if b else dst.deserialize(b)
        expect_refused(s, dst.log, *([needle] if needle else []), what=label)
        assert ptr is None, f"{label}: a state was returned"
        assert dst.reset() == OK
    # Payload corruption that passes the checksum (a hostile, not an accidental, blob): decoding
    # and the sanity check must refuse it or produce a state that can be used safely.
    accepted = 0
    for off in range(66, n, max(1, (n - 66) // 120)):
        for mask in (0x01, 0x80, 0xFF):
            b = bytearray(blob)
            b[off] ^= mask
            b[58:66] = struct.pack("<Q", fnv(bytes(b[66:])))
            inst = Instance(l, "crafted")
            s, ptr = deserialize_guarded(inst, bytes(b))
            assert s in (OK, ERROR), s
            if s == OK:
                accepted += 1
                assert inst.set_state(ptr) == OK
                st2, t = inst.current_time()
                assert 0 <= st2 <= 4
                vals = inst.all_reals()
                assert 0 <= vals[0] <= 4
                # Whatever the blob said, a step either works with finite outputs or is refused.
                if st2 == OK:
                    s3 = inst.do_step(t, 0.2)
                    assert 0 <= s3 <= 4
                    if s3 == OK:
                        finite_outputs(inst)
                inst.free_state(ptr)
            inst.free()
    print(f"checksum-valid corrupted payloads accepted: {accepted}")
    # A state pointer of the other FMU (in memory, not serialized) must be refused, not read.
    dst.log.clear()
    s = dst.set_state(ost)
    expect_refused(s, dst.log, "not created by this FMU", what="SetFMUstate with the other FMU's state")
    for fn, call in [("SerializedFMUstateSize", lambda: dst.state_size(ost)[0]),
                     ("FreeFMUstate", lambda: dst.free_state(ost))]:
        assert dst.reset() == OK
        dst.log.clear()
        expect_refused(call(), dst.log, "not created by this FMU", what=f"{fn} with the other FMU's state")
    # Buffer too small for the serialization: refused, nothing written past `size`.
    assert dst.reset() == OK
    buf = C.create_string_buffer(b"\xAA" * (n + 16))
    expect_refused(dst.serialize_into(st, buf, n - 1), dst.log, "too small")
    assert buf.raw[: n + 16] == b"\xAA" * (n + 16) or buf.raw[n - 1:n + 16] == b"\xAA" * 17
    src.free_state(st)
    osrc.free_state(ost)
    if good:
        dst.free_state(good)
    for i in (src, osrc, dst):
        i.free()


@case(per_fmu=True, versions=(2, 3))
def free_state_twice(name, v):
    l = lib(name, v)
    free = l.FreeFMUstate if v == 2 else l.FreeFMUState
    inst = Instance(l, "twice")
    inst.init()
    _, st = inst.get_state()
    p = C.c_void_p(st)
    assert free(inst.c, C.byref(p)) == OK and p.value is None
    assert free(inst.c, C.byref(p)) == OK  # *state is NULL now: nothing to do
    # A stale copy of the freed handle: refused, not freed again.
    expect_refused(inst.free_state(st), inst.log, what="FreeFMUstate of a freed state")
    inst.free()


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0
    if argv[0] == "--list":
        print("\n".join(CASES))
        return 0
    for name in argv:
        CASES[name]()
        print(f"PASS {name}")
    return 0


@case
def string_parameters():
    """fmi2SetString/fmi2GetString on TrackingController's String parameter: NULL array, NULL
    element, unknown and wrong-typed references, wrong state, over-long and non-UTF-8 strings,
    each refused with a message naming the problem; a refused set changes nothing."""
    name = "TrackingController"
    l = lib(name)
    md = description(name)
    kind = next(v for v in md.variables if v.type == "String")
    real = next(v for v in md.variables if v.type == "Real" and v.causality == "parameter")
    n = len(md.variables)

    def fresh(initialized=False):
        inst = Instance(l, "strings")
        assert inst.setup() == OK
        if initialized:
            assert inst.enter() == OK and inst.exit() == OK, inst.log
        return inst

    def get(inst, vr):
        out = (C.c_char_p * 1)()
        return inst.lib.GetString(inst.c, vr_array([vr]), 1, out), out[0]

    def set_(inst, vrs, values):
        return inst.lib.SetString(inst.c, vr_array(vrs), len(vrs), (C.c_char_p * len(vrs))(*values))

    inst = fresh()
    assert inst.enter() == OK
    assert get(inst, kind.valueReference) == (OK, kind.start.encode()), inst.log
    for label, vrs, values, needles in [
        ("NULL element", [kind.valueReference], [None], [kind.name, "NULL"]),
        ("NULL after a good one", [kind.valueReference, kind.valueReference], [b"line", None],
         [kind.name, "NULL"]),
        ("over-long", [kind.valueReference], [b"y" * 4097], [kind.name, "limit of 4096 bytes"]),
        ("not UTF-8", [kind.valueReference], [b"\xff"], [kind.name, "UTF-8"]),
        ("unknown vr", [n + 3], [b"x"], ["unknown valueReference"]),
        ("a Real", [real.valueReference], [b"1.0"], [real.name, "not a String"]),
    ]:
        f = fresh()
        s = set_(f, vrs, values)
        expect_refused(s, f.log, *needles, what=f"fmi2SetString {label}")
        assert f.lib.Reset(f.c) == OK
        assert f.enter() == OK
        assert get(f, kind.valueReference) == (OK, kind.start.encode()), f"{label}: value changed"
        f.free()
    # NULL arrays with nvr > 0.
    for label, args in [("vr NULL", (None, 1, (C.c_char_p * 1)(b"x"))),
                        ("value NULL", (vr_array([kind.valueReference]), 1, None))]:
        f = fresh()
        expect_refused(f.lib.SetString(f.c, *args), f.log, "NULL", what=f"fmi2SetString {label}")
        f.free()
        f = fresh(initialized=True)
        expect_refused(f.lib.GetString(f.c, *args[:2], None if "value" in label else (C.c_char_p * 1)()),
                       f.log, "NULL", what=f"fmi2GetString {label}")
        f.free()
    # Wrong state: a fixed String parameter after initialization; GetString before it.
    f = fresh(initialized=True)
    expect_refused(set_(f, [kind.valueReference], [b"inclinedOrbit"]), f.log, kind.name,
                   "cannot be set", what="fmi2SetString after initialization")
    assert get(f, kind.valueReference)[0] == OK, "readable in the error state"
    f.free()
    f = fresh()
    expect_refused(get(f, kind.valueReference)[0], f.log, "illegal call sequence",
                   what="fmi2GetString before initialization mode")
    f.free()
    # A value the model refuses: accepted by fmi2SetString, refused at exit naming the kinds.
    f = fresh()
    assert set_(f, [kind.valueReference], [b"spiral"]) == OK
    assert f.enter() == OK
    expect_refused(f.exit(), f.log, kind.name, "spiral", "inclinedOrbit",
                   what="unknown trajectory.kind at fmi2ExitInitializationMode")
    f.free()


# ---------------------------------------------------------------------------------------------
# Files that parameters name (trajectory.file): untrusted paths

#: src/param_file.rs MAX_PARAMETER_FILE_BYTES.
PARAMETER_FILE_LIMIT = 1 << 20
FILE_CASE_SECONDS = 2.0
FILE_CASE_RSS = 200 << 20


def _rss_bytes():
    """(current, peak) resident set size of this process, bytes (Linux /proc and getrusage)."""
    import resource

    with open("/proc/self/statm") as f:
        current = int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    return current, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def _resource_location(v, folder: Path) -> bytes:
    # As each version's master passes it: FMI 2.0 a file URI, FMI 3.0 a path ending in a separator.
    return folder.as_uri().encode() if v == 2 else (str(folder) + os.sep).encode()


@case(versions=(2, 3))
def file_parameters(v):
    """trajectory.file naming what is not a small regular file: /dev/zero, /dev/urandom, /dev/null,
    a FIFO nobody writes, a socket, a directory, a file over the 1 MiB limit, each absolute and
    (through symlinks and names) relative to fmuResourceLocation. Each is refused at
    ExitInitializationMode with Error and a message naming trajectory.file and what the path is,
    within 2 s, the process staying under 200 MB; reading outputs in Initialization Mode (which
    builds a provisional model from the file) neither hangs nor fails. A good file relative to the
    same resource location is accepted, so the refusals are for the path alone."""
    import socket
    import tempfile
    import time

    name = "TrackingController"
    l = lib(name, v)
    d = Path(tempfile.mkdtemp(prefix="param-files-"))
    res = d / "resources"
    res.mkdir()
    os.mkfifo(d / "fifo.csv")
    sock = socket.socket(socket.AF_UNIX)
    sock.bind(str(d / "sock.csv"))
    (d / "dir.csv").mkdir()
    with open(d / "big.csv", "wb") as f:  # sparse: only its size matters
        f.truncate(PARAMETER_FILE_LIMIT + 1)
    for link, target in [("zero.csv", "/dev/zero"), ("urandom.csv", "/dev/urandom"),
                         ("fifo.csv", d / "fifo.csv"), ("sock.csv", d / "sock.csv"),
                         ("dir.csv", d / "dir.csv"), ("big.csv", d / "big.csv")]:
        os.symlink(target, res / link)
    (res / "good.csv").write_text("time,north,east,altitude\n0,0,0,100\n10,150,0,100\n")
    device, fifo, sockk, folder = ("is a character device", "is a FIFO (named pipe)", "is a socket",
                                   "is a directory")
    big = f"{PARAMETER_FILE_LIMIT + 1} bytes is larger than the {PARAMETER_FILE_LIMIT}-byte (1 MiB) limit"
    cases = [(str(p), p, needle) for p, needle in [
        ("/dev/zero", device), ("/dev/urandom", device), ("/dev/null", device),
        (d / "fifo.csv", fifo), (d / "sock.csv", sockk), (d / "dir.csv", folder), (d / "big.csv", big)]]
    cases += [(f"{n} in resources", n, needle) for n, needle in [
        ("zero.csv", device), ("urandom.csv", device), ("fifo.csv", fifo), ("sock.csv", sockk),
        ("dir.csv", folder), ("big.csv", big), (".", folder)]]
    cases.append(("file: URI of /dev/zero", "file:///dev/zero", device))
    md = description(name) if v == 2 else fmi3.description(name)
    kind, file = md.by_name["trajectory.kind"], md.by_name["trajectory.file"]
    outputs = [x.name for x in md.of(causality="output", type_="Real")]
    timings = []
    for label, path, needle in cases:
        t0 = time.monotonic()
        inst = Instance(l, "files", resource_location=_resource_location(v, res))
        assert inst.setup() == OK
        assert inst.set_value(kind, b"file") == OK and inst.set_value(file, str(path).encode()) == OK, inst.log
        assert inst.enter() == OK, inst.log
        s, _ = inst.get_reals(outputs)  # a provisional model: the file is read (and refused) here too
        assert s == OK, f"{label}: outputs in Initialization Mode = {s}: {inst.log}"
        expect_refused(inst.exit(), inst.log, "trajectory.file", str(path) if label.startswith("/") else "",
                       needle, what=f"trajectory.file = {label}")
        inst.free()
        elapsed = time.monotonic() - t0
        timings.append((label, elapsed))
        assert elapsed < FILE_CASE_SECONDS, f"{label}: refused after {elapsed:.2f} s"
        current, peak = _rss_bytes()
        assert peak < FILE_CASE_RSS, f"{label}: peak RSS {peak >> 20} MB"
    # The same resource location with a good file: flown.
    inst = Instance(l, "good", resource_location=_resource_location(v, res))
    assert inst.setup() == OK
    assert inst.set_value(kind, b"file") == OK and inst.set_value(file, b"good.csv") == OK
    assert inst.enter() == OK and inst.exit() == OK, f"good.csv in resources refused: {inst.log}"
    assert inst.step(0.2) == OK, inst.log
    inst.free()
    sock.close()
    current, peak = _rss_bytes()
    print(f"file_parameters FMI {v}: {len(cases)} paths refused, slowest "
          f"{max(t for _, t in timings) * 1000:.1f} ms, RSS {current >> 20} MB (peak {peak >> 20} MB)")


@case(versions=(2, 3))
def hold_with_steps_that_change_size(v):
    """link.hold told (nextStep, sameStep), then a master that changes its communication step
    from call to call: every step OK, the commands finite and the airspeed command inside the
    design model's envelope, a state taken mid-flight restores to the same outputs."""
    l = lib("TrackingController", v)
    steps = [0.2, 0.05, 1.0, 0.37, 0.001, 0.2, 2.5, 0.013] * 6
    for hold in (b"nextStep", b"sameStep"):
        inst = Instance(l, hold.decode())
        var = next(x for x in inst.md.variables if x.name == "link.hold")
        assert inst.setup() == OK and inst.set_value(var, hold) == OK, inst.log
        assert inst.enter() == OK and inst.exit() == OK, inst.log
        low, high = inst.get("envelope.minAirspeed"), inst.get("envelope.maxAirspeed")
        commands = ["command.airspeed", "command.course", "command.altitude"]
        for k, h in enumerate(steps):
            assert inst.step(h) == OK, (hold, k, h, inst.log)
            s, (va, chi, alt) = inst.get_reals(commands)
            assert s == OK and all(math.isfinite(x) for x in (va, chi, alt)), (hold, h, va, chi, alt)
            assert low <= va <= high, f"{hold}: airspeed command {va} outside [{low}, {high}] after a {h} s step"
            if k == len(steps) // 2:
                s, state = inst.get_state()
                assert s == OK, inst.log
                _, saved = inst.get_reals(commands)
                at = inst.time
        assert inst.set_state(state) == OK, inst.log
        inst.time = at
        s, restored = inst.get_reals(commands)
        assert s == OK and bits(restored) == bits(saved), (hold, restored, saved)
        assert inst.free_state(state) == OK, inst.log
        inst.free()


import cases_fmi3  # noqa: E402,F401  (registers the FMI 3.0 cases)

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
