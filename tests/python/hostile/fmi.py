"""A thin ctypes binding of the FMI 2.0 Co-Simulation C API, for driving the packaged FMUs with
arguments no well-behaved master would pass (NULL pointers, wrong GUIDs, bad states, NaN...).

Every function is declared with `c_void_p` for its pointer arguments, so a test can pass `None`
(NULL), a ctypes array or an address. The logger callback records every message, so tests can
check that a refusal was *explained*.

The FMUs are extracted once into a directory named after the FMU file's contents (or the one in
$HOSTILE_FMU_DIR, set by the pytest fixture), so that child processes share one extraction.
"""

from __future__ import annotations

import ctypes as C
import functools
import hashlib
import os
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
FMU_DIR = Path(os.environ.get("HOSTILE_FMU_SOURCE", ROOT / "target" / "fmu"))
NAMES = ("UavPlant", "TrackingController", "UavPlant6Dof", "TrajectoryGenerator")
# For each FMU, another one whose GUIDs and states it must refuse (the 6-DOF plant: the other
# plant, whose variables it shares by name; the trajectory generator: the controller it feeds).
OTHER = {"UavPlant": "TrackingController", "TrackingController": "UavPlant", "UavPlant6Dof": "UavPlant",
         "TrajectoryGenerator": "TrackingController"}


def other_fmu(name: str) -> str:
    return OTHER[name]

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
STATUS_NAMES = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")
CO_SIMULATION = 1

LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p)
ALLOCATE = C.CFUNCTYPE(C.c_void_p, C.c_size_t, C.c_size_t)
FREE = C.CFUNCTYPE(None, C.c_void_p)
STEP_FINISHED = C.CFUNCTYPE(None, C.c_void_p, C.c_int)


class Callbacks(C.Structure):
    _fields_ = [
        ("logger", LOGGER),
        ("allocateMemory", ALLOCATE),
        ("freeMemory", FREE),
        ("stepFinished", STEP_FINISHED),
        ("componentEnvironment", C.c_void_p),
    ]


P = C.c_void_p
I = C.c_int
D = C.c_double
Z = C.c_size_t



def fmu_state_signatures(api: str, state: str, deserialize: str) -> dict:
    """The six FMU-state functions as FMI version `api` spells them (`state`: FMUstate or
    FMUState; `deserialize`: the name of its deserialize function): (restype, argtypes)."""
    return {
        f"{api}Get{state}": (I, [P, P]), f"{api}Set{state}": (I, [P, P]), f"{api}Free{state}": (I, [P, P]),
        f"{api}Serialized{state}Size": (I, [P, P, P]), f"{api}Serialize{state}": (I, [P, P, P, Z]),
        f"{api}{deserialize}": (I, [P, P, Z, P]),
    }


# name: (restype, argtypes)
SIGNATURES = {
    "fmi2GetTypesPlatform": (C.c_char_p, []),
    "fmi2GetVersion": (C.c_char_p, []),
    "fmi2SetDebugLogging": (I, [P, I, Z, P]),
    "fmi2Instantiate": (P, [C.c_char_p, I, C.c_char_p, C.c_char_p, P, I, I]),
    "fmi2FreeInstance": (None, [P]),
    "fmi2SetupExperiment": (I, [P, I, D, D, I, D]),
    **{f"fmi2{f}": (I, [P]) for f in ("EnterInitializationMode", "ExitInitializationMode", "Terminate", "Reset")},
    "fmi2GetReal": (I, [P, P, Z, P]),
    "fmi2GetInteger": (I, [P, P, Z, P]),
    "fmi2GetBoolean": (I, [P, P, Z, P]),
    "fmi2GetString": (I, [P, P, Z, P]),
    "fmi2SetReal": (I, [P, P, Z, P]),
    "fmi2SetInteger": (I, [P, P, Z, P]),
    "fmi2SetBoolean": (I, [P, P, Z, P]),
    "fmi2SetString": (I, [P, P, Z, P]),
    **fmu_state_signatures("fmi2", "FMUstate", "DeSerializeFMUstate"),
    "fmi2GetDirectionalDerivative": (I, [P, P, Z, P, Z, P, P]),
    "fmi2SetRealInputDerivatives": (I, [P, P, Z, P, P]),
    "fmi2GetRealOutputDerivatives": (I, [P, P, Z, P, P]),
    "fmi2DoStep": (I, [P, D, D, I]),
    "fmi2CancelStep": (I, [P]),
    "fmi2GetStatus": (I, [P, I, P]),
    "fmi2GetRealStatus": (I, [P, I, P]),
    "fmi2GetIntegerStatus": (I, [P, I, P]),
    "fmi2GetBooleanStatus": (I, [P, I, P]),
    "fmi2GetStringStatus": (I, [P, I, P]),
}


