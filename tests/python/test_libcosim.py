"""Both FMUs in another master: libcosim (Open Simulation Platform) through libcosimpy 0.0.6."""

from __future__ import annotations

import math

import numpy as np
import pytest

from uav_track.master import Slave

from libcosimpy.CosimEnums import CosimExecutionState, CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NS = 1_000_000_000
H = 0.2
CONNECTED = [f"{g}.{a}" for g in ("position", "velocity", "wind") for a in ("north", "east", "down")]
COMMANDS = ["command.airspeed", "command.course", "command.altitude"]

log_output_level(CosimLogLevel.ERROR)


class Execution:
    """A libcosim execution with references looked up by name."""

    def __init__(self, step: float = H):
        self.execution = CosimExecution.from_step_size(int(round(step * NS)))
        self.last = CosimObserver.create_last_value()
        self.series = CosimObserver.create_time_series()
        assert self.execution.add_observer(self.last)
        assert self.execution.add_observer(self.series)
        self.slaves: dict[str, int] = {}
        self.refs: dict[str, dict[str, int]] = {}
        self._keep = []

    def add(self, path: str, name: str) -> int:
        local = CosimLocalSlave(fmu_path=path, instance_name=name)
        self._keep.append(local)
        index = self.execution.add_local_slave(local)
        assert index >= 0, f"libcosim could not load {path}"
        self.slaves[name] = index
        self.refs[name] = {v.name.decode(): v.reference for v in self.execution.slave_variables(index)}
        return index

    def ref(self, slave: str, name: str) -> int:
        return self.refs[slave][name]

    def initial(self, slave: str, name: str, value: float) -> None:
        assert self.execution.real_initial_value(self.slaves[slave], self.ref(slave, name), value)

    def connect(self, source: str, output: str, target: str, input_: str) -> None:
        status = self.execution.connect_real_variables(
            self.slaves[source], self.ref(source, output), self.slaves[target], self.ref(target, input_))
        assert status == 0, f"cannot connect {source}.{output} -> {target}.{input_}"

    def watch(self, slave: str, name: str) -> None:
        assert self.series.start_time_series(self.slaves[slave], self.ref(slave, name), CosimVariableType.REAL)

    def values(self, slave: str, names: list[str]) -> list[float]:
        return self.last.last_real_values(self.slaves[slave], [self.ref(slave, n) for n in names])

    def samples(self, slave: str, name: str, count: int) -> tuple[np.ndarray, np.ndarray]:
        times, _, values = self.series.time_series_real_samples(
            self.slaves[slave], self.ref(slave, name), from_step=0, sample_count=count)
        return np.asarray(times) / NS, np.asarray(values)

    def connect_pair(self, plant: str = "plant", controller: str = "controller") -> None:
        """Connects a plant and a controller by matching names, as docs/interface.md promises."""
        for name in CONNECTED:
            self.connect(plant, name, controller, name)
        for name in COMMANDS:
            self.connect(controller, name, plant, name)

    @classmethod
    def paper_pair(cls, plant_fmu: str, controller_fmu: str, step: float = H) -> "Execution":
        """Both FMUs connected by name, in the paper's 3 m/s wind from the west."""
        ex = cls(step)
        ex.add(plant_fmu, "plant")
        ex.add(controller_fmu, "controller")
        ex.initial("plant", "environment.windEast", 3.0)
        ex.connect_pair()
        return ex

    def run_until(self, t: float) -> None:
        assert self.execution.simulate_until(int(round(t * NS)))
        status = self.execution.status()
        assert status.error_code == 0, status
        assert CosimExecutionState(status.state) == CosimExecutionState.STOPPED
        assert status.current_time == int(round(t * NS))


def test_libcosim_loads_both_fmus_with_their_variables(plant_fmu, controller_fmu):
    ex = Execution()
    ex.add(plant_fmu, "plant")
    ex.add(controller_fmu, "controller")
    assert ex.execution.num_slaves() == 2
    for name, path in (("plant", plant_fmu), ("controller", controller_fmu)):
        with Slave(path) as s:
            assert ex.refs[name] == {n: s.vr(n) for n in s.names()}


def test_the_plant_alone_flies_at_15_m_per_s(plant_fmu, figures):
    ex = Execution()
    ex.add(plant_fmu, "plant")
    ex.initial("plant", "command.course", 0.3)
    ex.watch("plant", "position.north")
    ex.run_until(10.0)
    north, east, altitude = ex.values("plant", ["position.north", "position.east", "altitude"])
    speed = math.hypot(north + 60.0, east + 40.0) / 10.0
    figures("mean ground speed over 10 s (m/s)", speed)
    assert speed == pytest.approx(15.0, rel=0.01)
    assert altitude == pytest.approx(100.0, abs=1.0)
    # One sample per communication point, from t = 0 at initial.north.
    t, n = ex.samples("plant", "position.north", 100)
    assert len(t) == 50 and t[0] == 0.0 and n[0] == -60.0
    assert np.allclose(np.diff(t), H)
    assert np.all(np.diff(n) > 2.5)  # 15 m/s turning through 0.3 rad: > 14 m/s north
    # The same numbers as under fmpy (libcosim's step, 200000000 ns * 1e-9, may differ from 0.2
    # in the last bit, hence not bit for bit).
    with Slave(plant_fmu) as s:
        s.initialize({"command.course": 0.3})
        for _ in range(50):
            s.step(H)
        assert s.get_many(["position.north", "position.east", "altitude"]) == pytest.approx(
            [north, east, altitude], rel=1e-9, abs=1e-9)


def test_the_connected_pair_runs_30_s_with_finite_commands(plant_fmu, controller_fmu, figures):
    ex = Execution.paper_pair(plant_fmu, controller_fmu)
    for name in COMMANDS:
        ex.watch("controller", name)
    ex.watch("controller", "error.tracking")
    ex.run_until(30.0)
    n = int(round(30.0 / H))
    for name in COMMANDS:
        t, values = ex.samples("controller", name, n + 10)
        assert len(values) == n, name
        assert np.all(np.isfinite(values)), name
    _, airspeed = ex.samples("controller", "command.airspeed", n + 10)
    assert np.all((airspeed >= 10.0) & (airspeed <= 25.0))
    # The connections carry values: the controller sees the plant where it is.
    plant_position = ex.values("plant", ["position.north", "position.east", "position.down"])
    controller_position = ex.values("controller", ["position.north", "position.east", "position.down"])
    assert controller_position == pytest.approx(plant_position, abs=15.0 * H + 1e-6)
    assert ex.values("plant", ["command.airspeed"])[0] == pytest.approx(
        ex.values("controller", ["command.airspeed"])[0], abs=1.0)
    _, error = ex.samples("controller", "error.tracking", n + 10)
    figures("error.tracking at 0 s / 30 s (m)", f"{error[0]:.4g} / {error[-1]:.4g}")
    assert np.all(np.isfinite(error))
    assert error[-1] < error[0]
