"""Hostile-importer cases of the calls only FMI 3.0 has, against the FMI 3.0 units
(target/fmu/fmi3/*.fmu), registered into cases.py's table as `<case>_<FMU>_fmi3` and run the same
way (`python cases.py state_machine3_UavPlant_fmi3`, each in its own process). The cases that
both versions share (error state, step arguments, bad values and parameters, corrupted blobs,
many instances, threads, ...) are in cases.py.

The FMI 3.0 call table is written here from the standard (FMI 3.0 §2.3 common states, §4
Co-Simulation), independently of src/fmi3/state.rs: a Co-Simulation unit with
hasEventMode="false" is in Instantiated, Initialization Mode, Step Mode or Terminated, and "if
any function called in super state FMU State Setable returns fmi3Error, the FMU enters state
Terminated" — so after an error the Terminated row applies. Event Mode, Configuration Mode,
clocks, derivatives and Model Exchange are refused in every state.
"""

from __future__ import annotations

import ctypes as C
import math
import os

import fmi3 as F
from cases import (
    ERROR,
    OK,
    Guarded,
    Instance,
    bits,
    case,
    every_call_in_every_state,
    expect_refused,
    fly_alone_then_on_threads,
    lib,
    other_fmu,
    state_got_and_freed,
)
from fmi3 import TYPES, UNSUPPORTED, Log3, vr_array

NULL = object()  # a NULL char* argument (None means "the default")


def raw_instantiate(l, name=b"x", token=None, resource=b"/tmp/", logger=True, event_mode=False,
                    early=False, required=None, intermediate=None, log=None):
    """fmi3InstantiateCoSimulation with any arguments; returns (instance or None, log, keep)."""
    log = log if log is not None else Log3()
    cb = F.make_logger(log) if logger else None
    tok = F.description(l.name).guid.encode() if token is None else (None if token is NULL else token)
    req = vr_array(required) if required else None
    c = l.InstantiateCoSimulation(None if name is NULL else name, tok, resource, False, False, event_mode,
                                  early, req, len(required or []), None, cb, intermediate)
    return c, log, cb


# ---------------------------------------------------------------------------------------------
# Instantiation


@case(per_fmu=True, versions=(3,))
def instantiate_refusals(name, v):
    l = lib(name, 3)
    token = F.description(name).guid
    for label, kwargs, needle in [
        ("wrong token", dict(token=b"{00000000-0000-0000-0000-000000000000}"), "does not match this binary"),
        ("token of the other FMU", dict(token=F.description(other_fmu(name)).guid.encode()), "instantiationToken"),
        ("token without braces", dict(token=token.strip("{}").encode()), "instantiationToken"),
        ("NULL token", dict(token=NULL), "instantiationToken"),
        ("NULL instance name", dict(name=NULL), "instanceName"),
        ("empty instance name", dict(name=b""), "instanceName"),
        ("eventModeUsed", dict(event_mode=True), "eventModeUsed"),
        ("requiredIntermediateVariables", dict(required=[0, 1]), "requiredIntermediateVariables"),
    ]:
        c, log, _keep = raw_instantiate(l, **kwargs)
        assert not c, f"{label}: instance created"
        assert any(needle in m for m in log.errors()), f"{label}: no message naming {needle}: {log}"
    # The other interface types: NULL, and why.
    log = Log3()
    cb = F.make_logger(log)
    assert not l.InstantiateModelExchange(b"me", token.encode(), b"/tmp/", False, False, None, cb)
    assert not l.InstantiateScheduledExecution(b"se", token.encode(), b"/tmp/", False, False, None, cb,
                                               None, None, None)
    assert len(log.errors()) == 2 and all("Co-Simulation FMU only" in m for m in log.errors()), log
    # NULL logger: a wrong token is refused silently, a good instance works, errors are silent.
    c, log, _keep = raw_instantiate(l, logger=False, token=b"{bad}")
    assert not c
    c, log, _keep = raw_instantiate(l, logger=False)
    assert c, "NULL logger: instantiation refused"
    out = F.StepOut()
    assert l.DoStep(c, 0.0, 0.2, True, *out.refs()) == ERROR  # not initialized
    assert l.EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0) == OK  # refused calls change nothing
    assert l.ExitInitializationMode(c) == OK
    assert l.DoStep(c, 0.0, -0.2, True, *out.refs()) == ERROR
    assert l.Reset(c) == OK
    assert l.EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0) == OK and l.ExitInitializationMode(c) == OK
    assert l.DoStep(c, 0.0, 0.2, True, *out.refs()) == OK
    l.FreeInstance(c)
    # earlyReturnAllowed and an intermediate-update callback: accepted, the step never returns
    # early and the FMU never calls back (it declares providesIntermediateUpdate="false").
    calls = []
    cb_update = F.INTERMEDIATE_UPDATE(lambda *a: calls.append(a))
    c, log, _keep = raw_instantiate(l, early=True, intermediate=cb_update)
    assert c, log
    assert l.EnterInitializationMode(c, True, 1e-6, 0.0, True, 10.0) == OK and l.ExitInitializationMode(c) == OK
    t = 0.0
    for _ in range(20):
        out = F.StepOut()
        assert l.DoStep(c, t, 0.5 if t < 9.4 else 0.1, False, *out.refs()) == OK, log
        t = out.last.value
        assert out.flags() == (False, False, False), out.flags()
    assert not calls, f"intermediateUpdate called {len(calls)} times"
    l.FreeInstance(c)


