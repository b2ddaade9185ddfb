"""A thin ctypes binding of the FMI 3.0 Co-Simulation C API (`fmi3FunctionTypes.h`), beside the
FMI 2.0 one in fmi.py, for driving the FMI 3.0 units (target/fmu/fmi3/*.fmu) the way no
well-behaved importer would.

Pointer arguments are `c_void_p` (a test passes `None`, a ctypes array or an address); scalar
`fmi3Boolean` arguments are C `bool`. `Instance` offers the same helpers as `fmi.Instance`
(init, step, get_reals, set_reals, all_reals, get/set/free/serialize/deserialize state, ...), so
a hostile case written against those helpers runs against both versions; the raw functions are
`lib.<name without fmi3>`.

FMI 3.0 differences the helpers hide: there is no fmi3SetupExperiment (start and stop time go
to fmi3EnterInitializationMode, so `setup()` only records them), fmi3DoStep has four
out-arguments (kept in `Instance.last_step`), the logger gets no instance name, the simulation
time is the independent variable `time` (read with fmi3GetFloat64), not fmi2GetRealStatus.
"""

from __future__ import annotations

import ctypes as C
import functools
import os
from pathlib import Path

from fmi import NAMES, OK, Log, extracted  # noqa: F401  (re-exported for the cases)
from fmi import CommonCalls, fmu_state_signatures
from fmi import Library as FmiLibrary

VERSION = 3

LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)
INTERMEDIATE_UPDATE = C.CFUNCTYPE(None, C.c_void_p, C.c_double, C.c_bool, C.c_bool, C.c_bool, C.c_bool,
                                  C.c_void_p, C.c_void_p)

P = C.c_void_p
B = C.c_bool
D = C.c_double
Z = C.c_size_t
S = C.c_char_p
U = C.c_uint
I = C.c_int

# The value types of FMI 3.0 and their C element types.
TYPES = {
    "Float32": C.c_float, "Float64": C.c_double, "Int8": C.c_int8, "UInt8": C.c_uint8,
    "Int16": C.c_int16, "UInt16": C.c_uint16, "Int32": C.c_int32, "UInt32": C.c_uint32,
    "Int64": C.c_int64, "UInt64": C.c_uint64, "Boolean": C.c_bool, "String": C.c_char_p,
}

# name: (restype, argtypes), in the order of fmi3Functions.h.
SIGNATURES = {
    "fmi3GetVersion": (S, []),
    "fmi3SetDebugLogging": (I, [P, B, Z, P]),
    "fmi3InstantiateModelExchange": (P, [S, S, S, B, B, P, P]),
    "fmi3InstantiateCoSimulation": (P, [S, S, S, B, B, B, B, P, Z, P, P, P]),
    "fmi3InstantiateScheduledExecution": (P, [S, S, S, B, B, P, P, P, P, P]),
    "fmi3FreeInstance": (None, [P]),
    "fmi3EnterInitializationMode": (I, [P, B, D, D, B, D]),
    "fmi3ExitInitializationMode": (I, [P]),
    "fmi3EnterEventMode": (I, [P]),
    "fmi3Terminate": (I, [P]),
    "fmi3Reset": (I, [P]),
    **{f"fmi3Get{t}": (I, [P, P, Z, P, Z]) for t in TYPES},
    **{f"fmi3Set{t}": (I, [P, P, Z, P, Z]) for t in TYPES},
    "fmi3GetBinary": (I, [P, P, Z, P, P, Z]),
    "fmi3SetBinary": (I, [P, P, Z, P, P, Z]),
    "fmi3GetClock": (I, [P, P, Z, P]),
    "fmi3SetClock": (I, [P, P, Z, P]),
    "fmi3GetNumberOfVariableDependencies": (I, [P, U, P]),
    "fmi3GetVariableDependencies": (I, [P, U, P, P, P, P, Z]),
    **fmu_state_signatures("fmi3", "FMUState", "DeserializeFMUState"),
    "fmi3GetDirectionalDerivative": (I, [P, P, Z, P, Z, P, Z, P, Z]),
    "fmi3GetAdjointDerivative": (I, [P, P, Z, P, Z, P, Z, P, Z]),
    "fmi3EnterConfigurationMode": (I, [P]),
    "fmi3ExitConfigurationMode": (I, [P]),
    "fmi3GetIntervalDecimal": (I, [P, P, Z, P, P]),
    "fmi3GetIntervalFraction": (I, [P, P, Z, P, P, P]),
    "fmi3GetShiftDecimal": (I, [P, P, Z, P]),
    "fmi3GetShiftFraction": (I, [P, P, Z, P, P]),
    "fmi3SetIntervalDecimal": (I, [P, P, Z, P]),
    "fmi3SetIntervalFraction": (I, [P, P, Z, P, P]),
    "fmi3SetShiftDecimal": (I, [P, P, Z, P]),
    "fmi3SetShiftFraction": (I, [P, P, Z, P, P]),
    "fmi3EvaluateDiscreteStates": (I, [P]),
    "fmi3UpdateDiscreteStates": (I, [P, P, P, P, P, P, P]),
    "fmi3EnterContinuousTimeMode": (I, [P]),
    "fmi3CompletedIntegratorStep": (I, [P, B, P, P]),
    "fmi3SetTime": (I, [P, D]),
    "fmi3SetContinuousStates": (I, [P, P, Z]),
    "fmi3GetContinuousStateDerivatives": (I, [P, P, Z]),
    "fmi3GetEventIndicators": (I, [P, P, Z]),
    "fmi3GetContinuousStates": (I, [P, P, Z]),
    "fmi3GetNominalsOfContinuousStates": (I, [P, P, Z]),
    "fmi3GetNumberOfEventIndicators": (I, [P, P]),
    "fmi3GetNumberOfContinuousStates": (I, [P, P]),
    "fmi3EnterStepMode": (I, [P]),
    "fmi3GetOutputDerivatives": (I, [P, P, Z, P, P, Z]),
    "fmi3DoStep": (I, [P, D, D, B, P, P, P, P]),
    "fmi3ActivateModelPartition": (I, [P, U, D]),
}

