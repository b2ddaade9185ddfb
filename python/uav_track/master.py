"""A small FMI 2.0 Co-Simulation master for UavPlant.fmu and TrackingController.fmu, on fmpy.

Two layers:

* :class:`Slave` wraps one ``fmpy.fmi2.FMU2Slave`` instance: variables are set and read by name
  (value references and types are looked up once in the model description), the FMU's log
  messages are kept per instance in :attr:`Slave.log`, and the FMI calls keep their FMI names
  (``instantiate``, ``setup_experiment``, ``enter_initialization_mode``, ...). FMI calls that
  fail raise fmpy's ``FMICallException`` unchanged (its ``status`` is the FMI status).

* :func:`connect_by_name` runs a plant and a controller FMU together, connected by matching
  variable names (the contract of ``docs/interface.md``): plant ``position.*``, ``velocity.*``,
  ``wind.*`` outputs feed the controller inputs of the same names, and controller ``command.*``
  outputs feed the plant inputs of the same names. Another plant with other names is connected
  through ``name_map``.

Example::

    from uav_track.master import connect_by_name

    result = connect_by_name("target/fmu/UavPlant.fmu", "target/fmu/TrackingController.fmu",
                             step=0.2, duration=300.0,
                             plant_start={"environment.windEast": 3.0})
    print(result.time[-1], result.controller["error.tracking"][-1])
"""

from __future__ import annotations

import itertools
import math
import os
import shutil
from ctypes import byref
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2LastSuccessfulTime,
)

__all__ = [
    "FMICallException",
    "LogMessage",
    "Slave",
    "Connection",
    "CoSimulationResult",
    "CoSimulationError",
    "connect_by_name",
    "inclined_orbit",
    "wind_vector",
    "CONNECTED_PREFIXES",
]

#: Status names of FMI 2.0, indexed by ``fmi2Status``.
STATUS_NAMES = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")

#: Controller input prefixes fed from the plant; controller output prefix fed to the plant.
CONNECTED_PREFIXES = ("position.", "velocity.", "wind.")
COMMAND_PREFIX = "command."


@dataclass(frozen=True)
class LogMessage:
    """One message an FMU passed to the logger callback."""

    instance: str
    status: int
    category: str
    message: str

    @property
    def status_name(self) -> str:
        return STATUS_NAMES[self.status] if 0 <= self.status < len(STATUS_NAMES) else str(self.status)

    def __str__(self) -> str:
        return f"[{self.status_name}] {self.instance} ({self.category}): {self.message}"


# ---- logging -------------------------------------------------------------------------------
#
# FMUs call the logger with a printf format and variadic arguments, which ctypes cannot receive.
# fmpy's native proxy (fmpy.logging.addLoggerProxy) formats the message and forwards it to a
# Python function, but it keeps ONE Python function for the whole process: the last one
# registered. So this module registers a single dispatcher and routes each message by the
# componentEnvironment pointer, which the FMU hands back unchanged: each Slave passes its own id.
# Caveat: fmpy.simulate_fmu(..., logger=f) registers f in the same place, after which messages
# of Slaves created earlier go to f; Slaves created afterwards register the dispatcher again.

_sinks: dict[int, list[LogMessage]] = {}
_ids = itertools.count(1)


def _decode(b: bytes | None) -> str:
    return b.decode("utf-8", "replace") if b is not None else ""


def _dispatch(environment, instance_name, status, category, message) -> None:
    record = LogMessage(_decode(instance_name), int(status), _decode(category), _decode(message))
    sink = _sinks.get(environment or 0)
    if sink is not None:
        sink.append(record)
    else:
        # Instances created by other masters in this process (e.g. fmpy.simulate_fmu, whose
        # default logger goes through the same native proxy): print as fmpy does.
        print(f"[{record.status_name.upper()}] {record.message}")


_logger = fmi2CallbackLoggerTYPE(_dispatch)
_allocate = fmi2CallbackAllocateMemoryTYPE(calloc)
_free = fmi2CallbackFreeMemoryTYPE(free)


def _callbacks(environment: int) -> fmi2CallbackFunctions:
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _logger
    callbacks.allocateMemory = _allocate
    callbacks.freeMemory = _free
    callbacks.componentEnvironment = environment
    try:
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(callbacks))
    except Exception:  # pragma: no cover - the proxy ships with fmpy's binary wheels
        pass  # messages then arrive unformatted ("%s"), but still arrive
    return callbacks


