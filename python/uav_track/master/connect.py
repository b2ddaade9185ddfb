"""Two FMUs connected by name: :func:`connect_by_name` runs a plant and a controller (FMI 2.0 or
3.0, in any mix) with a Gauss-Seidel exchange, recording every signal into a
:class:`CoSimulationResult`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import numpy as np
from fmpy.fmi1 import FMICallException

from uav_track.master.log import LogMessage
from uav_track.master.slave import Slave

#: Controller input prefixes fed from the plant; controller output prefix fed to the plant.
CONNECTED_PREFIXES = ("position.", "velocity.", "wind.")
COMMAND_PREFIX = "command."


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
        return {name: np.asarray(column, dtype=self.slave.dtype_of(name)) for name, column in zip(self.names, columns)}


def _signals(slave: Slave) -> list[str]:
    """Every time-varying variable of a slave: inputs, outputs and locals of a supported type."""
    return [n for n in slave.names(("input", "output", "local")) if slave.handles(n)]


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


def _partners(names, prefixes, plant: Slave, causality: str, name_map: Mapping[str, str]):
    """(controller name, its plant variable of the given causality or None) for each of the
    controller's ``names`` that starts with ``prefixes``."""
    for name in names:
        if name.startswith(prefixes):
            partner = name_map.get(name, name)
            v = plant.variables.get(partner)
            yield name, (partner if v is not None and v.causality == causality else None)


def _connections(
    plant: Slave, controller: Slave, name_map: Mapping[str, str]
) -> tuple[list[tuple[str, str]], list[tuple[str, str]], list[str]]:
    """(plant output -> controller input), (controller output -> plant input), unconnected."""
    for ours, theirs in name_map.items():
        if theirs not in plant.variables:
            raise KeyError(f"name_map maps {ours!r} to {theirs!r}, which {plant.model_identifier} does not have")
    to_controller, unconnected = [], []
    for name, source in _partners(controller.names("input"), CONNECTED_PREFIXES, plant, "output", name_map):
        if source is not None:
            to_controller.append((source, name))
        else:
            unconnected.append(name)
    commands = _partners(controller.names("output"), COMMAND_PREFIX, plant, "input", name_map)
    to_plant = [(name, target) for name, target in commands if target is not None]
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

    Either FMU may be FMI 2.0 or FMI 3.0 (each :class:`Slave` speaks its model description's
    version), in any mix. Either may be given as a :class:`Slave` instead of a path: it is then
    reused (after ``fmi2Reset`` / ``fmi3Reset`` if it was instantiated before, its log cleared)
    and left instantiated, for the caller to free -- a campaign worker keeps its instances
    between runs this way.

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
            controller.initialize(controller_start, start_time, stop_time, init_values=measured())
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


def fly_generated(plant_fmu: str, controller_fmu: str, generator_fmu: str, step: float, duration: float,
                  plant_start: Mapping[str, Any] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The controller's ``input`` trajectory kind flown: a trajectory generator FMU (outputs named
    like the controller's ``trajectory.*`` inputs), the controller and the plant in one master
    loop, Gauss-Seidel (generator, controller, then the plant with the controller's commands).
    Returns the times and the plant's positions (north, east, down) at them."""
    position = ["position.north", "position.east", "position.down"]
    plant, controller = Slave(plant_fmu, "plant"), Slave(controller_fmu, "controller")
    generator = Slave(generator_fmu, "generator")
    try:
        links = generator.names("output")
        measured = [n for n in controller.names("input") if not n.startswith("trajectory.")]
        commands = [n for n in plant.names("input") if n.startswith(COMMAND_PREFIX)]

        def feed_controller():
            controller.set_many(dict(zip(measured, plant.get_many(measured))))
            controller.set_many(dict(zip(links, generator.get_many(links))))

        generator.initialize({}, 0.0, duration)
        plant.initialize(dict(plant_start or {}), 0.0, duration)
        controller.instantiate()
        controller.setup_experiment(0.0, duration)
        controller.set_many({"trajectory.kind": "input"})
        controller.enter_initialization_mode()
        feed_controller()
        controller.exit_initialization_mode()
        times, eta = [0.0], [plant.get_many(position)]
        for k in range(round(duration / step)):
            t = k * step
            generator.do_step(t, step)
            controller.do_step(t, step)
            plant.set_many(dict(zip(commands, controller.get_many(commands))))
            plant.do_step(t, step)
            feed_controller()
            times.append((k + 1) * step)
            eta.append(plant.get_many(position))
    finally:
        for s in (plant, controller, generator):
            s.close()
    return np.array(times), np.array(eta)