# Functions a Co-Simulation unit without events, clocks, structural parameters or derivatives
# cannot do, with arguments that would be valid if it could: each must return fmi3Error with a
# message, in every state. (name -> a call taking the raw library and the instance.)
def _unsupported():
    vr = (C.c_uint * 1)(0)
    d = (C.c_double * 4)()
    u = (C.c_uint64 * 4)()
    q = (C.c_int * 4)()
    o = (C.c_int32 * 1)(1)
    b = (C.c_bool * 6)()
    z = C.c_size_t()
    return {
        "EnterEventMode": lambda l, c: l.EnterEventMode(c),
        "EnterStepMode": lambda l, c: l.EnterStepMode(c),
        "EnterConfigurationMode": lambda l, c: l.EnterConfigurationMode(c),
        "ExitConfigurationMode": lambda l, c: l.ExitConfigurationMode(c),
        "EvaluateDiscreteStates": lambda l, c: l.EvaluateDiscreteStates(c),
        "UpdateDiscreteStates": lambda l, c: l.UpdateDiscreteStates(c, C.byref(b, 0), C.byref(b, 1), C.byref(b, 2), C.byref(b, 3), C.byref(b, 4), d),
        "GetDirectionalDerivative": lambda l, c: l.GetDirectionalDerivative(c, vr, 1, vr, 1, d, 1, d, 1),
        "GetAdjointDerivative": lambda l, c: l.GetAdjointDerivative(c, vr, 1, vr, 1, d, 1, d, 1),
        "GetOutputDerivatives": lambda l, c: l.GetOutputDerivatives(c, vr, 1, o, d, 1),
        "GetIntervalDecimal": lambda l, c: l.GetIntervalDecimal(c, vr, 1, d, q),
        "GetIntervalFraction": lambda l, c: l.GetIntervalFraction(c, vr, 1, u, u, q),
        "GetShiftDecimal": lambda l, c: l.GetShiftDecimal(c, vr, 1, d),
        "GetShiftFraction": lambda l, c: l.GetShiftFraction(c, vr, 1, u, u),
        "SetIntervalDecimal": lambda l, c: l.SetIntervalDecimal(c, vr, 1, d),
        "SetIntervalFraction": lambda l, c: l.SetIntervalFraction(c, vr, 1, u, u),
        "SetShiftDecimal": lambda l, c: l.SetShiftDecimal(c, vr, 1, d),
        "SetShiftFraction": lambda l, c: l.SetShiftFraction(c, vr, 1, u, u),
        "EnterContinuousTimeMode": lambda l, c: l.EnterContinuousTimeMode(c),
        "CompletedIntegratorStep": lambda l, c: l.CompletedIntegratorStep(c, True, C.byref(b, 0), C.byref(b, 1)),
        "SetTime": lambda l, c: l.SetTime(c, 0.0),
        "SetContinuousStates": lambda l, c: l.SetContinuousStates(c, d, 1),
        "GetContinuousStateDerivatives": lambda l, c: l.GetContinuousStateDerivatives(c, d, 1),
        "GetEventIndicators": lambda l, c: l.GetEventIndicators(c, d, 1),
        "GetContinuousStates": lambda l, c: l.GetContinuousStates(c, d, 1),
        "GetNominalsOfContinuousStates": lambda l, c: l.GetNominalsOfContinuousStates(c, d, 1),
        "GetNumberOfEventIndicators": lambda l, c: l.GetNumberOfEventIndicators(c, C.byref(z)),
        "GetNumberOfContinuousStates": lambda l, c: l.GetNumberOfContinuousStates(c, C.byref(z)),
        "ActivateModelPartition": lambda l, c: l.ActivateModelPartition(c, 0, 0.0),
    }