# ---- FMUs that run Python inside this interpreter -------------------------------------------
#
# A PythonFMU FMU (generationTool "PythonFMU ...") loaded by fmpy runs its slave module in THIS
# interpreter. PythonFMU 0.7.0's fmi2Instantiate releases one reference it does not own: its
# findClass takes the slave module's __dict__ from PyModule_GetDict (a borrowed reference) and
# Py_DECREFs it. Each instantiation so takes one reference from the module's globals; once they
# reach zero the dict is freed while the module still points at it, and the next full garbage
# collection -- wherever it happens to run, e.g. while a later flight records its signals --
# dies with SIGSEGV (tests/python/test_failing_flight.py reproduces it). The guard below counts
# the module dict's references across fmi2Instantiate (after a collection on both sides) and
# gives back exactly what was taken, so it is a no-op for a PythonFMU without the bug.


class _PythonFmuGuard:
    """Context manager around ``fmi2Instantiate`` of a PythonFMU FMU (no-op for other FMUs)."""

    def __init__(self, unzipdir: str, model_description) -> None:
        self.globals = None
        if not (model_description.generationTool or "").startswith("PythonFMU"):
            return
        resources = os.path.join(unzipdir, "resources")
        try:
            with open(os.path.join(resources, "slavemodule.txt"), encoding="utf-8") as f:
                module_name = f.readline().strip()
            import importlib
            import sys

            if resources not in sys.path:
                sys.path.insert(0, resources)  # what PythonFMU's instantiate does first
            self.globals = vars(importlib.import_module(module_name))
        except Exception:  # noqa: BLE001 - PythonFMU itself will report why it cannot load
            self.globals = None

    def __enter__(self) -> "_PythonFmuGuard":
        import gc
        import sys

        # Collections on both sides: instantiation re-executes the slave module's code, whose
        # transient classes hold the globals until collected.
        if self.globals is not None:
            gc.collect()
            self.before = sys.getrefcount(self.globals)
        return self

    def __exit__(self, *exc) -> None:
        if self.globals is None:
            return
        import ctypes
        import gc
        import sys

        gc.collect()
        for _ in range(self.before - sys.getrefcount(self.globals)):
            ctypes.pythonapi.Py_IncRef(ctypes.py_object(self.globals))


# ---- one FMU instance ----------------------------------------------------------------------

_TYPES = ("Real", "Integer", "Boolean", "String")


