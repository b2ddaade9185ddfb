#!/usr/bin/env python3
"""The seeded random call-sequence fuzzer of fuzz_fmi.py, driving the FMI 3.0 units
(target/fmu/fmi3/*.fmu) through their FMI 3.0 C API: the same sequence machinery, seeds, call
budget, blob mutation and checks, with FMI 3.0's functions and arguments — tokens,
eventModeUsed / earlyReturnAllowed / intermediate-update arguments, fmi3EnterInitializationMode
with tolerance and times, nValues != nvr, every value type (the twelve of FMI 3.0, Binary,
Clock), the four out-arguments of fmi3DoStep, dependencies, and every function a Co-Simulation
unit without events must refuse.

Checked after every call, besides fuzz_fmi.py's checks: fmi3DoStep returning fmi3OK never sets
eventHandlingNeeded, terminateSimulation or earlyReturn and reports the instance's new time as
lastSuccessfulTime; the FMU never calls the intermediate-update callback; the other interface
types' instantiate functions return NULL.

Usage: fuzz_fmi3.py --seed N --sequences K [--calls M] [--first I] [-v]
"""

from __future__ import annotations

import ctypes as C
import math
import sys
from pathlib import Path

import fmi3 as F
from fmi import ERROR, NAMES, OK, other_fmu
from fuzz_fmi import Failure, Fuzzer, Inst, main

DECLARED = ("Float64", "Int32", "Boolean", "String")
OTHER_TYPES = [t for t in F.TYPES if t not in DECLARED]


