"""What only FMI 2.0 has, for :class:`~uav_track.master.slave.Slave`: fmpy's ``FMU2Slave``, the
callback structure with the native logger proxy, the PythonFMU guard around ``fmi2Instantiate``,
``fmi2SetupExperiment`` and the restored state's time from ``fmi2GetRealStatus``."""

from __future__ import annotations

from ctypes import byref

from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2LastSuccessfulTime,
)

from uav_track.master.kinds import FMI2
from uav_track.master.log import deliver
from uav_track.master.pythonfmu import _PythonFmuGuard

_logger = fmi2CallbackLoggerTYPE(deliver)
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


class Calls:
    """The FMI 2.0 calls of one slave: ``environment`` is the slave's id, which the logger proxy
    hands back with each message; the rest are ``FMU2Slave``'s arguments."""

    VERSION = "2.0"
    TYPES = FMI2
    #: fmpy's names of the FMU-state functions.
    STATE = {"get": "getFMUstate", "set": "setFMUstate", "free": "freeFMUstate",
             "serialize": "serializeFMUstate", "deserialize": "deSerializeFMUstate"}

    def __init__(self, environment: int, model_description, **fmpy_arguments) -> None:
        self.model_description = model_description
        self._callbacks = _callbacks(environment)
        self.fmu = FMU2Slave(**fmpy_arguments)

    @staticmethod
    def token(model_description) -> str:
        """What ``fmi2Instantiate`` checks: the GUID."""
        return model_description.guid

    def instantiate(self, logging_on: bool) -> None:
        with _PythonFmuGuard(self.fmu.unzipDirectory, self.model_description):
            self.fmu.instantiate(callbacks=self._callbacks, loggingOn=logging_on)

    def setup_experiment(self, start_time: float, stop_time: float | None, tolerance: float | None) -> None:
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start_time, stopTime=stop_time)

    def enter_initialization_mode(self) -> None:
        self.fmu.enterInitializationMode()

    def do_step(self, current_time: float, step: float) -> None:
        self.fmu.doStep(currentCommunicationPoint=current_time, communicationStepSize=step)

    def state_time(self) -> float | None:
        """The restored state's time as the FMU reports it (None: the FMU does not know, e.g. a
        state taken before initialization)."""
        try:
            return self.fmu.getRealStatus(fmi2LastSuccessfulTime)
        except FMICallException:
            return None