@case(per_fmu=True, versions=(3,))
def resource_paths(name, v):
    """FMI 3.0 passes resourcePath, a plain path with a trailing separator (or NULL). None of
    these may stop a unit that needs no resource."""
    l = lib(name, 3)
    os.makedirs("/tmp/a b/resources", exist_ok=True)
    for res in [b"/tmp/a b/resources/", b"file:///tmp/a%20b/resources", b"", None, b"%s%n%s%n",
                b"\xff\xfe", b"/nonexistent/", b"relative/dir", b"/" * 5000]:
        c, log, keep = raw_instantiate(l, resource=res)
        assert c, f"resourcePath {res!r} refused: {log}"
        out = F.StepOut()
        got = [l.EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0), l.ExitInitializationMode(c),
               l.DoStep(c, 0.0, 0.2, True, *out.refs())]
        assert got == [OK] * 3, (res, got, str(log))
        l.FreeInstance(c)


@case(per_fmu=True, versions=(3,))
def messages_with_format_characters(name, v):
    """The FMI 3.0 logger gets no format string: a message holding % or non-UTF-8 bytes of the
    master's arrives as it was (instance names too long or odd are accepted)."""
    l = lib(name, 3)
    for nm in [b"%s%s%s%n%n", b"\xff\xfe\xfd", b"a" * 100000, "ünï€ode".encode()]:
        c, log, keep = raw_instantiate(l, name=nm)
        assert c, log
        cats = (C.c_char_p * 1)(b"%n%s%s%s%n")
        expect_refused(l.SetDebugLogging(c, True, 1, cats), log, "%n%s%s%s%n", what="unknown category")
        assert log.records[-1][2] == "logStatusError", log.records[-1]
        assert l.Reset(c) == OK  # the error left the instance in Terminated
        # All categories on: every call is logged with its arguments (logCalls), as OK.
        assert l.SetDebugLogging(c, True, 0, None) == OK
        log.clear()
        assert l.EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0) == OK
        assert any(r[2] == "logCalls" and r[1] == OK for r in log.records), log
        l.FreeInstance(c)


@case(per_fmu=True, versions=(3,))
def null_instance(name, v):
    """Every exported function that takes an instance, called with NULL (other arguments zero):
    fmi3Error, nothing logged, no crash; fmi3FreeInstance(NULL) does nothing."""
    l = lib(name, 3)
    defaults = {F.P: None, F.B: False, F.D: 0.0, F.Z: 0, F.U: 0}
    called = 0
    for fn, (res, args) in F.SIGNATURES.items():
        if fn in ("fmi3GetVersion", "fmi3FreeInstance") or fn.startswith("fmi3Instantiate"):
            continue
        assert args[0] is F.P, fn
        s = getattr(l, fn[4:])(None, *[defaults[a] for a in args[1:]])
        assert s == ERROR, f"{fn}(NULL, ...) = {s}"
        called += 1
    l.FreeInstance(None)
    assert called >= 70, called
    assert l.GetVersion() == b"3.0"