class Fuzzer3(Fuzzer):
    LIBRARY = F.Library
    API = "fmi3"
    FMU_STATE = F.Library.fmu_state
    DESERIALIZE = F.Library.deserialize

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.callbacks = []
        # Never to be called: the units declare providesIntermediateUpdate="false".
        self.intermediate = F.INTERMEDIATE_UPDATE(lambda *a: self.callbacks.append(a))

    def flag(self):
        return self.rng.random() < 0.5

    # --- instances ---
    def instantiate(self):
        rng = self.rng
        name = rng.choice(NAMES)
        lib = self.libs[name]
        md = F.description(name)
        r = rng.random()
        log = F.Log3()
        logger = True
        token = md.guid.encode()
        iname = rng.choice([b"fuzz", b"%s%n", b"x" * 300, "ü".encode()])
        event_mode, required = False, None
        expect_null = False
        if r < 0.04:
            token, expect_null = rng.choice([b"{bad}", b"", None, F.description(other_fmu(name)).guid.encode()]), True
        elif r < 0.06:
            iname, expect_null = rng.choice([None, b""]), True
        elif r < 0.07:
            event_mode, expect_null = True, True
        elif r < 0.08:
            required, expect_null = F.vr_array([0, 1]), True
        elif r < 0.12:
            logger = False
        elif r < 0.13:
            # The other interface types: always NULL.
            cb = F.make_logger(log)
            if rng.random() < 0.5:
                c = lib.InstantiateModelExchange(iname, token, b"/tmp/", False, False, None, cb)
            else:
                c = lib.InstantiateScheduledExecution(iname, token, b"/tmp/", False, False, None, cb, None, None, None)
            self.stats["calls"] += 1
            if c:
                raise Failure(f"{name}: a Model Exchange / Scheduled Execution instance was created")
            return None
        cb = F.make_logger(log) if logger else None
        res = rng.choice([b"/tmp/a b/resources/", b"", None, b"/nonexistent/", b"file:///tmp"])
        c = lib.InstantiateCoSimulation(iname, token, res, rng.random() < 0.5, rng.random() < 0.3, event_mode,
                                        rng.random() < 0.5, required, 2 if required else 0, None, cb,
                                        self.intermediate if rng.random() < 0.5 else None)
        what = f"fmi3InstantiateCoSimulation({name}, logger={logger}, token ok={token == md.guid.encode()})"
        if not self.instantiated(what, c, expect_null):
            return None
        inst = Inst(lib, c, log if logger else None, cb)
        inst.md = md
        return inst

    def time_of(self, inst):
        out = (C.c_double * 1)()
        s = inst.lib.GetFloat64(inst.c, F.vr_array([inst.md.time.valueReference]), 1, out, 1)
        return s, out[0]

    def do_step(self, inst, t, h, what, nulls=False):
        l, c = inst.lib, inst.c
        out = F.StepOut()
        refs = list(out.refs())
        if nulls:
            refs[self.rng.randrange(4)] = None
        s = self.call(inst, what, lambda: l.DoStep(c, t, h, self.rng.random() < 0.5, *refs))
        if self.callbacks:
            raise Failure(f"{what}: the intermediate-update callback was called")
        if nulls and s != ERROR:
            raise Failure(f"{what} with a NULL out-argument returned {s}")
        if s == OK:
            if out.flags() != (False, False, False):
                raise Failure(f"{what}: returned fmi3OK with (eventHandlingNeeded, terminateSimulation, "
                              f"earlyReturn) = {out.flags()}")
            st, now = self.time_of(inst)
            if st != OK or out.last.value != now:
                raise Failure(f"{what}: lastSuccessfulTime {out.last.value} but the instance is at {now}")
            inst.time = now
        return s

    # --- the calls ---
    def action(self, inst: Inst):
        rng, l, c = self.rng, inst.lib, inst.c
        kind = rng.choices(
            ["enter", "enter", "exit", "step", "step", "step", "set", "set", "get", "get", "wrongtype",
             "string", "terminate", "reset", "logging", "getstate", "setstate", "freestate", "serialize",
             "deserialize", "unsupported", "deps", "nulls", "time"],
        )[0]
        if kind == "enter":
            start = rng.choice([0.0, 0.0, 0.0, 1.0, -5.0, 1e300, math.nan, math.inf])
            stop_def = rng.random() < 0.5
            stop = rng.choice([10.0, 300.0, 0.0, -1.0, math.nan, 1e300])
            tol_def = rng.random() < 0.5
            tol = rng.choice([1e-6, -1.0, math.nan, 0.0])
            s = self.call(inst, f"fmi3EnterInitializationMode({start}, {stop_def}, {stop})",
                          lambda: l.EnterInitializationMode(c, tol_def, tol, start, stop_def, stop))
            if s == OK:
                inst.time = start
        elif kind in ("exit", "terminate", "reset"):
            fn = {"exit": l.ExitInitializationMode, "terminate": l.Terminate, "reset": l.Reset}[kind]
            self.sequence_call(inst, kind, fn)
        elif kind == "step":
            h = self.step_size()
            t = inst.time if rng.random() < 0.85 else rng.choice([inst.time + 0.2, inst.time - 0.2, 0.0, math.nan,
                                                                 inst.time + 1e-12])
            self.do_step(inst, t, h, f"fmi3DoStep({t}, {h})", nulls=rng.random() < 0.03)
        elif kind in ("set", "get"):
            typ = rng.choice(DECLARED[:3])
            vrs = self.vrs(inst, typ)
            n = len(vrs)
            k = n if rng.random() < 0.9 else rng.choice([0, n + 1, max(n - 1, 0), 3 * n + 2])
            size = max(1, n, k)
            arr = (C.c_uint * max(1, n))(*vrs)
            if kind == "set":
                if typ == "Float64":
                    vals = (C.c_double * size)(*[self.real(inst.md.variables[v] if v < len(inst.md.variables) else None)
                                                 for v in vrs])
                elif typ == "Int32":
                    vals = (C.c_int32 * size)(*[rng.choice([0, 1, -1, 7, 2**31 - 1, -2**31]) for _ in vrs])
                else:  # raw bytes: a careless master's bool array
                    vals = (C.c_uint8 * size)(*[rng.choice([0, 1, 2, 255]) for _ in vrs])
                nulls = rng.random() < 0.05
                self.call(inst, f"fmi3Set{typ}({vrs}, nValues={k}{', NULL' if nulls else ''})",
                          lambda: getattr(l, f"Set{typ}")(c, None if nulls else arr, n,
                                                          None if nulls and rng.random() < 0.5 else vals, k))
            else:
                out = (F.TYPES[typ] * size)()
                s = self.call(inst, f"fmi3Get{typ}({vrs}, nValues={k})",
                              lambda: getattr(l, f"Get{typ}")(c, arr, n, out, k))
                if s == OK and typ == "Float64" and not inst.tainted:
                    for j, vr in enumerate(vrs):
                        if not math.isfinite(out[j]):
                            raise Failure(f"fmi3GetFloat64: {inst.md.variables[vr].name} = {out[j]} returned with fmi3OK")
        elif kind == "wrongtype":
            typ = rng.choice(OTHER_TYPES + ["Binary", "Clock"])
            vrs = self.vrs(inst)
            n = len(vrs)
            arr = (C.c_uint * max(1, n))(*vrs)
            op = rng.choice(["Get", "Set"])
            if typ == "Binary":
                call = lambda: getattr(l, f"{op}Binary")(c, arr, n, (C.c_size_t * max(1, n))(), (C.c_void_p * max(1, n))(), n)  # noqa: E731
            elif typ == "Clock":
                call = lambda: getattr(l, f"{op}Clock")(c, arr, n, (C.c_bool * max(1, n))())  # noqa: E731
            else:
                call = lambda: getattr(l, f"{op}{typ}")(c, arr, n, (F.TYPES[typ] * max(1, n))(), n)  # noqa: E731
            s = self.call(inst, f"fmi3{op}{typ}({vrs})", call)
            if n and s != ERROR:
                raise Failure(f"fmi3{op}{typ}({vrs}) on a unit without {typ} variables returned {s}")
        elif kind == "string":
            vrs = self.vrs(inst)
            n = len(vrs)
            arr = (C.c_uint * max(1, n))(*vrs)
            out = (C.c_char_p * max(1, n))(*[rng.choice([b"line", b"x" * 5000, b"\xff", None]) for _ in range(max(1, n))])
            fn = rng.choice([l.GetString, l.SetString])
            self.call(inst, f"fmi3{fn.__name__[4:]}({vrs})", lambda: fn(c, arr, n, out, n))
        elif kind == "logging":
            self.set_debug_logging(inst)
        elif kind in self.STATE_KINDS:
            self.state_action(inst, kind)
        elif kind == "unsupported":
            fn = rng.choice(list(F.UNSUPPORTED))
            s = self.call(inst, f"fmi3{fn}", lambda: F.UNSUPPORTED[fn](l, c))
            if s != ERROR:
                raise Failure(f"fmi3{fn} returned {s}, but this unit does not provide it")
        elif kind == "deps":
            vr = rng.choice([v.valueReference for v in inst.md.variables] + [len(inst.md.variables), 10**6, 2**32 - 1])
            z = C.c_size_t(12345)
            s = self.call(inst, f"fmi3GetNumberOfVariableDependencies({vr})",
                          lambda: l.GetNumberOfVariableDependencies(c, vr, None if rng.random() < 0.05 else C.byref(z)))
            k = z.value if s == OK else rng.choice([0, 1, 3])
            if s == OK and vr in inst.md.dependencies and k != len(inst.md.dependencies[vr]):
                raise Failure(f"{inst.md.variables[vr].name}: {k} dependencies, the model description declares "
                              f"{len(inst.md.dependencies[vr])}")
            k2 = k if rng.random() < 0.8 else k + 1
            arrs = [(C.c_size_t * max(1, k2))(), (C.c_uint * max(1, k2))(), (C.c_size_t * max(1, k2))(), (C.c_int * max(1, k2))()]
            if rng.random() < 0.05:
                arrs[rng.randrange(4)] = None
            s = self.call(inst, f"fmi3GetVariableDependencies({vr}, {k2})",
                          lambda: l.GetVariableDependencies(c, vr, *arrs, k2))
            if s == OK and arrs[1] is not None and vr in inst.md.dependencies and list(arrs[1])[:k2] != inst.md.dependencies[vr]:
                raise Failure(f"{inst.md.variables[vr].name}: dependencies {list(arrs[1])[:k2]}, declared "
                              f"{inst.md.dependencies[vr]}")
        elif kind == "nulls":
            fn = f"{rng.choice(['Get', 'Set'])}{rng.choice(list(F.TYPES))}"
            self.call(inst, f"fmi3{fn}(NULL, 0, NULL, 0)", lambda: getattr(l, fn)(c, None, 0, None, 0))
        elif kind == "time":
            out = (C.c_double * 1)()
            s = self.call(inst, "fmi3GetFloat64(time)",
                          lambda: l.GetFloat64(c, F.vr_array([inst.md.time.valueReference]), 1, out, 1))
            if s == OK and not (math.isfinite(out[0]) or inst.tainted):
                raise Failure(f"time = {out[0]} returned with fmi3OK")

    def advance(self, inst: Inst):
        """One call along the normal sequence from wherever the instance is."""
        l, c = inst.lib, inst.c
        for fn in ("step", "enter", "exit"):
            if fn == "step":
                before = len(inst.log.records) if inst.log else 0
                ts, now = self.time_of(inst)
                if inst.log:
                    del inst.log.records[before:]
                if ts != OK:
                    continue
                out = F.StepOut()
                s = self.probe(inst, lambda: l.DoStep(c, now, 0.2, True, *out.refs()))
                if s == OK:
                    inst.time = out.last.value
            elif fn == "enter":
                s = self.probe(inst, lambda: l.EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0))
                if s == OK:
                    inst.time = 0.0
            else:
                s = self.probe(inst, lambda: l.ExitInitializationMode(c))
            if s == OK:
                return

    def cleanup_instance(self, name, lib):
        c = lib.InstantiateCoSimulation(b"cleanup", F.description(name).guid.encode(), None, False, False, False,
                                        False, None, 0, None, None, None)
        return c, None


if __name__ == "__main__":
    sys.exit(main(fuzzer=Fuzzer3))
