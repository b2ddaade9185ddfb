"""One FMU instance addressed by variable names: :class:`Slave`, for FMI 2.0 and FMI 3.0
Co-Simulation FMUs alike; what differs between the versions is in ``fmi2.py`` and ``fmi3.py``."""

from __future__ import annotations

import os
import shutil
from typing import Any, Callable, Iterable, Mapping, Sequence

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException

from uav_track.master import fmi2, fmi3
from uav_track.master.log import LogMessage, _ids, _sinks

#: The calls of each FMI version, by the model description's ``fmiVersion``.
_VERSIONS = {fmi2.Calls.VERSION: fmi2.Calls, fmi3.Calls.VERSION: fmi3.Calls}


class Slave:
    """One co-simulation instance of an FMI 2.0 or FMI 3.0 FMU, addressed by variable names.

    Parameters:
        path:           the ``.fmu`` file, or a folder it was already extracted to (used in
                        place and kept by :meth:`close`: a campaign worker extracts once)
        instance_name:  FMI instance name (default: the model identifier)
        guid:           GUID passed to ``fmi2Instantiate``, or instantiation token passed to
                        ``fmi3InstantiateCoSimulation`` (default: the model description's;
                        pass another one to test the FMU's check)
        fmi_call_logger: optional ``callable(str)`` that receives every FMI call (fmpy feature)

    The model description's ``fmiVersion`` chooses the calls (``fmi2.py`` or ``fmi3.py``), as
    fmpy's ``simulate_fmu`` does; the methods are the same for both. FMI 3.0 has no
    ``fmi2SetupExperiment``: :meth:`setup_experiment` keeps the experiment for
    ``fmi3EnterInitializationMode``. Variables are read and written by their declared type
    (``Real``/``Integer``/``Boolean``/``String`` in FMI 2.0; ``Float64``, ``Int32``, ... in FMI
    3.0, scalars only), :attr:`log` holds the messages of either version's logger callback.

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
        calls = _VERSIONS.get(self.model_description.fmiVersion)
        if calls is None:
            raise ValueError(f"{self.path} is FMI {self.model_description.fmiVersion}, not 2.0 or 3.0")
        self.model_identifier = self.model_description.coSimulation.modelIdentifier
        self.instance_name = instance_name or self.model_identifier
        #: name -> fmpy ``ScalarVariable``
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        #: Messages the FMU logged, oldest first.
        self.log: list[LogMessage] = []
        #: The communication point the master is at (updated by :meth:`do_step`).
        self.time = 0.0
        self._id = next(_ids)
        self._owns_unzipdir = not os.path.isdir(self.path)
        self._unzipdir = extract(self.path) if self._owns_unzipdir else self.path
        self._calls = calls(
            self._id,
            self.model_description,
            guid=guid or calls.token(self.model_description),
            unzipDirectory=self._unzipdir,
            modelIdentifier=self.model_identifier,
            instanceName=self.instance_name,
            fmiCallLogger=fmi_call_logger,
        )
        #: fmpy's ``FMU2Slave`` or ``FMU3Slave``, for calls this class does not wrap.
        self.fmu = self._calls.fmu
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

    @property
    def fmi_version(self) -> str:
        """``'2.0'`` or ``'3.0'``."""
        return self._calls.VERSION

    def handles(self, name: str) -> bool:
        """Whether this master reads and writes ``name`` (a scalar of a type it knows)."""
        v = self.variable(name)
        return v.type in self._calls.TYPES and not v.dimensions

    def type_of(self, name: str) -> str:
        """The declared type: ``'Real'``, ``'Integer'``, ``'Boolean'`` or ``'String'`` in FMI
        2.0; ``'Float64'``, ``'Int32'``, ``'Boolean'``, ``'String'``, ... in FMI 3.0."""
        v = self.variable(name)
        if v.type not in self._calls.TYPES or v.dimensions:
            shape = " array" if v.dimensions else ""
            raise TypeError(f"{name} is of type {v.type}{shape}, which this master does not handle")
        return v.type

    def start(self, name: str) -> Any:
        """The declared start value of ``name`` as a value of its type (None: none declared)."""
        kind, start = self.type_of(name), self.variables[name].start
        if start is None:
            return None
        if kind == "Boolean":
            return start in ("true", "1")
        return self._calls.TYPES[kind].to_fmu(start)

    def dtype_of(self, name: str):
        """The numpy type a recorded column of ``name`` has."""
        return self._calls.TYPES[self.type_of(name)].dtype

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
        """Sets one variable (``fmi2SetReal``, ``fmi3SetFloat64``, ... by its type)."""
        self.set_many({name: value})

    def set_many(self, values: Mapping[str, Any]) -> None:
        """Sets several variables, one FMI call per type (each call is all or nothing)."""
        names = list(values)
        for kind, entries in self._grouped(names).items():
            vrs = [self.vr(n) for _, n in entries]
            convert = self._calls.TYPES[kind].to_fmu
            getattr(self.fmu, "set" + kind)(vrs, [convert(values[n]) for _, n in entries])

    def get(self, name: str) -> float | int | bool:
        """Reads one variable."""
        return self.get_many([name])[0]

    def get_many(self, names: Sequence[str]) -> list:
        """Reads several variables, in the order given (one FMI call per type)."""
        out: list = [None] * len(names)
        for kind, entries in self._grouped(names).items():
            got = getattr(self.fmu, "get" + kind)([self.vr(n) for _, n in entries])
            convert = self._calls.TYPES[kind].from_fmu
            if convert is not None:
                got = [convert(b) for b in got]
            for (position, _), value in zip(entries, got):
                out[position] = value
        return out

    def get_dict(self, names: Sequence[str]) -> dict[str, Any]:
        """Reads several variables into a name -> value dict."""
        return dict(zip(names, self.get_many(names)))

    # -- the FMI life cycle --

    def instantiate(self, logging_on: bool = False) -> None:
        """``fmi2Instantiate`` / ``fmi3InstantiateCoSimulation`` (no event mode, no early
        return); raises if the FMU returns NULL (see :attr:`log`)."""
        self._calls.instantiate(logging_on)
        self._instantiated = True

    def setup_experiment(
        self, start_time: float = 0.0, stop_time: float | None = None, tolerance: float | None = None
    ) -> None:
        """``fmi2SetupExperiment``; in FMI 3.0 the arguments of the next
        ``fmi3EnterInitializationMode``."""
        self._calls.setup_experiment(start_time, stop_time, tolerance)
        self.time = float(start_time)

    def enter_initialization_mode(self) -> None:
        self._calls.enter_initialization_mode()

    def exit_initialization_mode(self) -> None:
        self.fmu.exitInitializationMode()

    def initialize(
        self,
        start_values: Mapping[str, Any] | None = None,
        start_time: float = 0.0,
        stop_time: float | None = None,
        init_values: Mapping[str, Any] | None = None,
    ) -> None:
        """Instantiates if needed, then :meth:`setup_experiment`, sets ``start_values``, enters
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

    def do_step(self, current_time: float, step: float):
        """``fmi2DoStep`` / ``fmi3DoStep(current_time, step)``; on success :attr:`time` becomes
        the new point. FMI 3.0: returns ``fmi3.StepResult`` (event encountered, terminate
        simulation, early return, last successful time; after an early return :attr:`time` is
        the last successful time); FMI 2.0: None."""
        result = self._calls.do_step(current_time, step)
        self.time = current_time + step
        if result is not None and result.early_return:
            self.time = result.last_successful_time
        return result

    def step(self, step: float):
        """One communication step from :attr:`time` (returns what :meth:`do_step` returns)."""
        return self.do_step(self.time, step)

    def terminate(self) -> None:
        self.fmu.terminate()

    def reset(self) -> None:
        self.fmu.reset()

    # -- FMU state --

    def _state_call(self, function: str, *args):
        return getattr(self.fmu, self._calls.STATE[function])(*args)

    def get_state(self):
        return self._state_call("get")

    def set_state(self, state, time: float | None = None) -> None:
        """``fmi2SetFMUstate`` / ``fmi3SetFMUState``; :attr:`time` becomes ``time`` if given,
        else the restored state's time as the FMU reports it
        (``fmi2GetRealStatus(fmi2LastSuccessfulTime)``; FMI 3.0: the independent variable)."""
        self._state_call("set", state)
        if time is not None:
            self.time = float(time)
            return
        restored = self._calls.state_time()
        if restored is not None:  # else the FMU does not know (e.g. a state taken before initialization)
            self.time = restored

    def free_state(self, state) -> None:
        self._state_call("free", state)

    def serialize_state(self, state) -> bytes:
        return self._state_call("serialize", state)

    def deserialize_state(self, blob: bytes):
        return self._state_call("deserialize", blob)

    # -- messages --

    def messages(self, min_status: int = 0) -> list[str]:
        """Logged message texts with at least the given status (3 = fmi2Error / fmi3Error)."""
        return [m.message for m in self.log if m.status >= min_status]

    def errors(self) -> list[str]:
        """Messages logged with Error or Fatal status."""
        return self.messages(min_status=3)

    # -- clean-up --

    def free(self) -> None:
        """``fmi2FreeInstance`` / ``fmi3FreeInstance`` (when instantiated) and unloading of the
        library."""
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
