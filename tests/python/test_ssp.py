"""The closed loop as SSP (target/ssp/*.ssp, written by fmu-build): valid against the SSP 1.0
schemas, opened by libcosim (``CosimExecution.from_ssp_file``) and by fmpy (``fmpy.ssp``), and
flown to the main job's figure.

What each master reads of the archive (found here, asserted below):
- libcosim applies each component's first ParameterBinding (an ``.ssv`` by ``source``) and takes
  the communication step from the ``osp:FixedStepAlgorithm`` annotation of the DefaultExperiment
  (SSP 1.0 itself has no step size). ``stopTime`` is read but not enforced:
  ``simulate_until`` decides.
- fmpy's ``read_ssd`` validates against the SSP 1.0 schemas and reads the bindings, but
  ``simulate_ssp`` applies none of them (only a system-level ``parameter_set`` argument, names
  prefixed by the component), ignores the DefaultExperiment (stop 1 s, step stop/100 unless
  given), starts every connector at 0.0, converts Boolean literals with ``value != 0.0`` (so a
  ``"false"`` would be set as true), and labels each result row with the start of the step whose
  end values it holds. The test passes what fmpy leaves out, from the same archive.
"""

from __future__ import annotations

import math
import os
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest

from uav_track.master import connect_by_name, inclined_orbit
from uav_track.parameter_sets import read_parameter_set

from support import PAPER as PAPER_SET  # scenarios/paper.json

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"
SSP_DIR = FMU_DIR.parent / "ssp"
PAPER = SSP_DIR / "PaperScenario.ssp"
TURBULENCE = SSP_DIR / "LightTurbulence.ssp"
AEROSONDE = SSP_DIR / "Aerosonde6Dof.ssp"
AEROSONDE_PARAMS = ROOT / "scenarios" / "aerosonde_6dof.json"
NS = 1_000_000_000
TWO_ORBITS = 170.0
NSD = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


@pytest.fixture(scope="module")
def ssp_files(built_fmus) -> tuple[Path, Path]:
    """Both archives, rewritten by fmu-build when older than the FMUs they contain or the
    scenario files their parameter sets come from."""
    newest_fmu = max(Path(p).stat().st_mtime for p in built_fmus)
    newest_input = max(newest_fmu, *(p.stat().st_mtime for p in (ROOT / "scenarios").glob("*.json")))
    if not all(p.exists() and p.stat().st_mtime >= newest_input for p in (PAPER, TURBULENCE, AEROSONDE)):
        subprocess.run(["cargo", "run", "--release", "-q", "-p", "fmu-build", "--", "--skip-build"],
                       cwd=ROOT, check=True, capture_output=True)
    return PAPER, TURBULENCE


def default_experiment(path: Path) -> tuple[float, float]:
    """(stopTime, step) of the archive's DefaultExperiment (the step from the OSP annotation)."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    e = root.find("ssd:DefaultExperiment", NSD)
    step = e.find(".//osp:FixedStepAlgorithm", NSD).get("baseStepSize")
    return float(e.get("stopTime")), float(step)


def distance(t, north, east, down):
    return np.linalg.norm(np.column_stack([north, east, down]) - inclined_orbit(t), axis=1)


@pytest.fixture(scope="module")
def main_job_figure(plant_fmu, controller_fmu) -> float:
    """The main job's fmpy figure: max |eta - eta_d| after 170 s, paper wind, 0.2 s."""
    r = connect_by_name(plant_fmu, controller_fmu, step=0.2, duration=300.0, plant_start=PAPER_SET.plant,
                        controller_start=PAPER_SET.controller)
    p = r.plant
    d = distance(r.time, p["position.north"], p["position.east"], p["position.down"])
    return float(d[r.time >= TWO_ORBITS].max())