UNSUPPORTED = _unsupported()
# FMI 2.0 type name of each FMI 3.0 type used here (the cases speak of "Real" for both).
KIND = {"Float64": "Real", "Int32": "Integer", "Boolean": "Boolean", "String": "String"}


def unpacked(name: str) -> Path:
    """The unzipped FMI 3.0 unit (fmi.extracted: $HOSTILE_FMU_DIR/fmi3/<name>, or target/fmu/fmi3)."""
    return extracted(name, version=3)


def library_path(name: str) -> Path:
    return unpacked(name) / "binaries" / "x86_64-linux" / f"{name}.so"


class Var:
    def __init__(self, e):
        self.name = e.get("name")
        self.valueReference = int(e.get("valueReference"))
        self.causality = e.get("causality", "local")
        self.variability = e.get("variability", "continuous")
        self.type = e.tag  # Float64, Int32, Boolean, String
        self.kind = KIND.get(e.tag, e.tag)
        if e.tag == "String":
            s = e.find("Start")
            self.start = s.get("value") if s is not None else None
        else:
            self.start = e.get("start")


class Description:
    """modelDescription.xml of an FMI 3.0 unit, read with the standard library only. Variables
    are in value-reference order, so that `variables[vr]` is the variable of `vr`; the
    independent variable `time` is the last (its value reference follows the declared ones)."""

    version = 3

    def __init__(self, name: str):
        import xml.etree.ElementTree as ET

        root = ET.parse(unpacked(name) / "modelDescription.xml").getroot()
        assert root.get("fmiVersion") == "3.0", root.get("fmiVersion")
        self.name = name
        self.guid = root.get("instantiationToken")
        self.variables = sorted((Var(e) for e in root.find("ModelVariables")), key=lambda v: v.valueReference)
        assert [v.valueReference for v in self.variables] == list(range(len(self.variables)))
        self.time = next(v for v in self.variables if v.causality == "independent")
        # ModelStructure: the declared direct dependencies of each output.
        self.dependencies = {
            int(e.get("valueReference")): [int(x) for x in (e.get("dependencies") or "").split()]
            for e in root.find("ModelStructure") if e.tag == "Output"}
        self.by_name = {v.name: v for v in self.variables}
        self.vr = {v.name: v.valueReference for v in self.variables}

    def of(self, causality=None, type_=None):
        """Variables by causality and FMI 2.0 kind ("Real", "Integer", "Boolean", "String"),
        as fmi.Description.of, so that a case can ask both versions the same question."""
        return [v for v in self.variables
                if (causality is None or v.causality == causality) and (type_ is None or v.kind == type_)]


@functools.cache
def description(name: str) -> Description:
    return Description(name)


class Library(FmiLibrary):
    """One dlopen of an FMI 3.0 unit's shared library, with typed functions."""

    version = 3
    signatures = SIGNATURES
    default_path = staticmethod(library_path)
    fmu_state = "FMUState"
    deserialize = "DeserializeFMUState"