# ---------------------------------------------------------------------------------------------
# The FMI 3.0 Co-Simulation call sequence, from the standard.

STATES = ["Instantiated", "InitializationMode", "StepMode", "Terminated", "Error"]
A = set(STATES)
READABLE = {"InitializationMode", "StepMode", "Terminated", "Error"}
SETTABLE = {"Instantiated", "InitializationMode", "StepMode"}
ALLOWED = {
    "SetDebugLogging": A,
    "Reset": A,
    "EnterInitializationMode": {"Instantiated"},
    "ExitInitializationMode": {"InitializationMode"},
    "Terminate": {"StepMode"},  # super state Initialized: after fmi3ExitInitializationMode
    "DoStep": {"StepMode"},
    # Every value type, also those no variable of these units has (an empty call: state only).
    **{f"Get{t}": READABLE for t in [*TYPES, "Binary"]},
    **{f"Set{t}": SETTABLE for t in [*TYPES, "Binary"]},
    # Super state FMU State Setable: every state.
    **{f: A for f in ("GetFMUState", "SetFMUState", "FreeFMUState", "SerializedFMUStateSize",
                      "SerializeFMUState", "DeserializeFMUState")},
    # The standard lists no state for these; answered from the declaration in any state (as the
    # Reference FMUs' fmi3Functions.c does).
    "GetNumberOfVariableDependencies": A,
    "GetVariableDependencies": A,
    # Not provided by a CS unit without events, clocks, structural parameters or derivatives.
    **{f: set() for f in UNSUPPORTED},
}


def bring_to(inst: F.Instance, state: str):
    if state == "Instantiated":
        return
    assert inst.enter() == OK, inst.log
    if state == "InitializationMode":
        return
    assert inst.exit() == OK, inst.log
    assert inst.step(0.2) == OK, inst.log
    if state == "StepMode":
        return
    if state == "Terminated":
        assert inst.terminate() == OK
        return
    assert state == "Error"
    assert inst.do_step(0.2, -1.0) == ERROR


def still_in(inst: F.Instance, state: str) -> bool:
    """Probes the state with a call allowed there only."""
    if state == "Instantiated":
        return inst.enter() == OK
    if state == "InitializationMode":
        return inst.exit() == OK
    if state == "StepMode":
        return inst.do_step(inst.time, 0.2) == OK
    # Terminated, and Terminated after an error: values readable, nothing else moves.
    s, _ = inst.current_time()
    return s == OK and inst.terminate() == ERROR and inst.do_step(inst.time, 0.2) == ERROR and inst.reset() == OK