def test_archives_hold_both_fmus_twelve_connections_and_valid_documents(ssp_files):
    from fmpy.ssp.ssd import read_ssd, read_ssv

    for path in ssp_files:
        with zipfile.ZipFile(path) as z:
            names = set(z.namelist())
            assert {"SystemStructure.ssd", "resources/UavPlant.fmu",
                    "resources/TrackingController.fmu"} <= names
            # The FMUs inside are the packaged ones, byte for byte.
            for fmu in ("UavPlant.fmu", "TrackingController.fmu"):
                assert z.read(f"resources/{fmu}") == (FMU_DIR / fmu).read_bytes()
            ssv = sorted(n for n in names if n.endswith(".ssv"))
        ssd = read_ssd(str(path))  # validates against SystemStructureDescription.xsd
        assert [c.name for c in ssd.system.elements] == ["plant", "controller"]
        pairs = {(k.startElement, k.startConnector, k.endElement, k.endConnector)
                 for k in ssd.system.connections}
        assert len(pairs) == 12
        for group in ("position", "velocity", "wind"):
            for axis in ("north", "east", "down"):
                assert ("plant", f"{group}.{axis}", "controller", f"{group}.{axis}") in pairs
        for c in ("airspeed", "course", "altitude"):
            assert ("controller", f"command.{c}", "plant", f"command.{c}") in pairs
        for name in ssv:
            read_ssv(str(path), resource=name)  # validates SystemStructureParameterValues.xsd
        assert default_experiment(path) == (300.0, 0.2)


def libcosim_flight(path: Path, until: float = 300.0, extra: tuple[str, ...] = ()):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(path))  # step from the archive's annotation
    assert ex.num_slaves() == 2
    series = CosimObserver.create_time_series()
    assert ex.add_observer(series)
    plant = ex.slave_index_from_instance_name("plant")
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(plant)}
    names = ["position.north", "position.east", "position.down", "wind.east", *extra]
    for n in names:
        assert series.start_time_series(plant, refs[n], CosimVariableType.REAL)
    assert ex.simulate_until(int(round(until * NS)))
    assert ex.status().error_code == 0
    out = {}
    for n in names:
        times, _, values = series.time_series_real_samples(plant, refs[n], from_step=0, sample_count=4000)
        out[n] = np.asarray(values)
    return np.asarray(times) / NS, out


def test_libcosim_flies_the_paper_scenario_from_the_archive(ssp_files, main_job_figure, figures):
    t, p = libcosim_flight(ssp_files[0])
    assert len(t) == 1500 and np.allclose(np.diff(t), 0.2)  # the annotation's 0.2 s step
    # The plant's parameter set was applied: the wind is the paper's 3 m/s from the west.
    assert np.allclose(p["wind.east"], 3.0)
    d = distance(t, p["position.north"], p["position.east"], p["position.down"])
    figure = d[t >= TWO_ORBITS].max()
    figures("libcosim SSP max |eta - eta_d| 170-300 s (m)", figure)
    figures("main job (fmpy) max |eta - eta_d| 170-300 s (m)", main_job_figure)
    assert np.all(np.isfinite(d))
    assert abs(figure - main_job_figure) <= 0.1


def fmpy_flight(path: Path):
    """fmpy's SSP simulation with what it does not read supplied from the same archive."""
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import ParameterSet, read_ssd

    ssd = read_ssd(str(path))
    bound = ParameterSet(name="bindings")
    for component in ssd.system.elements:
        for binding in component.parameterBindings:
            for parameter_set in binding.parameterValues:
                for p in parameter_set.parameters:
                    assert p.type != "Boolean" or p.value == "true", "fmpy sets any Boolean literal as true"
                    p.name = f"{component.name}.{p.name}"
                    bound.parameters.append(p)
    stop, step = default_experiment(path)
    r = simulate_ssp(str(path), stop_time=stop, step_size=step, parameter_set=bound)
    # Row k holds the values at the end of the step that starts at r["time"][k].
    return r["time"] + step, r


def test_fmpy_flies_the_paper_scenario_from_the_archive(ssp_files, main_job_figure, figures):
    t, r = fmpy_flight(ssp_files[0])
    assert np.allclose(r["plant.wind.east"], 3.0)
    d = distance(t, r["plant.position.north"], r["plant.position.east"], r["plant.position.down"])
    figure = d[t >= TWO_ORBITS].max()
    figures("fmpy SSP max |eta - eta_d| 170-300 s (m)", figure)
    assert np.all(np.isfinite(d))
    assert abs(figure - main_job_figure) <= 0.1


