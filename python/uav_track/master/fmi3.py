"""What only FMI 3.0 has, for :class:`~uav_track.master.slave.Slave`: fmpy's ``FMU3Slave``
(Co-Simulation, without event mode or early return), the per-instance ``logMessage`` callback,
the experiment passed to ``fmi3EnterInitializationMode``, ``fmi3DoStep``'s flags and the
restored state's time read from the independent variable."""

from __future__ import annotations

from typing import NamedTuple

from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave

from uav_track.master.kinds import FMI3
from uav_track.master.log import deliver


class StepResult(NamedTuple):
    """What ``fmi3DoStep`` returns besides its status."""

    event_encountered: bool
    terminate_simulation: bool
    early_return: bool
    last_successful_time: float


class Calls:
    """The FMI 3.0 calls of one slave: its messages go to the log of slave ``environment``; the
    rest are ``FMU3Slave``'s arguments."""

    VERSION = "3.0"
    TYPES = FMI3
    #: fmpy's names of the FMU-state functions.
    STATE = {"get": "getFMUState", "set": "setFMUState", "free": "freeFMUState",
             "serialize": "serializeFMUState", "deserialize": "deserializeFMUState"}

    def __init__(self, environment: int, model_description, **fmpy_arguments) -> None:
        self.fmu = FMU3Slave(**fmpy_arguments)
        self._environment = environment
        #: (start time, stop time, tolerance) for fmi3EnterInitializationMode.
        self._experiment: tuple[float, float | None, float | None] = (0.0, None, None)
        independent = [v for v in model_description.modelVariables if v.causality == "independent"]
        self._time_vr = independent[0].valueReference if independent else None

    @staticmethod
    def token(model_description) -> str:
        """What ``fmi3InstantiateCoSimulation`` checks: the instantiation token."""
        return model_description.instantiationToken

    def _log_message(self, environment, status, category, message) -> None:
        # fmpy's FMU3Slave passes a NULL instanceEnvironment: this instance's callback knows
        # whose message it is.
        deliver(self._environment, self.fmu.instanceName, status, category, message)

    def instantiate(self, logging_on: bool) -> None:
        self.fmu.instantiate(loggingOn=logging_on, logMessage=self._log_message)

    def setup_experiment(self, start_time: float, stop_time: float | None, tolerance: float | None) -> None:
        """FMI 3.0 has no fmi2SetupExperiment: the experiment is kept for
        :meth:`enter_initialization_mode`."""
        self._experiment = (float(start_time), stop_time, tolerance)

    def enter_initialization_mode(self) -> None:
        start_time, stop_time, tolerance = self._experiment
        self.fmu.enterInitializationMode(tolerance=tolerance, startTime=start_time, stopTime=stop_time)

    def do_step(self, current_time: float, step: float) -> StepResult:
        return StepResult(*self.fmu.doStep(current_time, step))

    def state_time(self) -> float | None:
        """The restored state's time: the FMU's independent variable (None: it has none, or
        does not tell)."""
        if self._time_vr is None:
            return None
        try:
            return self.fmu.getFloat64([self._time_vr])[0]
        except FMICallException:
            return None