def call_any(inst: F.Instance, fn: str, snap):
    """Calls `fn` with arguments that are valid (so only the state can refuse it)."""
    l, c, md = inst.lib, inst.c, inst.md
    out = next(v for v in md.variables if v.causality == "output" and v.type == "Float64")
    inp = next((v for v in md.variables if v.causality == "input" and v.type == "Float64"), None)
    par = next(v for v in md.variables if v.causality == "parameter")
    z = C.c_size_t()
    p = C.c_void_p()
    if fn == "SetDebugLogging":
        return l.SetDebugLogging(c, False, 0, None)
    if fn == "EnterInitializationMode":
        return l.EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0)
    if fn in ("ExitInitializationMode", "Terminate", "Reset"):
        return getattr(l, fn)(c)
    if fn == "DoStep":
        return inst.do_step(inst.time, 0.2)
    if fn == "GetFloat64":
        return l.GetFloat64(c, vr_array([out.valueReference]), 1, (C.c_double * 1)(), 1)
    if fn == "SetFloat64" and inp is not None:
        return l.SetFloat64(c, vr_array([inp.valueReference]), 1, (C.c_double * 1)(float(inp.start)), 1)
    if fn[:3] in ("Get", "Set") and fn[3:] in TYPES:
        return getattr(l, fn)(c, None, 0, None, 0)  # an empty call: refused by state only
    if fn in ("GetBinary", "SetBinary"):
        return getattr(l, fn)(c, None, 0, None, None, 0)
    if fn == "GetFMUState":
        return state_got_and_freed(inst)
    if fn == "SetFMUState":
        return l.SetFMUState(c, snap)
    if fn == "FreeFMUState":
        return l.FreeFMUState(c, C.byref(p))
    if fn == "SerializedFMUStateSize":
        return l.SerializedFMUStateSize(c, snap, C.byref(z))
    if fn == "SerializeFMUState":
        return l.SerializeFMUState(c, snap, C.create_string_buffer(1 << 16), 1 << 16)
    if fn == "DeserializeFMUState":
        return l.DeserializeFMUState(c, None, 0, C.byref(p))  # refused by content, not state
    if fn == "GetNumberOfVariableDependencies":
        return l.GetNumberOfVariableDependencies(c, par.valueReference, C.byref(z))
    if fn == "GetVariableDependencies":
        return l.GetVariableDependencies(c, par.valueReference, None, None, None, None, 0)
    return UNSUPPORTED[fn](l, c)


@case(per_fmu=True, versions=(3,))
def state_machine(name, v):
    def check(inst, state, fn, allowed, s):
        if fn in UNSUPPORTED:
            expect_refused(s, inst.log, f"fmi3{fn}", "not supported", what=f"fmi3{fn} in {state}")
            # An fmi3Error: the unit is now in Terminated.
            assert still_in(inst, "Error"), f"fmi3{fn} in {state}: not Terminated after the error: {inst.log}"
            return 1
        if state not in allowed:
            expect_refused(s, inst.log, f"fmi3{fn}", "illegal call sequence", what=f"fmi3{fn} in {state}")
            # No other effect (the layer's promise; the standard allows Terminated).
            assert still_in(inst, state), f"refused fmi3{fn} changed the state {state}: {inst.log}"
            return 1
        if fn not in ("DeserializeFMUState",):
            assert s == OK, f"fmi3{fn} in {state} refused: {inst.log}"
        return 0

    checked = every_call_in_every_state(lib(name, 3), STATES, ALLOWED, bring_to, call_any, "StepMode", check)
    assert checked > 150, checked


# ---------------------------------------------------------------------------------------------
# Types, value references, nValues, NULL pointers


def fresh(l, **kw) -> F.Instance:
    inst = Instance(l, "refs", **kw)
    inst.init()
    assert inst.step(0.2) == OK
    return inst


OTHER_TYPES = [t for t in TYPES if t not in ("Float64", "Int32", "Boolean", "String")]