def fmu_path(name: str, version: int = 2) -> Path:
    return FMU_DIR / f"{name}.fmu" if version == 2 else FMU_DIR / "fmi3" / f"{name}.fmu"


def extracted(name: str, version: int = 2) -> Path:
    """The directory the FMU (of FMI `version`) is unzipped into (shared by processes, created
    atomically); the FMI 3.0 units under fmi3/."""
    sub = name if version == 2 else f"fmi3/{name}"
    base = os.environ.get("HOSTILE_FMU_DIR")
    if base:
        d = Path(base) / sub
        if d.is_dir():
            return d
    data = fmu_path(name, version).read_bytes()
    digest = hashlib.sha256(data).hexdigest()[:16]
    d = Path(tempfile.gettempdir()) / f"uav-track-fmu-hostile-{digest}" / name
    if not d.is_dir():
        d.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(dir=d.parent))
        with zipfile.ZipFile(fmu_path(name, version)) as z:
            z.extractall(tmp)
        try:
            os.rename(tmp, d)
        except OSError:  # another process won
            pass
    return d


def library_path(name: str) -> Path:
    return extracted(name) / "binaries" / "linux64" / f"{name}.so"


class Var:
    def __init__(self, e, vr_type):
        self.name = e.get("name")
        self.valueReference = int(e.get("valueReference"))
        self.causality = e.get("causality", "local")
        self.variability = e.get("variability", "continuous")
        self.type = vr_type
        self.kind = vr_type  # the FMI 2.0 type name (fmi3.Var maps Float64 to Real, ...)
        t = e.find(vr_type)
        self.start = t.get("start") if t is not None else None


class Description:
    """What the tests need from modelDescription.xml (stdlib XML only, so that the fuzzer runs
    under valgrind without importing fmpy, lxml, numpy)."""

    version = 2

    def __init__(self, name: str):
        import xml.etree.ElementTree as ET

        root = ET.parse(extracted(name) / "modelDescription.xml").getroot()
        self.name = name
        self.guid = root.get("guid")
        self.variables = []
        for e in root.find("ModelVariables"):
            t = next(iter(e)).tag
            self.variables.append(Var(e, t))
        self.by_name = {v.name: v for v in self.variables}
        self.vr = {v.name: v.valueReference for v in self.variables}

    def of(self, causality=None, type_=None):
        return [
            v
            for v in self.variables
            if (causality is None or v.causality == causality)
            and (type_ is None or v.type == type_)
        ]


@functools.cache
def description(name: str) -> Description:
    return Description(name)


class Library:
    """One dlopen of an FMU's shared library, with typed functions."""

    version = 2
    # What fmi3.Library changes: the C signatures and where the library is in the archive.
    signatures = SIGNATURES
    default_path = staticmethod(library_path)
    fmu_state = "FMUstate"
    deserialize = "DeSerializeFMUstate"

    def __init__(self, name: str, path: Path | None = None):
        self.name = name
        self.path = str(path or self.default_path(name))
        self.dll = C.CDLL(self.path, mode=os.RTLD_NOW | os.RTLD_LOCAL)
        for fn, (res, args) in self.signatures.items():
            f = getattr(self.dll, fn)
            f.restype = res
            f.argtypes = args
            setattr(self, fn[4:], f)

    def close(self):
        import _ctypes

        _ctypes.dlclose(self.dll._handle)
        self.dll = None