def test_the_turbulence_archive_switches_the_plant_parameter_set(ssp_files, figures):
    paper_t, paper = libcosim_flight(ssp_files[0], 60.0)
    t, p = libcosim_flight(ssp_files[1])
    assert np.array_equal(t[: len(paper_t)], paper_t)
    # Same wind and start, so the gusts alone make the two flights differ.
    assert p["wind.east"][0] == pytest.approx(3.0, abs=1.5)
    gap = np.abs(p["position.east"][: len(paper_t)] - paper["position.east"]).max()
    figures("turbulence vs paper: max |east difference| first 60 s (m)", gap)
    assert gap > 0.5
    d = distance(t, p["position.north"], p["position.east"], p["position.down"])
    after = t >= TWO_ORBITS
    figures("libcosim SSP turbulence max |eta - eta_d| 170-300 s (m)", d[after].max())
    figures("libcosim SSP turbulence rms |eta - eta_d| 170-300 s (m)", math.sqrt(np.mean(d[after] ** 2)))
    # The bounds of the Dryden test of test_closed_loop.py (gusts are an unknown N of ~1 m/s).
    assert d[after].max() <= 20.0
    assert math.sqrt(np.mean(d[after] ** 2)) <= 10.0


@pytest.fixture(scope="module")
def aerosonde_main_job_figure(plant_6dof_fmu, controller_fmu) -> tuple[float, float]:
    """The main job's `--plant 6dof --duration 400` figure (fmpy, Gauss-Seidel): max |eta - eta_d|
    after two orbits of its R = 400 m orbit, and the time of two orbits."""
    params = read_parameter_set(str(AEROSONDE_PARAMS))
    r = connect_by_name(plant_6dof_fmu, controller_fmu, step=0.2, duration=400.0,
                        plant_start=params.plant,
                        controller_start=params.controller)
    d, two_orbits = aerosonde_distance(r.time, r.plant["position.north"], r.plant["position.east"],
                                       r.plant["position.down"])
    return float(d[r.time >= two_orbits].max()), two_orbits


def aerosonde_distance(t, north, east, down):
    """Distance to the orbit of scenarios/aerosonde_6dof.json (eq. 16 with its R, V_g, h, h_c)."""
    c = read_parameter_set(str(AEROSONDE_PARAMS)).controller
    eta_d = inclined_orbit(t, radius=c["trajectory.radius"], ground_speed=c["trajectory.groundSpeed"],
                           altitude=c["trajectory.altitude"], amplitude=c["trajectory.altitudeAmplitude"])
    d = np.linalg.norm(np.column_stack([north, east, down]) - eta_d, axis=1)
    return d, 4 * math.pi * c["trajectory.radius"] / c["trajectory.groundSpeed"]


def test_the_6dof_archive_holds_the_aerosonde_loop_and_its_parameter_file(ssp_files):
    from fmpy.ssp.ssd import read_ssd

    with zipfile.ZipFile(AEROSONDE) as z:
        names = set(z.namelist())
        assert {"SystemStructure.ssd", "resources/UavPlant6Dof.fmu", "resources/TrackingController.fmu",
                "resources/AerosondePlant.ssv", "resources/AerosondeController.ssv"} <= names
        for fmu in ("UavPlant6Dof.fmu", "TrackingController.fmu"):
            assert z.read(f"resources/{fmu}") == (FMU_DIR / fmu).read_bytes()
    ssd = read_ssd(str(AEROSONDE))  # validates the SSD and, through the bindings, both SSVs
    assert [c.name for c in ssd.system.elements] == ["plant", "controller"]
    pairs = {(k.startElement, k.startConnector, k.endElement, k.endConnector) for k in ssd.system.connections}
    assert len(pairs) == 12
    assert ("plant", "velocity.down", "controller", "velocity.down") in pairs
    assert ("controller", "command.course", "plant", "command.course") in pairs
    assert default_experiment(AEROSONDE) == (400.0, 0.2)
    # The sets are the parameter file, value for value (the paper's wind included).
    params = read_parameter_set(str(AEROSONDE_PARAMS))
    bound = {c.name: {p.name: float(p.value) for b in c.parameterBindings for s in b.parameterValues
                      for p in s.parameters} for c in ssd.system.elements}
    assert bound["controller"] == {k: float(v) for k, v in params.controller.items()}
    assert bound["plant"] == {k: float(v) for k, v in params.plant.items()}