class Slave:
    """One co-simulation instance of an FMI 2.0 FMU, addressed by variable names.

    Parameters:
        path:           the ``.fmu`` file, or a folder it was already extracted to (used in
                        place and kept by :meth:`close`: a campaign worker extracts once)
        instance_name:  FMI instance name (default: the model identifier)
        guid:           GUID passed to ``fmi2Instantiate`` (default: the model description's;
                        pass another one to test the FMU's GUID check)
        fmi_call_logger: optional ``callable(str)`` that receives every FMI call (fmpy feature)

    The FMU is extracted to a temporary folder, removed again by :meth:`close`. Use as a
    context manager, or call :meth:`close` when done. :meth:`instantiate` must be called before
    any other FMI function.
    """

    def __init__(
        self,
        path: str,
        instance_name: str | None = None,
        *,
        guid: str | None = None,
        fmi_call_logger: Callable[[str], None] | None = None,
    ) -> None:
        self.path = str(path)
        self.model_description = read_model_description(self.path)
        if self.model_description.coSimulation is None:
            raise ValueError(f"{self.path} is not a Co-Simulation FMU")
        if self.model_description.fmiVersion != "2.0":
            raise ValueError(f"{self.path} is FMI {self.model_description.fmiVersion}, not 2.0")
        self.model_identifier = self.model_description.coSimulation.modelIdentifier
        self.instance_name = instance_name or self.model_identifier
        #: name -> fmpy ``ScalarVariable``
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        #: Messages the FMU logged, oldest first.
        self.log: list[LogMessage] = []
        #: The communication point the master is at (updated by :meth:`do_step`).
        self.time = 0.0
        self._id = next(_ids)
        self._callbacks = _callbacks(self._id)
        self._owns_unzipdir = not os.path.isdir(self.path)
        self._unzipdir = extract(self.path) if self._owns_unzipdir else self.path
        self.fmu = FMU2Slave(
            guid=guid or self.model_description.guid,
            unzipDirectory=self._unzipdir,
            modelIdentifier=self.model_identifier,
            instanceName=self.instance_name,
            fmiCallLogger=fmi_call_logger,
        )
        self._instantiated = False
        self._closed = False
        _sinks[self._id] = self.log

    # -- variables --

    def variable(self, name: str):
        """The model description entry of ``name`` (KeyError naming the FMU if unknown)."""
        try:
            return self.variables[name]
        except KeyError:
            raise KeyError(f"{self.model_identifier} has no variable {name!r}") from None

    def vr(self, name: str) -> int:
        """Value reference of ``name``."""
        return self.variable(name).valueReference

    def type_of(self, name: str) -> str:
        """``'Real'``, ``'Integer'``, ``'Boolean'`` or ``'String'``."""
        t = self.variable(name).type
        if t not in _TYPES:
            raise TypeError(f"{name} is of type {t}, which this master does not handle")
        return t

    def names(self, causality: str | Iterable[str] | None = None) -> list[str]:
        """Variable names in model-description order, optionally of the given causality(ies)."""
        if causality is None:
            return list(self.variables)
        wanted = {causality} if isinstance(causality, str) else set(causality)
        return [n for n, v in self.variables.items() if v.causality in wanted]

    def _grouped(self, names: Sequence[str]) -> dict[str, list[tuple[int, str]]]:
        groups: dict[str, list[tuple[int, str]]] = {}
        for position, name in enumerate(names):
            groups.setdefault(self.type_of(name), []).append((position, name))
        return groups

    def set(self, name: str, value: Any) -> None:
        """Sets one variable (``fmi2SetReal``/``Integer``/``Boolean``/``String`` by its type)."""
        self.set_many({name: value})

    def set_many(self, values: Mapping[str, Any]) -> None:
        """Sets several variables, one FMI call per base type (each call is all or nothing)."""
        names = list(values)
        for kind, entries in self._grouped(names).items():
            vrs = [self.vr(n) for _, n in entries]
            if kind == "Real":
                self.fmu.setReal(vrs, [float(values[n]) for _, n in entries])
            elif kind == "Integer":
                self.fmu.setInteger(vrs, [int(values[n]) for _, n in entries])
            elif kind == "String":
                self.fmu.setString(vrs, [str(values[n]) for _, n in entries])
            else:
                self.fmu.setBoolean(vrs, [1 if values[n] else 0 for _, n in entries])

    def get(self, name: str) -> float | int | bool:
        """Reads one variable."""
        return self.get_many([name])[0]

    def get_many(self, names: Sequence[str]) -> list:
        """Reads several variables, in the order given (one FMI call per base type)."""
        out: list = [None] * len(names)
        for kind, entries in self._grouped(names).items():
            vrs = [self.vr(n) for _, n in entries]
            if kind == "Real":
                got = self.fmu.getReal(vrs)
            elif kind == "Integer":
                got = self.fmu.getInteger(vrs)
            elif kind == "String":
                got = [b.decode("utf-8", "replace") if isinstance(b, bytes) else b for b in self.fmu.getString(vrs)]
            else:
                got = [bool(b) for b in self.fmu.getBoolean(vrs)]
            for (position, _), value in zip(entries, got):
                out[position] = value
        return out

    def get_dict(self, names: Sequence[str]) -> dict[str, Any]:
        """Reads several variables into a name -> value dict."""
        return dict(zip(names, self.get_many(names)))

    # -- the FMI life cycle --

    def instantiate(self, logging_on: bool = False) -> None:
        """``fmi2Instantiate`` as Co-Simulation; raises if the FMU returns NULL (see :attr:`log`)."""
        with _PythonFmuGuard(self._unzipdir, self.model_description):
            self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)
        self._instantiated = True

    def setup_experiment(
        self, start_time: float = 0.0, stop_time: float | None = None, tolerance: float | None = None
    ) -> None:
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start_time, stopTime=stop_time)
        self.time = float(start_time)

    def enter_initialization_mode(self) -> None:
        self.fmu.enterInitializationMode()

    def exit_initialization_mode(self) -> None:
        self.fmu.exitInitializationMode()

    def initialize(
        self,
        start_values: Mapping[str, Any] | None = None,
        start_time: float = 0.0,
        stop_time: float | None = None,
        init_values: Mapping[str, Any] | None = None,
    ) -> None:
        """Instantiates if needed, then ``fmi2SetupExperiment``, sets ``start_values``, enters
        initialization mode, sets ``init_values`` and exits initialization mode."""
        if not self._instantiated:
            self.instantiate()
        self.setup_experiment(start_time, stop_time)
        if start_values:
            self.set_many(start_values)
        self.enter_initialization_mode()
        if init_values:
            self.set_many(init_values)
        self.exit_initialization_mode()

    def do_step(self, current_time: float, step: float) -> None:
        """``fmi2DoStep(current_time, step)``; on success :attr:`time` becomes the new point."""
        self.fmu.doStep(currentCommunicationPoint=current_time, communicationStepSize=step)
        self.time = current_time + step

    def step(self, step: float) -> None:
        """One communication step from :attr:`time`."""
        self.do_step(self.time, step)

    def terminate(self) -> None:
        self.fmu.terminate()

    def reset(self) -> None:
        self.fmu.reset()

    # -- FMU state --

    def get_state(self):
        return self.fmu.getFMUstate()

    def set_state(self, state, time: float | None = None) -> None:
        """``fmi2SetFMUstate``; :attr:`time` becomes ``time`` if given, else the restored
        state's time as the FMU reports it (``fmi2GetRealStatus(fmi2LastSuccessfulTime)``)."""
        self.fmu.setFMUstate(state)
        if time is not None:
            self.time = float(time)
            return
        try:
            self.time = self.fmu.getRealStatus(fmi2LastSuccessfulTime)
        except FMICallException:
            pass  # the FMU does not know (e.g. a state taken before initialization)

    def free_state(self, state) -> None:
        self.fmu.freeFMUstate(state)

    def serialize_state(self, state) -> bytes:
        return self.fmu.serializeFMUstate(state)

    def deserialize_state(self, blob: bytes):
        return self.fmu.deSerializeFMUstate(blob)

    # -- messages --

    def messages(self, min_status: int = 0) -> list[str]:
        """Logged message texts with at least the given status (3 = fmi2Error)."""
        return [m.message for m in self.log if m.status >= min_status]

    def errors(self) -> list[str]:
        """Messages logged with fmi2Error or fmi2Fatal."""
        return self.messages(min_status=3)

    # -- clean-up --

    def free(self) -> None:
        """``fmi2FreeInstance`` (when instantiated) and unloading of the library."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._instantiated and self.fmu.component:
                self.fmu.freeInstance()
            else:
                self.fmu.freeLibrary()
        finally:
            _sinks.pop(self._id, None)
            if self._owns_unzipdir:
                shutil.rmtree(self._unzipdir, ignore_errors=True)

    def close(self) -> None:
        """Terminates when possible (errors ignored), then :meth:`free`."""
        if self._closed:
            return
        if self._instantiated and self.fmu.component:
            try:
                self.fmu.terminate()
            except FMICallException:
                pass  # e.g. not initialized, or in the error state: freeing is still allowed
        self.free()

    def __enter__(self) -> "Slave":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"Slave({self.model_identifier!r}, instance={self.instance_name!r}, t={self.time})"


# ---- recording -----------------------------------------------------------------------------


class _Recorder:
    """Samples the given variables of a slave into growing lists, one row per call."""

    def __init__(self, slave: Slave, names: Sequence[str]) -> None:
        self.slave = slave
        self.names = list(names)
        self.rows: list[list] = []

    def sample(self) -> None:
        self.rows.append(self.slave.get_many(self.names))

    def arrays(self) -> dict[str, np.ndarray]:
        columns = list(zip(*self.rows)) if self.rows else [() for _ in self.names]
        out = {}
        for name, column in zip(self.names, columns):
            dtype = {"Real": float, "Integer": np.int64, "Boolean": bool, "String": object}[self.slave.type_of(name)]
            out[name] = np.asarray(column, dtype=dtype)
        return out


def _signals(slave: Slave) -> list[str]:
    """Every time-varying variable of a slave: inputs, outputs and locals of a supported type."""
    return [
        n
        for n in slave.names(("input", "output", "local"))
        if slave.variables[n].type in _TYPES
    ]


# ---- two FMUs connected by name ------------------------------------------------------------


@dataclass(frozen=True)
class Connection:
    """``source`` output of one FMU drives ``target`` input of the other."""

    source_fmu: str
    source: str
    target_fmu: str
    target: str

    def __str__(self) -> str:
        return f"{self.source_fmu}.{self.source} -> {self.target_fmu}.{self.target}"


@dataclass
class CoSimulationResult:
    """Every signal of both FMUs, one row per communication point (``time[0]`` = start)."""

    time: np.ndarray
    plant: dict[str, np.ndarray]
    controller: dict[str, np.ndarray]
    connections: list[Connection]
    #: Controller inputs no plant output drives (they keep their start values).
    unconnected: list[str] = field(default_factory=list)
    plant_log: list[LogMessage] = field(default_factory=list)
    controller_log: list[LogMessage] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.time)


class CoSimulationError(RuntimeError):
    """An FMI call failed during :func:`connect_by_name`; carries the time and both FMUs' logs."""

    def __init__(self, message: str, time: float, plant_log: list[LogMessage], controller_log: list[LogMessage]):
        details = [str(m) for m in plant_log + controller_log if m.status >= 2]
        super().__init__(message + (": " + "; ".join(details) if details else ""))
        self.time = time
        self.plant_log = plant_log
        self.controller_log = controller_log