class Log:
    """Records logger calls: (instance name, status, category, message)."""

    def __init__(self):
        self.records: list[tuple[str, int, str, str]] = []

    def __call__(self, env, name, status, category, fmt, arg):
        assert fmt == b"%s", f"logger called with format {fmt!r}, expected '%s'"
        self.records.append(
            (
                (name or b"").decode(errors="replace"),
                status,
                (category or b"").decode(errors="replace"),
                (arg or b"").decode(errors="replace"),
            )
        )

    def clear(self):
        self.records.clear()

    def messages(self):
        return [r[3] for r in self.records]

    def errors(self):
        return [r[3] for r in self.records if r[1] >= ERROR]

    def last(self):
        return self.records[-1][3] if self.records else ""

    def __str__(self):
        return "\n".join(f"[{STATUS_NAMES[s] if 0 <= s < 6 else s}] {n} {c}: {m}" for n, s, c, m in self.records)


def make_callbacks(log: Log | None = None, logger=True):
    """A callback struct that stays alive as long as the returned tuple does."""
    cb = Callbacks()
    keep = []
    if logger and log is not None:
        f = LOGGER(log)
        keep.append(f)
        cb.logger = f
    # NULL allocateMemory/freeMemory: canNotUseMemoryManagementFunctions = true.
    cb.componentEnvironment = None
    return cb, keep


def vr_array(vrs):
    return (C.c_uint * len(vrs))(*vrs)


def real_array(values):
    return (C.c_double * len(values))(*values)


class CommonCalls:
    """The calls of an instance (`self.lib`, `self.c`) that both versions have, shared by
    fmi.Instance and fmi3.Instance: the call sequence around the version's own `setup`, `enter`
    and `do_step`, reading one Real, and the FMU-state calls, spelled as its library's FMI version
    spells them (`Library.fmu_state`, `Library.deserialize`)."""

    # --- sequence helpers ---
    def exit(self):
        return self.lib.ExitInitializationMode(self.c)

    def init(self, params: dict | None = None, start=0.0, stop=None):
        s = [self.setup(start, stop)]
        if params:
            s.append(self.set_reals(params))
        s += [self.enter(), self.exit()]
        assert all(x == OK for x in s), f"initialization failed {s}: {self.log}"
        self.time = start
        return OK

    def step(self, h, t=None):
        t = self.time if t is None else t
        s = self.do_step(t, h)
        if s == OK:
            self.time = t + h
        return s

    def reset(self):
        return self.lib.Reset(self.c)

    def terminate(self):
        return self.lib.Terminate(self.c)

    def free(self):
        if self.c:
            self.lib.FreeInstance(self.c)
            self.c = None

    def get(self, name):
        s, v = self.get_reals([name])
        assert s == OK, f"fmi{self.version}Get{self.REAL}({name}) = {s}: {self.log}"
        return v[0]

    # --- FMU state ---

    def _state_fn(self, pattern: str):
        return getattr(self.lib, pattern.format(self.lib.fmu_state))

    def get_state(self, existing=None):
        st = C.c_void_p(existing)
        s = self._state_fn("Get{}")(self.c, C.byref(st))
        return s, st.value

    def set_state(self, st):
        return self._state_fn("Set{}")(self.c, st)

    def free_state(self, st):
        p = C.c_void_p(st)
        return self._state_fn("Free{}")(self.c, C.byref(p))

    def state_size(self, st):
        size = C.c_size_t()
        s = self._state_fn("Serialized{}Size")(self.c, st, C.byref(size))
        return s, size.value

    def serialize_into(self, st, buf, size):
        return self._state_fn("Serialize{}")(self.c, st, buf, size)

    def serialize(self, st) -> tuple[int, bytes]:
        s, n = self.state_size(st)
        if s != OK:
            return s, b""
        buf = C.create_string_buffer(n)
        s = self.serialize_into(st, buf, n)
        return s, buf.raw

    def deserialize_at(self, address, size):
        st = C.c_void_p()
        s = getattr(self.lib, self.lib.deserialize)(self.c, address, size, C.byref(st))
        return s, st.value

    def deserialize(self, blob: bytes):
        """Deserializes from an exactly-sized heap copy, so reading past its end is caught by
        valgrind (and usually by nothing else: test also with guard bytes)."""
        buf = (C.c_char * len(blob)).from_buffer_copy(blob) if blob else None
        return self.deserialize_at(buf, len(blob))