@case(per_fmu=True, versions=(3,))
def types_and_references(name, v):
    l = lib(name, 3)
    md = F.description(name)
    n = len(md.variables)  # time included
    inst = fresh(l)

    def again():
        assert inst.reset() == OK
        inst.init()
        assert inst.step(0.2) == OK
        inst.log.clear()

    def getter(t):
        return lambda vrs, k=None: getattr(l, f"Get{t}")(inst.c, vr_array(vrs), len(vrs),
                                                          (TYPES[t] * 4)(), len(vrs) if k is None else k)

    def setter(t):
        zero = {"String": b"x", "Boolean": False}.get(t, 0)
        return lambda vrs, k=None: getattr(l, f"Set{t}")(inst.c, vr_array(vrs), len(vrs),
                                                          (TYPES[t] * 4)(*[zero] * 4), len(vrs) if k is None else k)

    binary = {
        "GetBinary": lambda vrs: l.GetBinary(inst.c, vr_array(vrs), len(vrs), (C.c_size_t * 4)(), (C.c_void_p * 4)(), len(vrs)),
        "SetBinary": lambda vrs: l.SetBinary(inst.c, vr_array(vrs), len(vrs), (C.c_size_t * 4)(), (C.c_void_p * 4)(), len(vrs)),
        "GetClock": lambda vrs: l.GetClock(inst.c, vr_array(vrs), len(vrs), (C.c_bool * 4)()),
        "SetClock": lambda vrs: l.SetClock(inst.c, vr_array(vrs), len(vrs), (C.c_bool * 4)()),
    }
    calls = {**{f"Get{t}": getter(t) for t in TYPES}, **{f"Set{t}": setter(t) for t in TYPES}, **binary}
    # Unknown value references, for every getter and setter of every FMI 3.0 type.
    for vr in [n, n + 1, 10**6, 2**31, 2**32 - 1]:
        for fn, call in calls.items():
            if fn.startswith("Set") and fn[3:] in ("Float64", "Int32", "Boolean", "String"):
                again()  # settable in Step Mode only
            s = call([vr])
            expect_refused(s, inst.log, "unknown valueReference", what=f"fmi3{fn}(vr={vr})")
            again()
    # Wrong types: each declared variable through every getter of another type, naming both.
    by_type = {}
    for var in md.variables:
        by_type.setdefault(var.type, var)
    for t, var in by_type.items():
        for fn, call in calls.items():
            kind = fn[3:]
            if kind == t or fn.startswith("Set"):
                continue
            s = call([var.valueReference])
            expect_refused(s, inst.log, f"valueReference {var.valueReference} ({var.name}) is of type {t}, "
                           f"not {'a ' if kind == 'String' else ''}{kind}", what=f"fmi3{fn} on {var.name}")
            again()
        for fn, call in calls.items():
            kind = fn[3:]
            if kind == t or not fn.startswith("Set") or var.name == "time":
                continue
            s = call([var.valueReference])
            expect_refused(s, inst.log, var.name, kind, what=f"fmi3{fn} on {var.name}")
            again()
    # time: readable with fmi3GetFloat64 (the instance's time), never settable.
    assert inst.current_time() == (OK, 0.2)
    tvr = md.time.valueReference
    expect_refused(setter("Float64")([tvr]), inst.log, f"valueReference {tvr} (time) is the independent variable",
                   what="fmi3SetFloat64(time)")
    again()
    for fn, call in calls.items():
        if fn.startswith("Get") and fn != "GetFloat64":
            expect_refused(call([tvr]), inst.log, f"valueReference {tvr} (time) is of type Float64, not {fn[3:]}",
                           what=f"fmi3{fn}(time)")
            again()
    # nValues != nvr: every variable is a scalar.
    vr1 = next(vv for vv in md.variables if vv.type == "Float64" and vv.causality == "output").valueReference
    for k in (0, 2, 7):
        expect_refused(getter("Float64")([vr1], k), inst.log, f"nValues = {k} but nvr = 1", what=f"nValues {k}")
        again()
    ins = [vv.valueReference for vv in md.variables if vv.causality == "input" and vv.type == "Float64"][:2]
    if len(ins) == 2:
        expect_refused(setter("Float64")(ins, 1), inst.log, "nValues = 1 but nvr = 2", what="set nValues 1")
        again()
    # nvr = 0 with NULL arrays: OK for every getter and setter.
    for t in TYPES:
        for op in ("Get", "Set"):
            assert getattr(l, f"{op}{t}")(inst.c, None, 0, None, 0) == OK, f"fmi3{op}{t}(nvr=0): {inst.log}"
    # NULL arrays with nvr > 0: refused, naming the NULL argument.
    for t in ("Float64", "Int32", "Boolean", "String"):
        var = next((vv for vv in md.variables if vv.type == t), None)
        if var is None:
            continue
        for op in ("Get", "Set"):
            for vrs, vals, needle in [(None, (TYPES[t] * 3)(), "valueReferences is NULL"),
                                      (vr_array([var.valueReference] * 3), None, "values is NULL")]:
                s = getattr(l, f"{op}{t}")(inst.c, vrs, 3, vals, 3)
                expect_refused(s, inst.log, needle, what=f"fmi3{op}{t} {needle}")
                again()
    # Outputs cannot be set; fixed parameters cannot be set after initialization.
    out = next(vv for vv in md.variables if vv.causality == "output" and vv.type == "Float64")
    par = next(vv for vv in md.variables if vv.causality == "parameter" and vv.type == "Float64")
    for var in (out, par):
        expect_refused(inst.set_reals({var.name: 1.0}), inst.log, var.name, "cannot be set", what=f"set {var.name}")
        again()
    # NULL out-pointers and other bad arguments of the other functions.
    st = inst.get_state()[1]
    z = C.c_size_t()
    for label, call, needle in [
        ("GetFMUState(NULL)", lambda: l.GetFMUState(inst.c, None), "FMUState is NULL"),
        ("SetFMUState(NULL)", lambda: l.SetFMUState(inst.c, None), "NULL"),
        ("SerializedFMUStateSize(NULL state)", lambda: l.SerializedFMUStateSize(inst.c, None, C.byref(z)), "NULL"),
        ("SerializedFMUStateSize(NULL size)", lambda: l.SerializedFMUStateSize(inst.c, st, None), "size is NULL"),
        ("SerializeFMUState(NULL bytes)", lambda: l.SerializeFMUState(inst.c, st, None, 1 << 16), "NULL"),
        ("DeserializeFMUState(NULL, 100)", lambda: l.DeserializeFMUState(inst.c, None, 100, C.byref(C.c_void_p())), "NULL"),
        ("DeserializeFMUState(state NULL)", lambda: l.DeserializeFMUState(inst.c, None, 0, None), "FMUState is NULL"),
        ("SetDebugLogging(NULL, 2)", lambda: l.SetDebugLogging(inst.c, True, 2, None), "categories is NULL"),
        ("SetDebugLogging([NULL])", lambda: l.SetDebugLogging(inst.c, True, 1, (C.c_char_p * 1)(None)), "NULL"),
        ("GetNumberOfVariableDependencies(NULL)", lambda: l.GetNumberOfVariableDependencies(inst.c, out.valueReference, None), "NULL"),
        ("GetNumberOfVariableDependencies(unknown)", lambda: l.GetNumberOfVariableDependencies(inst.c, 10**6, C.byref(z)), "unknown valueReference"),
        ("GetVariableDependencies(n wrong)", lambda: l.GetVariableDependencies(inst.c, out.valueReference, None, None, None, None, 99), "nDependencies = 99"),
    ]:
        expect_refused(call(), inst.log, needle, what=label)
        again()
    for k, what in enumerate(("eventHandlingNeeded", "terminateSimulation", "earlyReturn", "lastSuccessfulTime")):
        refs = list(F.StepOut().refs())
        refs[k] = None
        expect_refused(l.DoStep(inst.c, 0.2, 0.2, True, *refs), inst.log, f"{what} is NULL", what=f"fmi3DoStep {what}")
        assert inst.current_time() == (OK, 0.2), "a refused step moved the clock"
        again()
    inst.free_state(st)
    # Dependencies as the model description declares them (ModelStructure), for every output.
    for vr, deps in md.dependencies.items():
        s = l.GetNumberOfVariableDependencies(inst.c, vr, C.byref(z))
        assert s == OK and z.value == len(deps), (md.variables[vr].name, z.value, deps)
        k = len(deps)
        a, b, c2, kinds = (C.c_size_t * max(k, 1))(), (C.c_uint * max(k, 1))(), (C.c_size_t * max(k, 1))(), (C.c_int * max(k, 1))()
        assert l.GetVariableDependencies(inst.c, vr, a, b, c2, kinds, k) == OK, inst.log
        assert list(b)[:k] == deps and all(x == 5 for x in list(kinds)[:k])  # fmi3Dependent
    assert l.GetNumberOfVariableDependencies(inst.c, md.time.valueReference, C.byref(z)) == OK and z.value == 0
    # fmi3EnterInitializationMode with impossible times: refused, naming them.
    for tol_def, tol, start, stop_def, stop in [(False, 0.0, math.nan, False, 0.0), (False, 0.0, math.inf, False, 0.0),
                                                (False, 0.0, 1.0, True, 0.5), (False, 0.0, 0.0, True, math.nan)]:
        f2 = Instance(l, "times")
        expect_refused(l.EnterInitializationMode(f2.c, tol_def, tol, start, stop_def, stop), f2.log,
                       what=f"EnterInitializationMode({start}, {stop_def}, {stop})")
        f2.free()
    for tol in (math.nan, -1.0, 0.0):  # the tolerance is ignored (a fixed-step unit)
        f2 = Instance(l, "tolerance")
        assert l.EnterInitializationMode(f2.c, True, tol, 0.0, False, 0.0) == OK, f2.log
        f2.free()
    inst.free()