def _connections(
    plant: Slave, controller: Slave, name_map: Mapping[str, str]
) -> tuple[list[tuple[str, str]], list[tuple[str, str]], list[str]]:
    """(plant output -> controller input), (controller output -> plant input), unconnected."""
    for ours, theirs in name_map.items():
        if theirs not in plant.variables:
            raise KeyError(f"name_map maps {ours!r} to {theirs!r}, which {plant.model_identifier} does not have")
    to_controller, to_plant, unconnected = [], [], []
    for name in controller.names("input"):
        if not name.startswith(CONNECTED_PREFIXES):
            continue
        source = name_map.get(name, name)
        v = plant.variables.get(source)
        if v is not None and v.causality == "output":
            to_controller.append((source, name))
        else:
            unconnected.append(name)
    for name in controller.names("output"):
        if not name.startswith(COMMAND_PREFIX):
            continue
        target = name_map.get(name, name)
        v = plant.variables.get(target)
        if v is not None and v.causality == "input":
            to_plant.append((name, target))
    if not to_plant:
        raise ValueError(f"no controller command.* output matches an input of {plant.model_identifier}")
    if not to_controller:
        raise ValueError(f"no output of {plant.model_identifier} matches a controller input")
    return to_controller, to_plant, unconnected


def connect_by_name(
    plant_path: str | Slave,
    controller_path: str | Slave,
    step: float = 0.2,
    duration: float = 300.0,
    plant_start: Mapping[str, Any] | None = None,
    controller_start: Mapping[str, Any] | None = None,
    name_map: Mapping[str, str] | None = None,
    start_time: float = 0.0,
    progress: Callable[[float], None] | None = None,
    plant_signals: Sequence[str] | None = None,
    controller_signals: Sequence[str] | None = None,
) -> CoSimulationResult:
    """Co-simulates a plant and a controller FMU connected by matching variable names.

    Parameters:
        plant_path, controller_path: the two ``.fmu`` files
        step:      communication step size h (s)
        duration:  simulated time (s); ``round(duration / step)`` steps are taken
        plant_start, controller_start: start values (name -> value) set before initialization,
                   e.g. ``{"environment.windEast": 3.0}``
        name_map:  controller-side name -> plant-side name, for plants whose variables are
                   not named as in ``docs/interface.md`` (e.g. ``{"position.north": "x"}``);
                   names not in the map are matched as they are
        start_time: time of the first communication point
        progress:  called with the simulated time about once per 1 % of the run (for a
                   progress line in long runs)
        plant_signals, controller_signals: the variables to record (default: every input,
                   output and local); fewer make long campaigns faster

    Either FMU may be given as a :class:`Slave` instead of a path: it is then reused (after
    ``fmi2Reset`` if it was instantiated before, its log cleared) and left instantiated, for
    the caller to free -- a campaign worker keeps its instances between runs this way.

    Initialization: the plant is initialized first; its outputs are set on the controller's
    inputs in the controller's initialization mode (so the controller starts from the measured
    state), and the controller's initial commands are set on the plant.

    Each communication step t -> t+h (Gauss-Seidel, controller first): the controller, whose
    inputs hold the plant outputs at t, steps t -> t+h; its ``command.*`` outputs are set on the
    plant, which steps t -> t+h; then the plant outputs at t+h are set on the controller inputs
    and both FMUs' signals (inputs, outputs, locals) are recorded. So in every row the
    controller inputs equal the plant outputs of the same time, and the plant's ``command.*``
    inputs are the commands it flew during the step that ended there.

    Returns a :class:`CoSimulationResult`; raises :class:`CoSimulationError` if an FMI call
    fails (both FMUs are freed in any case).
    """
    if not (step > 0 and np.isfinite(step)):
        raise ValueError(f"step must be finite and > 0, got {step}")
    n_steps = int(round(duration / step))
    if n_steps < 0:
        raise ValueError(f"duration must be >= 0, got {duration}")
    stop_time = start_time + n_steps * step

    owned = [not isinstance(p, Slave) for p in (plant_path, controller_path)]
    plant = plant_path if isinstance(plant_path, Slave) else Slave(plant_path, "plant")
    controller = controller_path if isinstance(controller_path, Slave) else Slave(controller_path, "controller")
    t = start_time
    try:
        to_controller, to_plant, unconnected = _connections(plant, controller, dict(name_map or {}))
        sources = [s for s, _ in to_controller]
        commands = [c for c, _ in to_plant]

        def measured() -> dict[str, Any]:
            return {target: value for (_, target), value in zip(to_controller, plant.get_many(sources))}

        def commanded() -> dict[str, Any]:
            return {target: value for (_, target), value in zip(to_plant, controller.get_many(commands))}

        try:
            for reused in (plant, controller):
                if reused._instantiated:
                    reused.reset()
                    del reused.log[:]
            plant.initialize(plant_start, start_time, stop_time)
            if not controller._instantiated:
                controller.instantiate()
            controller.setup_experiment(start_time, stop_time)
            if controller_start:
                controller.set_many(controller_start)
            controller.enter_initialization_mode()
            controller.set_many(measured())
            controller.exit_initialization_mode()
            plant.set_many(commanded())

            plant_rec = _Recorder(plant, _signals(plant) if plant_signals is None else plant_signals)
            controller_rec = _Recorder(controller, _signals(controller) if controller_signals is None else controller_signals)
            times = [t]
            plant_rec.sample()
            controller_rec.sample()
            for k in range(n_steps):
                controller.do_step(t, step)
                plant.set_many(commanded())
                plant.do_step(t, step)
                # The FMUs' own clocks advance by t + step; the master's does the same, so the
                # communication points stay exactly contiguous. Recorded times are exact.
                t = t + step
                controller.set_many(measured())
                times.append(start_time + (k + 1) * step)
                plant_rec.sample()
                controller_rec.sample()
                if progress is not None and (k + 1) % max(1, n_steps // 100) == 0:
                    progress(t)
            plant.terminate()
            controller.terminate()
        except FMICallException as e:
            raise CoSimulationError(
                f"{e} at t = {t} s", t, list(plant.log), list(controller.log)
            ) from e

        return CoSimulationResult(
            time=np.asarray(times),
            plant=plant_rec.arrays(),
            controller=controller_rec.arrays(),
            connections=[Connection("plant", s, "controller", d) for s, d in to_controller]
            + [Connection("controller", s, "plant", d) for s, d in to_plant],
            unconnected=unconnected,
            plant_log=list(plant.log),
            controller_log=list(controller.log),
        )
    finally:
        if owned[0]:
            plant.free()
        if owned[1]:
            controller.free()


def inclined_orbit(t, radius=200.0, ground_speed=15.0, altitude=100.0, amplitude=5.0):
    """The paper's reference eta_d(t), eq. (16), NED, as an (n, 3) array (defaults: Section
    III). Computed here, independently of the controller, so a master can judge the flight."""
    w = ground_speed / radius
    t = np.asarray(t, dtype=float)
    return np.column_stack([radius * np.sin(w * t), radius * np.cos(w * t), -altitude + amplitude * np.sin(w * t)])


def wind_vector(speed: float, from_deg: float) -> tuple[float, float]:
    """(north, east) components of a wind of `speed` blowing FROM `from_deg` (0 = north,
    270 = west: the paper's wind is ``wind_vector(3, 270) == (0, 3)``)."""
    to = math.radians(from_deg) + math.pi
    return speed * math.cos(to), speed * math.sin(to)