class Instance(CommonCalls):
    """An instance of one FMU, with helpers that return the raw status (never raise). fmi3.Instance
    has the same helpers, so that a case written with them runs against both versions."""

    version = 2
    REAL = "Real"

    def __init__(self, lib: Library, instance_name: str = "inst", logging_on: int = 0, guid=None,
                 log: Log | None = None, resource_location: bytes | None = None):
        self.lib = lib
        self.md = description(lib.name)
        self.log = log if log is not None else Log()
        self.callbacks, self._keep = make_callbacks(self.log)
        if resource_location is None:
            resource_location = (extracted(lib.name) / "resources").as_uri().encode()
        self.c = lib.Instantiate(
            instance_name.encode(),
            CO_SIMULATION,
            (guid if guid is not None else self.md.guid).encode(),
            resource_location,
            C.byref(self.callbacks),
            0,
            logging_on,
        )
        if not self.c:
            raise RuntimeError(f"fmi2Instantiate returned NULL: {self.log}")
        self.time = 0.0

    # --- sequence helpers ---
    def setup(self, start=0.0, stop=None):
        return self.lib.SetupExperiment(self.c, 0, 0.0, start, 0 if stop is None else 1, stop or 0.0)

    def enter(self):
        return self.lib.EnterInitializationMode(self.c)

    def do_step(self, t, h, no_set_prior=True):
        return self.lib.DoStep(self.c, t, h, int(no_set_prior))

    def current_time(self):
        """(status, the instance's time): fmi2GetRealStatus(fmi2LastSuccessfulTime)."""
        v = C.c_double()
        s = self.lib.GetRealStatus(self.c, 2, C.byref(v))
        return s, v.value

    # --- values ---
    def get_reals(self, names):
        vrs = [self.md.vr[n] for n in names]
        out = (C.c_double * len(vrs))()
        s = self.lib.GetReal(self.c, vr_array(vrs), len(vrs), out)
        return s, list(out)

    def set_reals(self, mapping: dict):
        names = list(mapping)
        vrs = [self.md.vr[n] for n in names]
        return self.lib.SetReal(self.c, vr_array(vrs), len(vrs), real_array([mapping[n] for n in names]))

    def set_value(self, var, x):
        """Sets one variable with the setter of its type (x converted to it)."""
        vr = vr_array([var.valueReference])
        if var.type == "Real":
            return self.lib.SetReal(self.c, vr, 1, real_array([x]))
        if var.type == "String":
            return self.lib.SetString(self.c, vr, 1, (C.c_char_p * 1)(x))
        fn = self.lib.SetInteger if var.type == "Integer" else self.lib.SetBoolean
        return fn(self.c, vr, 1, (C.c_int * 1)(int(x)))

    def all_reals(self):
        """Every Real variable's value (for bit-for-bit comparisons); raw status too."""
        names = [v.name for v in self.md.of(type_="Real")]
        return self.get_reals(names)



def fail(msg):
    print("FAIL:", msg, file=sys.stderr)
    sys.exit(1)


def paper_plant_params():
    return {"environment.windEast": 3.0}


PLANT_TO_CTRL = {f"{g}.{a}": f"{g}.{a}" for g in ("position", "velocity", "wind") for a in ("north", "east", "down")}
CTRL_TO_PLANT = {f"command.{a}": f"command.{a}" for a in ("airspeed", "course", "altitude")}


def exchange_step(plant: Instance, ctrl: Instance, h: float, p2c=PLANT_TO_CTRL, c2p=CTRL_TO_PLANT):
    """One Gauss-Seidel step: plant outputs -> controller, controller steps, commands -> plant,
    plant steps. Returns (plant status, controller status)."""
    s, v = plant.get_reals(list(p2c))
    assert s == OK, plant.log
    assert ctrl.set_reals(dict(zip(p2c.values(), v))) == OK, ctrl.log
    sc = ctrl.step(h)
    s, v = ctrl.get_reals(list(c2p))
    assert s == OK, ctrl.log
    assert plant.set_reals(dict(zip(c2p.values(), v))) == OK, plant.log
    sp = plant.step(h)
    return sp, sc
