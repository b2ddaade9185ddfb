"""A small FMI 2.0 and FMI 3.0 Co-Simulation master for UavPlant.fmu and TrackingController.fmu,
on fmpy.

Two layers:

* :class:`Slave` wraps one ``fmpy.fmi2.FMU2Slave`` or ``fmpy.fmi3.FMU3Slave`` instance, as the
  model description's ``fmiVersion`` says (as ``fmpy.simulate_fmu`` chooses): variables are set
  and read by name (value references and types are looked up once in the model description), the FMU's log
  messages are kept per instance in :attr:`Slave.log`, and the FMI calls keep their FMI names
  (``instantiate``, ``setup_experiment``, ``enter_initialization_mode``, ...), the same for
  both versions. FMI calls that fail raise fmpy's ``FMICallException`` unchanged (its
  ``status`` is the FMI status).

* :func:`connect_by_name` runs a plant and a controller FMU together, connected by matching
  variable names (the contract of ``docs/interface.md``): plant ``position.*``, ``velocity.*``,
  ``wind.*`` outputs feed the controller inputs of the same names, and controller ``command.*``
  outputs feed the plant inputs of the same names. Another plant with other names is connected
  through ``name_map``. Either FMU may be FMI 2.0 or 3.0.

The modules, each one job: ``log`` (the messages of both versions' logger callbacks),
``kinds`` (the variable types and their conversions), ``pythonfmu`` (the guard around a PythonFMU
FMU's instantiation), ``fmi2`` and ``fmi3`` (what only one version has), ``slave``
(:class:`Slave`), ``connect`` (:func:`connect_by_name`), ``reference`` (the paper's orbit and
wind, computed without the FMUs).

Example::

    from uav_track.master import connect_by_name

    result = connect_by_name("target/fmu/UavPlant.fmu", "target/fmu/TrackingController.fmu",
                             step=0.2, duration=300.0,
                             plant_start={"environment.windEast": 3.0})
    print(result.time[-1], result.controller["error.tracking"][-1])
"""

from fmpy.fmi1 import FMICallException

from uav_track.master.connect import (
    COMMAND_PREFIX,
    CONNECTED_PREFIXES,
    CoSimulationError,
    CoSimulationResult,
    Connection,
    _connections,
    connect_by_name,
    fly_generated,
)
from uav_track.master.fmi3 import StepResult
from uav_track.master.log import STATUS_NAMES, LogMessage, _sinks
from uav_track.master.reference import inclined_orbit, wind_vector
from uav_track.master.slave import Slave

__all__ = [
    "FMICallException",
    "LogMessage",
    "Slave",
    "StepResult",
    "Connection",
    "CoSimulationResult",
    "CoSimulationError",
    "connect_by_name",
    "fly_generated",
    "inclined_orbit",
    "wind_vector",
    "CONNECTED_PREFIXES",
]