@case(per_fmu=True, versions=(3,))
def booleans_as_bytes(name, v):
    """A C bool array from a careless master may hold 2 or 255: fmi3SetBoolean reads bytes, any
    nonzero one is true (as in C), and fmi3GetBoolean gives back exactly 1."""
    l = lib(name, 3)
    md = F.description(name)
    for var in [vv for vv in md.variables if vv.type == "Boolean" and vv.causality == "parameter"]:
        for byte in (1, 2, 127, 128, 255):
            inst = Instance(l, "bool")
            s = l.SetBoolean(inst.c, vr_array([var.valueReference]), 1, (C.c_uint8 * 1)(byte), 1)
            assert s == OK, (var.name, byte, inst.log)
            assert inst.enter() == OK
            out = (C.c_uint8 * 1)(77)
            assert l.GetBoolean(inst.c, vr_array([var.valueReference]), 1, out, 1) == OK
            assert out[0] == 1, f"{var.name} set from byte {byte} reads back as {out[0]}"
            inst.free()


@case(versions=(3,))
def string_parameters(v):
    """fmi3SetString/fmi3GetString on TrackingController's String parameters: NULL element,
    over-long and non-UTF-8 strings, unknown and wrong-typed references, nValues != nvr, wrong
    state — each refused naming the problem, a refused set changes nothing."""
    name = "TrackingController"
    l = lib(name, 3)
    md = F.description(name)
    kind = md.by_name["trajectory.kind"]
    real = next(vv for vv in md.variables if vv.type == "Float64" and vv.causality == "parameter")

    def get(inst, vr):
        out = (C.c_char_p * 1)()
        return l.GetString(inst.c, vr_array([vr]), 1, out, 1), out[0]

    def set_(inst, vrs, values, k=None):
        return l.SetString(inst.c, vr_array(vrs), len(vrs), (C.c_char_p * len(vrs))(*values),
                           len(vrs) if k is None else k)

    for label, vrs, values, k, needles in [
        ("NULL element", [kind.valueReference], [None], None, [kind.name, "NULL"]),
        ("over-long", [kind.valueReference], [b"y" * 4097], None, [kind.name, "limit of 4096 bytes"]),
        ("not UTF-8", [kind.valueReference], [b"\xff"], None, [kind.name, "UTF-8"]),
        ("unknown vr", [10**6], [b"x"], None, ["unknown valueReference"]),
        ("a Float64", [real.valueReference], [b"1.0"], None, [real.name, "not a String"]),
        ("time", [md.time.valueReference], [b"1.0"], None, ["(time) is the independent variable"]),
        ("nValues 2", [kind.valueReference], [b"line"], 2, ["nValues = 2 but nvr = 1"]),
    ]:
        f = Instance(l, "strings")
        expect_refused(set_(f, vrs, values, k), f.log, *needles, what=f"fmi3SetString {label}")
        assert f.reset() == OK and f.enter() == OK
        assert get(f, kind.valueReference) == (OK, kind.start.encode()), f"{label}: value changed"
        f.free()
    f = Instance(l, "strings")
    expect_refused(get(f, kind.valueReference)[0], f.log, "illegal call sequence", what="GetString in Instantiated")
    f.init()
    expect_refused(set_(f, [kind.valueReference], [b"line"]), f.log, kind.name, "cannot be set",
                   what="fmi3SetString after initialization")
    assert get(f, kind.valueReference)[0] == OK
    f.free()
    f = Instance(l, "strings")
    assert set_(f, [kind.valueReference], [b"spiral"]) == OK and f.enter() == OK
    expect_refused(f.exit(), f.log, kind.name, "spiral", "inclinedOrbit", what="unknown trajectory.kind")
    f.free()


