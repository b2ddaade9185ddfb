#!/usr/bin/env python3
"""A seeded random call-sequence fuzzer for the FMUs' FMI 2.0 C API (fuzz_fmi3.py: the same for FMI 3.0).

Each sequence instantiates a few instances of random FMUs and makes random calls of every
exported function, in random states, with valid and invalid arguments: NULL pointers, unknown
and mistyped value references, NaN/Inf/huge values, bad step sizes and communication points,
FMU states of the wrong FMU, truncated, flipped and forged serialized states. Only arguments
whose misuse is *defined* behaviour are used (never a dangling handle or an array shorter than
nvr), so every outcome must be one of FMI's five statuses.

Checked after every call:
- the status is in 0..4 (OK, Warning, Discard, Error, Fatal);
- an fmi2Error/fmi2Fatal of an instance with a logger is explained by a logged message;
- outputs read with fmi2OK are finite (unless a forged, checksum-valid blob was restored);
- no single call takes longer than --max-call-seconds (a hang is caught by the caller's timeout).

Usage: fuzz_fmi.py --seed N --sequences K [--calls M] [--first I] [-v]
Exit status 0 when every sequence passed; 1 with the failing seed/sequence/call otherwise.
"""

from __future__ import annotations

import argparse
import ctypes as C
import math
import random
import struct
import sys
import time
from pathlib import Path

from fmi import CO_SIMULATION, ERROR, FATAL, NAMES, OK, Library, Log, description, make_callbacks, other_fmu

HEADER = 66


def fnv(b: bytes) -> int:
    """The state checksum: the low 64 bits of FNV-1a 128 (src/fmi2/hash.rs)."""
    h = 0x6C62272E07BB014262B821756295C58D
    for x in b:
        h = ((h ^ x) * 0x0000000001000000000000000000013B) & ((1 << 128) - 1)
    return h & 0xFFFFFFFFFFFFFFFF


class Failure(Exception):
    pass


class Inst:
    def __init__(self, lib: Library, c, log: Log | None, keep):
        self.lib, self.c, self.log, self.keep = lib, c, log, keep
        self.md = description(lib.name)
        self.time = 0.0
        self.tainted = False  # a forged blob was restored into it
        self.fatal = False