def test_libcosim_and_fmpy_fly_the_6dof_orbit_from_the_archive(ssp_files, aerosonde_main_job_figure, figures,
                                                                plant_6dof_fmu, controller_fmu):
    main_job, two_orbits = aerosonde_main_job_figure
    t, p = libcosim_flight(AEROSONDE, 400.0, extra=("trim.residual",))
    assert len(t) == 2000 and np.allclose(np.diff(t), 0.2)
    assert np.allclose(p["wind.east"], 3.0)
    assert np.all(p["trim.residual"] < 1e-9), "the 6-DOF plant, trimmed"
    d, _ = aerosonde_distance(t, p["position.north"], p["position.east"], p["position.down"])
    assert d[0] > 300.0, "the parameter file's far start was applied"
    libcosim = float(d[t >= two_orbits].max())
    t, r = fmpy_flight(AEROSONDE)
    d, _ = aerosonde_distance(t, r["plant.position.north"], r["plant.position.east"], r["plant.position.down"])
    fmpy = float(d[t >= two_orbits].max())
    jacobi = jacobi_figure(plant_6dof_fmu, controller_fmu)
    figures("main job --plant 6dof (fmpy, Gauss-Seidel) max |eta - eta_d| 201-400 s (m)", main_job)
    figures("libcosim 6-DOF SSP max |eta - eta_d| 201-400 s (m)", libcosim)
    figures("fmpy 6-DOF SSP max |eta - eta_d| 201-400 s (m)", fmpy)
    figures("fmpy Jacobi master, same FMUs and parameter file (m)", jacobi)
    # Both engines step Jacobi (each FMU from the other's outputs at t); the main job's master is
    # Gauss-Seidel, controller first, so the plant flies the command computed for t + h: half a
    # step (0.1 s) less delay. On this orbit that is worth 0.15 m (0.07 m on the paper's orbit):
    # the archive is what the main job flies, up to the master's exchange order.
    assert abs(libcosim - jacobi) <= 1e-3 and abs(fmpy - jacobi) <= 1e-3
    assert abs(libcosim - main_job) <= 0.2 and abs(fmpy - main_job) <= 0.2


def jacobi_figure(plant_fmu: str, controller_fmu: str) -> float:
    """Max |eta - eta_d| after two orbits of the Aerosonde loop stepped Jacobi by fmpy: at each
    communication point both FMUs get the other's outputs at t, then both step t -> t + h
    (what libcosim's fixed-step algorithm and fmpy's SSP loop do)."""
    from uav_track.master import Slave

    params = read_parameter_set(str(AEROSONDE_PARAMS))
    measured = [f"{g}.{a}" for g in ("position", "velocity", "wind") for a in ("north", "east", "down")]
    commands = ["command.airspeed", "command.course", "command.altitude"]
    h, n = 0.2, 2000
    with Slave(plant_fmu, "plant") as plant, Slave(controller_fmu, "controller") as controller:
        plant.initialize(params.plant, 0.0, n * h)
        controller.instantiate()
        controller.setup_experiment(0.0, n * h)
        controller.set_many(params.controller)
        controller.enter_initialization_mode()
        controller.set_many(dict(zip(measured, plant.get_many(measured))))
        controller.exit_initialization_mode()
        times, positions = [], []
        for k in range(n + 1):
            t = k * h
            y = plant.get_many(measured)
            times.append(t)
            positions.append(y[:3])
            if k == n:
                break
            u = controller.get_many(commands)
            controller.set_many(dict(zip(measured, y)))
            plant.set_many(dict(zip(commands, u)))
            controller.do_step(t, h)
            plant.do_step(t, h)
    t, eta = np.asarray(times), np.asarray(positions)
    d, two_orbits = aerosonde_distance(t, eta[:, 0], eta[:, 1], eta[:, 2])
    return float(d[t >= two_orbits].max())