class Log3(Log):
    """Records fmi3LogMessageCallback calls as (instance name "", status, category, message)."""

    def __call__(self, env, status, category, message):
        self.records.append(("", status, (category or b"").decode(errors="replace"),
                             (message or b"").decode(errors="replace")))


def make_logger(log: Log | None):
    """A C logger that stays alive as long as the returned object does (None: NULL logger)."""
    return LOGGER(log) if log is not None else None


def vr_array(vrs):
    return (C.c_uint * len(vrs))(*vrs)


def array(t: str, values):
    return (TYPES[t] * len(values))(*values)


class StepOut:
    """The four out-arguments of fmi3DoStep, pre-filled with values the FMU must overwrite."""

    def __init__(self):
        self.event = C.c_bool(True)
        self.terminate = C.c_bool(True)
        self.early = C.c_bool(True)
        self.last = C.c_double(float("nan"))

    def refs(self):
        return C.byref(self.event), C.byref(self.terminate), C.byref(self.early), C.byref(self.last)

    def flags(self):
        return self.event.value, self.terminate.value, self.early.value


class Instance(CommonCalls):
    """An FMI 3.0 Co-Simulation instance with the helpers of fmi.Instance; raw statuses, never
    raises except where a helper asserts a precondition (init)."""

    version = 3
    REAL = "Float64"

    def __init__(self, lib: Library, instance_name: str = "inst", logging_on: bool = False, guid=None,
                 log: Log | None = None, resource_location: bytes | None = None):
        self.lib = lib
        self.md = description(lib.name)
        self.log = log if log is not None else Log3()
        self._logger = make_logger(self.log)
        if resource_location is None:
            resource_location = (str(unpacked(lib.name) / "resources") + os.sep).encode()
        self.c = lib.InstantiateCoSimulation(
            instance_name.encode(), (guid if guid is not None else self.md.guid).encode(),
            resource_location, False, logging_on, False, False, None, 0, None, self._logger, None)
        if not self.c:
            raise RuntimeError(f"fmi3InstantiateCoSimulation returned NULL: {self.log}")
        self.time = 0.0
        self._start, self._stop = 0.0, None
        self.last_step = StepOut()

    # --- sequence helpers ---
    def setup(self, start=0.0, stop=None):
        """FMI 3.0 has no setup call: the times are passed by enter()."""
        self._start, self._stop = start, stop
        return OK

    def enter(self, start=None, stop=None):
        start = self._start if start is None else start
        stop = self._stop if stop is None else stop
        return self.lib.EnterInitializationMode(self.c, False, 0.0, start, stop is not None,
                                                0.0 if stop is None else stop)

    def do_step(self, t, h, no_set_prior=True):
        self.last_step = StepOut()
        return self.lib.DoStep(self.c, t, h, no_set_prior, *self.last_step.refs())

    def current_time(self):
        """(status, the instance's time): the independent variable."""
        out = (C.c_double * 1)()
        s = self.lib.GetFloat64(self.c, vr_array([self.md.time.valueReference]), 1, out, 1)
        return s, out[0]

    # --- values ---
    def get_reals(self, names):
        vrs = [self.md.vr[n] for n in names]
        out = (C.c_double * len(vrs))()
        s = self.lib.GetFloat64(self.c, vr_array(vrs), len(vrs), out, len(vrs))
        return s, list(out)

    def set_reals(self, mapping: dict):
        names = list(mapping)
        vrs = [self.md.vr[n] for n in names]
        return self.lib.SetFloat64(self.c, vr_array(vrs), len(vrs), array("Float64", [mapping[n] for n in names]),
                                   len(vrs))

    def set_value(self, var, x):
        """Sets one variable with the setter of its type (x converted to it)."""
        vr = vr_array([var.valueReference])
        if var.type == "String":
            return self.lib.SetString(self.c, vr, 1, (C.c_char_p * 1)(x), 1)
        conv = {"Float64": float, "Int32": int, "Boolean": bool}[var.type]
        return getattr(self.lib, f"Set{var.type}")(self.c, vr, 1, array(var.type, [conv(x)]), 1)

    def all_reals(self):
        """Every Float64 variable's value (time included), for bit-for-bit comparisons."""
        return self.get_reals([v.name for v in self.md.variables if v.type == "Float64"])