class Fuzzer:
    """The FMI 2.0 fuzzer; fuzz_fmi3.Fuzzer3 drives the FMI 3.0 units with the same sequences
    machinery (seeds, call budget, checks, blob mutation)."""

    LIBRARY = Library
    API = "fmi2"
    # How the version spells the FMU-state functions (FMI 3.0: FMUState, DeserializeFMUState).
    FMU_STATE = Library.fmu_state
    DESERIALIZE = Library.deserialize
    STATE_KINDS = ("getstate", "setstate", "freestate", "serialize", "deserialize")

    def __init__(self, seed: int, calls: int, max_call_seconds: float, verbose=False):
        self.seed, self.calls, self.max_call, self.verbose = seed, calls, max_call_seconds, verbose
        self.libs = {n: self.LIBRARY(n) for n in NAMES}
        self.stats = {"calls": 0, "ok": 0, "error": 0, "discard": 0, "fatal": 0, "instances": 0}
        self.slowest = (0.0, "")

    # --- random arguments ---
    def real(self, var=None):
        r = self.rng.random()
        if var is not None and r < 0.55 and var.start is not None:
            try:
                x = float(var.start) if var.start not in ("true", "false") else float(var.start == "true")
            except ValueError:
                x = 0.0
            return x + (self.rng.gauss(0, 1) if self.rng.random() < 0.5 else 0.0)
        return self.rng.choice([0.0, -0.0, 1.0, -1.0, 15.0, 200.0, 1e3, -1e3, 1e6, 1e300, -1e300,
                                float("nan"), float("inf"), float("-inf"), 5e-324, 1e-300,
                                self.rng.uniform(-100, 100)])

    def vrs(self, inst: Inst, want_type=None):
        md = inst.md
        n = self.rng.choice([0, 1, 1, 1, 2, 3, 5, 40])
        out = []
        for _ in range(n):
            r = self.rng.random()
            if r < 0.05:
                out.append(self.rng.choice([len(md.variables), 10**6, 2**32 - 1]))
            else:
                pool = [v for v in md.variables if want_type is None or v.type == want_type] if r < 0.85 else md.variables
                out.append(self.rng.choice(pool or md.variables).valueReference)
        return out

    def step_size(self):
        return self.rng.choice([0.2] * 12 + [0.1, 0.01, 0.05, 1.0, 5.0, 0.0, -0.2, float("nan"),
                                             float("inf"), 1e300, 1e7, 5e-324, 1e-3, 20.0])

    # --- the calls ---
    def check(self, inst: Inst | None, status, what, logged_before=None):
        self.stats["calls"] += 1
        if not isinstance(status, int) or not 0 <= status <= 4:
            raise Failure(f"{what}: status {status} outside FMI's five")
        self.stats[{0: "ok", 1: "ok", 2: "discard", 3: "error", 4: "fatal"}[status]] += 1
        if inst is not None and status >= ERROR and inst.log is not None and logged_before is not None:
            if len(inst.log.records) == logged_before:
                raise Failure(f"{what}: {self.API}{'Error' if status == ERROR else 'Fatal'} without a logged message")
        if inst is not None and status == FATAL:
            inst.fatal = True
        return status

    def call(self, inst: Inst, what, fn):
        before = len(inst.log.records) if inst.log is not None else None
        t0 = time.perf_counter()
        s = fn()
        dt = time.perf_counter() - t0
        if dt > self.slowest[0]:
            self.slowest = (dt, what)
        if dt > self.max_call:
            raise Failure(f"{what}: took {dt:.2f} s")
        if self.verbose:
            print(f"    {what} -> {s}")
        return self.check(inst, s, what, before)

    def instantiate(self):
        name = self.rng.choice(NAMES)
        lib = self.libs[name]
        md = description(name)
        r = self.rng.random()
        log = Log()
        mode = "default"
        guid = md.guid.encode()
        iname = self.rng.choice([b"fuzz", b"%s%n", b"x" * 300, "ü".encode()])
        ftype = CO_SIMULATION
        expect_null = False
        if r < 0.04:
            guid, expect_null = self.rng.choice([b"{bad}", b"", None, description(other_fmu(name)).guid.encode()]), True
        elif r < 0.06:
            iname, expect_null = self.rng.choice([None, b""]), True
        elif r < 0.07:
            ftype, expect_null = self.rng.choice([0, 2, -1]), True
        elif r < 0.08:
            mode, expect_null = "null-callbacks", True
        elif r < 0.12:
            mode = "null-logger"
        if mode == "null-callbacks":
            ptr, keep = None, None
        else:
            cb, keep0 = make_callbacks(log if mode == "default" else None, logger=(mode == "default"))
            keep = (cb, keep0)
            ptr = C.byref(cb)
        res = self.rng.choice([b"file:///tmp/a%20b/resources", b"", None, b"file:///nonexistent"])
        c = lib.Instantiate(iname, ftype, guid, res, ptr, self.rng.randint(0, 1), self.rng.choice([0, 0, 1]))
        what = f"fmi2Instantiate({name}, mode={mode}, guid ok={guid == md.guid.encode()}, type={ftype})"
        if not self.instantiated(what, c, expect_null):
            return None
        return Inst(lib, c, log if mode == "default" else None, keep)

    def instantiated(self, what, c, expect_null) -> bool:
        """Checks what an instantiate call returned (NULL exactly when expected): True when it
        created an instance."""
        self.stats["calls"] += 1
        if self.verbose:
            print(f"    {what} -> {c}")
        if expect_null and c:
            raise Failure(f"{what}: created an instance")
        if not expect_null and not c:
            raise Failure(f"{what}: refused a valid instantiation")
        if c:
            self.stats["instances"] += 1
        return bool(c)

    def flag(self):
        """A random Boolean argument as the version passes it (fmi2Boolean; fuzz_fmi3: a C bool)."""
        return self.rng.randint(0, 1)

    def sequence_call(self, inst: Inst, kind: str, fn):
        """exit, terminate, reset (and enter in FMI 2.0): `fn(instance)`; a reset instance is back at 0."""
        s = self.call(inst, f"{self.API}{kind}", lambda: fn(inst.c))
        if kind == "reset" and s == OK:
            inst.time = 0.0
            inst.tainted = False

    def set_debug_logging(self, inst: Inst):
        rng, l, c = self.rng, inst.lib, inst.c
        cats = rng.choice([[], [b"logCalls"], [b"logStatusError", b"logStatusWarning"], [b"nope"], [None], [b"%s%n"]])
        n = len(cats)
        arr = (C.c_char_p * max(1, n))(*cats)
        nulls = rng.random() < 0.1
        self.call(inst, f"{self.API}SetDebugLogging({cats})",
                  lambda: l.SetDebugLogging(c, self.flag(), n + (1 if nulls else 0), None if nulls else arr))

    def states_of(self, lib):
        return [s for s in self.states if s[0] is lib]

    def action(self, inst: Inst):
        rng, l, c = self.rng, inst.lib, inst.c
        kind = rng.choices(
            ["setup", "enter", "exit", "step", "step", "step", "setreal", "setreal", "getreal",
             "getreal", "setint", "setbool", "getint", "getbool", "string", "terminate", "reset",
             "logging", "getstate", "setstate", "freestate", "serialize", "deserialize",
             "unsupported", "status", "nulls"],
        )[0]
        if kind == "setup":
            start = rng.choice([0.0, 0.0, 0.0, 1.0, -5.0, 1e300, float("nan"), float("inf")])
            stop_def = rng.randint(0, 1)
            stop = rng.choice([10.0, 300.0, 0.0, -1.0, float("nan"), 1e300])
            s = self.call(inst, f"fmi2SetupExperiment({start}, {stop_def}, {stop})",
                          lambda: l.SetupExperiment(c, rng.randint(0, 1), rng.choice([1e-6, -1.0, float("nan")]), start, stop_def, stop))
            if s == OK:
                inst.time = start
        elif kind in ("enter", "exit", "terminate", "reset"):
            fn = {"enter": l.EnterInitializationMode, "exit": l.ExitInitializationMode,
                  "terminate": l.Terminate, "reset": l.Reset}[kind]
            self.sequence_call(inst, kind, fn)
        elif kind == "step":
            h = self.step_size()
            r = rng.random()
            t = inst.time if r < 0.85 else rng.choice([inst.time + 0.2, inst.time - 0.2, 0.0, float("nan"), inst.time + 1e-12])
            s = self.call(inst, f"fmi2DoStep({t}, {h})", lambda: l.DoStep(c, t, h, rng.randint(0, 1)))
            if s == OK:
                inst.time = t + h
        elif kind in ("setreal", "setint", "setbool"):
            typ = {"setreal": "Real", "setint": "Integer", "setbool": "Boolean"}[kind]
            vrs = self.vrs(inst, typ)
            arr = (C.c_uint * max(1, len(vrs)))(*vrs)
            if typ == "Real":
                vals = (C.c_double * max(1, len(vrs)))(*[self.real(inst.md.variables[v] if v < len(inst.md.variables) else None) for v in vrs])
                fn = l.SetReal
            else:
                vals = (C.c_int * max(1, len(vrs)))(*[rng.choice([0, 1, -1, 7, 2**31 - 1, -2**31]) for _ in vrs])
                fn = l.SetInteger if typ == "Integer" else l.SetBoolean
            nulls = rng.random() < 0.05
            self.call(inst, f"fmi2Set{typ}({vrs}{', NULL' if nulls else ''})",
                      lambda: fn(c, None if nulls else arr, len(vrs), None if nulls and rng.random() < 0.5 else vals))
        elif kind in ("getreal", "getint", "getbool"):
            typ = {"getreal": "Real", "getint": "Integer", "getbool": "Boolean"}[kind]
            vrs = self.vrs(inst, typ)
            arr = (C.c_uint * max(1, len(vrs)))(*vrs)
            out = ((C.c_double if typ == "Real" else C.c_int) * max(1, len(vrs)))()
            fn = {"Real": l.GetReal, "Integer": l.GetInteger, "Boolean": l.GetBoolean}[typ]
            s = self.call(inst, f"fmi2Get{typ}({vrs})", lambda: fn(c, arr, len(vrs), out))
            if s == OK and typ == "Real" and not inst.tainted:
                for k, vr in enumerate(vrs):
                    var = inst.md.variables[vr]
                    if not math.isfinite(out[k]):
                        raise Failure(f"fmi2GetReal: {var.name} = {out[k]} returned with fmi2OK")
        elif kind == "string":
            vrs = self.vrs(inst)
            arr = (C.c_uint * max(1, len(vrs)))(*vrs)
            out = (C.c_char_p * max(1, len(vrs)))()
            fn = rng.choice([l.GetString, l.SetString])
            self.call(inst, f"fmi2{fn.__name__[4:]}({vrs})", lambda: fn(c, arr, len(vrs), out))
        elif kind == "logging":
            self.set_debug_logging(inst)
        elif kind in self.STATE_KINDS:
            self.state_action(inst, kind)
        elif kind == "unsupported":
            fn = rng.choice(["GetDirectionalDerivative", "SetRealInputDerivatives", "GetRealOutputDerivatives", "CancelStep"])
            vr = (C.c_uint * 1)(0)
            d = (C.c_double * 1)(1.0)
            o = (C.c_int * 1)(1)
            calls = {
                "GetDirectionalDerivative": lambda: l.GetDirectionalDerivative(c, vr, 1, vr, 1, d, d),
                "SetRealInputDerivatives": lambda: l.SetRealInputDerivatives(c, vr, 1, o, d),
                "GetRealOutputDerivatives": lambda: l.GetRealOutputDerivatives(c, vr, 1, o, d),
                "CancelStep": lambda: l.CancelStep(c),
            }
            self.call(inst, f"fmi2{fn}", calls[fn])
        elif kind == "status":
            fn = rng.choice(["GetStatus", "GetRealStatus", "GetIntegerStatus", "GetBooleanStatus", "GetStringStatus"])
            kind_arg = rng.choice([0, 1, 2, 3, -1, 99])
            out = {"GetRealStatus": C.c_double(), "GetStringStatus": C.c_char_p()}.get(fn, C.c_int())
            nul = rng.random() < 0.1
            self.call(inst, f"fmi2{fn}({kind_arg})", lambda: getattr(l, fn)(c, kind_arg, None if nul else C.byref(out)))
        elif kind == "nulls":
            fn = rng.choice(["GetReal", "SetReal", "GetInteger", "SetBoolean", "GetString", "SetString"])
            self.call(inst, f"fmi2{fn}(NULL, 0, NULL)", lambda: getattr(l, fn)(c, None, 0, None))

    def time_of(self, inst: Inst):
        """(status, the instance's current time) as the version reads it."""
        tt = C.c_double()
        return inst.lib.GetRealStatus(inst.c, 2, C.byref(tt)), tt.value

    def state_action(self, inst: Inst, kind: str):
        """One FMU-state call, the same in both versions but for the functions' spelling: get
        (new, into one of this FMU's states, into another FMU's), set, free (and free NULL),
        serialize into a buffer one byte short, exact or longer, deserialize a mutated blob."""
        rng, l, c = self.rng, inst.lib, inst.c
        fs = self.FMU_STATE
        fn = lambda name: getattr(l, name)  # noqa: E731
        api = self.API
        if kind == "getstate":
            mine = self.states_of(l)
            others = [s for s in self.states if s[0] is not l]
            r = rng.random()
            existing = None
            if r < 0.3 and mine:
                existing = rng.choice(mine)
            elif r < 0.35 and others:
                existing = rng.choice(others)
            p = C.c_void_p(existing[1] if existing else None)
            s = self.call(inst, f"{api}Get{fs}", lambda: fn(f"Get{fs}")(c, C.byref(p)))
            if s == OK:
                if existing is not None and existing[0] is l:
                    if p.value != existing[1]:
                        raise Failure(f"{api}Get{fs} did not overwrite the given state")
                    self.forged.discard(p.value)  # now holds a genuine snapshot
                else:
                    self.states.append((l, p.value))
            elif existing is None and p.value is not None:
                raise Failure(f"{api}Get{fs} failed but returned a state")
        elif kind == "setstate":
            st = rng.choice(self.states)[1] if self.states and rng.random() < 0.9 else None
            s = self.call(inst, f"{api}Set{fs}", lambda: fn(f"Set{fs}")(c, st))
            if s == OK:
                inst.tainted = any(st == t for t in self.forged)
                ts, now = self.time_of(inst)
                if ts == OK:
                    inst.time = now
        elif kind == "freestate":
            if self.states and rng.random() < 0.9:
                k = rng.randrange(len(self.states))
                lib, st = self.states[k]
                p = C.c_void_p(st)
                s = self.call(inst, f"{api}Free{fs}", lambda: fn(f"Free{fs}")(c, C.byref(p)))
                if s == OK:
                    if lib is not l:
                        raise Failure(f"{api}Free{fs} freed the state of another FMU")
                    if p.value is not None:
                        raise Failure(f"{api}Free{fs} did not set *state to NULL")
                    del self.states[k]
                    # The address may be handed out again by malloc (how soon depends on the
                    # allocator, e.g. valgrind's): it must not stay marked as forged.
                    self.forged.discard(st)
            else:
                p = C.c_void_p(None)
                self.call(inst, f"{api}Free{fs}(&NULL)", lambda: fn(f"Free{fs}")(c, C.byref(p)))
        elif kind == "serialize":
            st = rng.choice(self.states)[1] if self.states and rng.random() < 0.9 else None
            size = C.c_size_t()
            s = self.call(inst, f"{api}Serialized{fs}Size",
                          lambda: fn(f"Serialized{fs}Size")(c, st, C.byref(size)))
            if s == OK:
                n = size.value
                cap = rng.choice([n, n, n, n - 1, 0, n + 10])
                buf = C.create_string_buffer(b"\xAA" * (max(cap, 0) + 8))
                s = self.call(inst, f"{api}Serialize{fs}(size={cap})",
                              lambda: fn(f"Serialize{fs}")(c, st, buf, max(cap, 0)))
                if buf.raw[max(cap, 0):max(cap, 0) + 8] != b"\xAA" * 8:
                    raise Failure(f"{api}Serialize{fs} wrote past the given size")
                if s == OK:
                    self.blobs.append(buf.raw[:n])
        elif kind == "deserialize":
            blob = self.mutated_blob()
            forged = self.last_forged
            buf = (C.c_char * max(1, len(blob))).from_buffer_copy(blob or b"\0")
            p = C.c_void_p(None)
            existing = None
            if rng.random() < 0.2 and self.states_of(l):
                existing = rng.choice(self.states_of(l))
                p = C.c_void_p(existing[1])
            nullbuf = rng.random() < 0.03
            s = self.call(inst, f"{api}{self.DESERIALIZE}({len(blob)} bytes)",
                          lambda: fn(self.DESERIALIZE)(c, None if nullbuf else buf, len(blob), C.byref(p)))
            if s == OK:
                if existing is None:
                    self.states.append((l, p.value))
                if forged:
                    self.forged.add(p.value)
                else:
                    self.forged.discard(p.value)

    def mutated_blob(self) -> bytes:
        rng = self.rng
        self.last_forged = False
        if not self.blobs or rng.random() < 0.1:
            return bytes(rng.getrandbits(8) for _ in range(rng.choice([0, 1, 65, 66, 200])))
        b = bytearray(rng.choice(self.blobs))
        r = rng.random()
        if r < 0.3:
            return bytes(b)
        if r < 0.5:
            return bytes(b[: rng.randrange(len(b))])
        if r < 0.6:
            return bytes(b) + b"\0" * rng.randint(1, 9)
        for _ in range(rng.randint(1, 4)):
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
        if r < 0.85 and len(b) > HEADER:
            # Forge: repair the checksum so that the payload reaches the decoder.
            b[58:66] = struct.pack("<Q", fnv(bytes(b[HEADER:])))
            self.last_forged = True
        return bytes(b)

    def run_sequence(self, k: int):
        self.rng = random.Random(self.seed * 1_000_003 + k)
        self.states: list = []
        self.blobs: list = []
        self.forged: set = set()
        self.last_forged = False
        insts = []
        for _ in range(self.rng.randint(1, 3)):
            i = self.instantiate()
            if i:
                insts.append(i)
        n = self.rng.randint(1, self.calls)
        for j in range(n):
            if not insts or self.rng.random() < 0.03:
                i = self.instantiate()
                if i:
                    insts.append(i)
                continue
            inst = self.rng.choice(insts)
            if self.rng.random() < 0.02:
                inst.lib.FreeInstance(inst.c)
                self.stats["calls"] += 1
                insts.remove(inst)
                continue
            # Mostly drive towards the stepping state, so that deep states get exercised.
            if self.rng.random() < 0.3:
                self.advance(inst)
            else:
                errors = self.stats["error"]
                self.action(inst)
                if self.stats["error"] > errors and self.rng.random() < 0.7:
                    self.recover(inst)
        # Clean up: every state freed by a fresh instance of its FMU, every instance freed.
        for name, lib in self.libs.items():
            mine = [s for s in self.states if s[0] is lib]
            if mine:
                self.free_states(name, lib, [st for _, st in mine])
        for i in insts:
            i.lib.FreeInstance(i.c)

    def cleanup_instance(self, name, lib):
        """An instance of FMU `name` to free states with, and what keeps its callbacks alive."""
        cb, keep = make_callbacks(Log())
        c = lib.Instantiate(b"cleanup", CO_SIMULATION, description(name).guid.encode(), None, C.byref(cb), 0, 0)
        return c, (cb, keep)

    def free_states(self, name, lib, states):
        c, _alive = self.cleanup_instance(name, lib)
        free = f"Free{self.FMU_STATE}"
        for st in states:
            p = C.c_void_p(st)
            s = getattr(lib, free)(c, C.byref(p))
            if s != OK:
                raise Failure(f"cleanup: {self.API}{free} = {s}")
        lib.FreeInstance(c)

    def recover(self, inst: Inst):
        """Leaves the Error state (FMI 3.0: Terminated) the two ways the standard allows: a state
        of this FMU or a reset."""
        l, c = inst.lib, inst.c
        mine = self.states_of(l)
        if mine and self.rng.random() < 0.5:
            st = self.rng.choice(mine)[1]
            s = self.call(inst, f"{self.API}Set{self.FMU_STATE} [recover]",
                          lambda: getattr(l, f"Set{self.FMU_STATE}")(c, st))
            if s == OK:
                inst.tainted = st in self.forged
                return
        if self.call(inst, f"{self.API}Reset [recover]", lambda: l.Reset(c)) == OK:
            inst.time = 0.0
            inst.tainted = False

    def advance(self, inst: Inst):
        """One call along the normal sequence from wherever the instance is."""
        l, c = inst.lib, inst.c
        v = C.c_double()
        if l.GetRealStatus(c, 2, C.byref(v)) == OK:  # StepComplete or Terminated
            h = 0.2
            s = self.call(inst, f"fmi2DoStep({v.value}, {h}) [advance]", lambda: l.DoStep(c, v.value, h, 1))
            if s == OK:
                inst.time = v.value + h
            return
        for fn in (l.SetupExperiment, l.EnterInitializationMode, l.ExitInitializationMode):
            s = self.probe(inst, lambda: fn(c, 0, 0.0, 0.0, 0, 0.0) if fn is l.SetupExperiment else fn(c))
            if s == OK:
                if fn is l.SetupExperiment:
                    inst.time = 0.0
                return

    def probe(self, inst: Inst, call):
        """`call()` on the way along the normal sequence: what it logs is dropped (probing
        refusals are expected), its status checked and returned."""
        before = len(inst.log.records) if inst.log else 0
        s = call()
        if inst.log:
            del inst.log.records[before:]
        return self.check(None, s, "advance")

    def run(self, first: int, count: int):
        for k in range(first, first + count):
            if self.verbose:
                print(f"sequence {k}")
            try:
                self.run_sequence(k)
            except Failure as e:
                print(f"FAIL seed {self.seed} sequence {k}: {e}\n"
                      f"reproduce: {Path(sys.argv[0]).name} --seed {self.seed} --first {k} --sequences 1 -v", file=sys.stderr)
                return 1
        return 0


def main(argv=None, fuzzer=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sequences", type=int, default=500)
    ap.add_argument("--first", type=int, default=0, help="index of the first sequence")
    ap.add_argument("--calls", type=int, default=60, help="most calls per sequence")
    ap.add_argument("--max-call-seconds", type=float, default=5.0)
    ap.add_argument("-v", "--verbose", action="store_true")
    a = ap.parse_args(argv)
    f = (fuzzer or Fuzzer)(a.seed, a.calls, a.max_call_seconds, a.verbose)
    t0 = time.perf_counter()
    rc = f.run(a.first, a.sequences)
    dt = time.perf_counter() - t0
    print(f"seed {a.seed}: {a.sequences} sequences, {f.stats['calls']} calls in {dt:.1f} s "
          f"({f.stats}); slowest call {f.slowest[0] * 1e3:.1f} ms: {f.slowest[1]}")
    return rc


if __name__ == "__main__":
    sys.exit(main())