# ---------------------------------------------------------------------------------------------
# FMU states across versions and FMUs


@case(per_fmu=True, versions=(3,))
def states_of_the_other_version(name, v):
    """The FMI 2.0 and FMI 3.0 files of one FMU are one model (the token is the GUID): a state
    serialized by one restores in the other and continues bit for bit; the other FMU's states,
    serialized or in memory, of either version, are refused naming why."""
    l2, l3 = lib(name, 2), lib(name, 3)
    params = {"environment.windEast": 3.0} if name.startswith("UavPlant") else None
    a2, a3 = Instance(l2, "a2"), Instance(l3, "a3")
    a2.init(params)
    a3.init(params)
    for _ in range(10):
        assert a2.step(0.2) == OK and a3.step(0.2) == OK
    names = [vv.name for vv in a2.md.of(type_="Real")]
    assert bits(a2.get_reals(names)[1]) == bits(a3.get_reals(names)[1]), "FMI 2 and FMI 3 runs differ"
    _, st2 = a2.get_state()
    _, st3 = a3.get_state()
    _, blob2 = a2.serialize(st2)
    _, blob3 = a3.serialize(st3)
    assert blob2 == blob3, "the two versions serialize the same state differently"
    for src, dst_lib, blob in ((a2, l3, blob2), (a3, l2, blob3)):
        dst = Instance(dst_lib, "dst")
        s, st = dst.deserialize(blob)
        assert s == OK, dst.log
        assert dst.set_state(st) == OK, dst.log
        dst.time = src.time
        ref = Instance(src.lib, "ref")
        assert ref.set_state(st2 if src is a2 else st3) == OK
        ref.time = src.time
        for _ in range(20):
            assert dst.step(0.2) == OK and ref.step(0.2) == OK, (dst.log, ref.log)
        assert bits(dst.get_reals(names)[1]) == bits(ref.get_reals(names)[1]), "restored in the other version, it diverges"
        dst.free_state(st)
        dst.free()
        ref.free()
    # The other FMU, both versions: serialized and in-memory states refused.
    for ov in (2, 3):
        o = Instance(lib(other_fmu(name), ov), "other")
        o.init()
        _, ost = o.get_state()
        _, oblob = o.serialize(ost)
        a3.log.clear()
        guarded = Guarded(oblob)  # kept alive until the call returns
        s, ptr = a3.deserialize_at(guarded.address, guarded.size)
        expect_refused(s, a3.log, "written by FMU", what=f"FMI {ov} blob of {other_fmu(name)}")
        assert ptr is None and a3.reset() == OK
        a3.log.clear()
        expect_refused(a3.set_state(ost), a3.log, "not created by this FMU", what=f"FMI {ov} state of {other_fmu(name)}")
        assert a3.reset() == OK
        o.free_state(ost)
        o.free()
    a2.free_state(st2)
    a3.free_state(st3)
    a2.free()
    a3.free()


@case(versions=(3,))
def mixed_versions_on_threads(v):
    """FMI 2.0 and FMI 3.0 instances of the same FMUs in one process, on 4 threads at once:
    each pair flies bit for bit as it does alone (the two copies of a library share nothing)."""
    libs = {ver: (lib("UavPlant", ver), lib("TrackingController", ver)) for ver in (2, 3)}
    pairs = {(ver, k): (k, *libs[ver], k) for ver in (2, 3) for k in range(4)}
    alone, results = fly_alone_then_on_threads(pairs, 4, 40)
    for key in pairs:
        assert results[key] == alone[key], f"pair {key} differs when run beside the other version"
