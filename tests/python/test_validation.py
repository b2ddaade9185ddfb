"""Packaging and interface of both FMUs: fmpy's validation, the archive layout, the GUID check of
fmi2Instantiate, the contracted names of docs/interface.md and the declared dependencies."""

from __future__ import annotations

import math
import re
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from uav_track.master import Slave
from support import initialized

ROOT = Path(__file__).resolve().parents[2]

# The contract of docs/interface.md: name -> (causality, unit).
PLANT_CONTRACT = {
    **{f"command.{n}": ("input", u) for n, u in [("airspeed", "m/s"), ("course", "rad"), ("altitude", "m")]},
    **{f"position.{n}": ("output", "m") for n in ("north", "east", "down")},
    **{f"velocity.{n}": ("output", "m/s") for n in ("north", "east", "down")},
    **{f"wind.{n}": ("output", "m/s") for n in ("north", "east", "down")},
    "airspeed": ("output", "m/s"),
    "course": ("output", "rad"),
    "heading": ("output", "rad"),
    "flightPathAngle": ("output", "rad"),
    "roll": ("output", "rad"),
    "altitude": ("output", "m"),
    **{f"environment.wind{n}": ("parameter", "m/s") for n in ("North", "East", "Down")},
    "initial.north": ("parameter", "m"),
    "initial.east": ("parameter", "m"),
    "initial.altitude": ("parameter", "m"),
    "initial.airspeed": ("parameter", "m/s"),
    "initial.heading": ("parameter", "rad"),
}
CONTROLLER_CONTRACT = {
    **{f"position.{n}": ("input", "m") for n in ("north", "east", "down")},
    **{f"velocity.{n}": ("input", "m/s") for n in ("north", "east", "down")},
    **{f"wind.{n}": ("input", "m/s") for n in ("north", "east", "down")},
    "command.airspeed": ("output", "m/s"),
    "command.course": ("output", "rad"),
    "command.altitude": ("output", "m"),
    **{f"reference.{n}": ("output", "m") for n in ("north", "east", "down")},
    **{f"model.{n}": ("output", "m") for n in ("north", "east", "down")},
    "model.airspeed": ("output", "m/s"),
    "model.flightPathAngle": ("output", "rad"),
    "model.heading": ("output", "rad"),
    "model.roll": ("output", "rad"),
    "error.tracking": ("output", "m"),
    "error.model": ("output", "m"),
    "error.observer": ("output", "m"),
    "lyapunov": ("output", "1"),
    **{k: ("parameter", "1/s") for k in ("k1", "k2", "k3", "ell")},
    "trajectory.radius": ("parameter", "m"),
    "trajectory.groundSpeed": ("parameter", "m/s"),
    "trajectory.altitude": ("parameter", "m"),
    "trajectory.altitudeAmplitude": ("parameter", "m"),
    "trajectory.centerNorth": ("parameter", "m"),
    "trajectory.centerEast": ("parameter", "m"),
}
# Defaults the contract states.
PLANT_DEFAULTS = {"initial.north": -60, "initial.east": -40, "initial.altitude": 100,
                  "initial.airspeed": 15, "initial.heading": 0}
CONTROLLER_DEFAULTS = {"k1": 0.2, "k2": 1, "k3": 10, "ell": 0.1, "trajectory.radius": 200,
                       "trajectory.groundSpeed": 15, "trajectory.altitude": 100,
                       "trajectory.altitudeAmplitude": 5, "trajectory.centerNorth": 0,
                       "trajectory.centerEast": 0}


@pytest.fixture(params=["plant", "controller", "plant6dof"])
def fmu(request, plant_fmu, controller_fmu, plant_6dof_fmu) -> str:
    return {"plant": plant_fmu, "controller": controller_fmu, "plant6dof": plant_6dof_fmu}[request.param]


def test_fmpy_validation_finds_no_problem(fmu):
    assert validate_fmu(fmu) == []


def test_archive_layout(fmu):
    md = read_model_description(fmu)
    identifier = md.coSimulation.modelIdentifier
    assert identifier == Path(fmu).stem
    assert md.fmiVersion == "2.0" and md.modelExchange is None
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        assert {"modelDescription.xml", f"binaries/linux64/{identifier}.so",
                "documentation/index.html"} <= names
        # The packaged description is the one kept in the repository (fmu-build checks it).
        kept = (ROOT / "modelDescription" / f"{identifier}.xml").read_bytes()
        assert z.read("modelDescription.xml") == kept
        documentation = z.read("documentation/index.html").decode()
    # The documentation describes every variable.
    for v in md.modelVariables:
        assert v.name in documentation, f"documentation/index.html does not mention {v.name}"


def test_capabilities_used_by_the_tests_are_declared(fmu):
    cs = read_model_description(fmu).coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canHandleVariableCommunicationStepSize
    assert not cs.needsExecutionTool


@pytest.mark.parametrize("which", ["plant", "controller", "plant6dof"])
def test_interface_contract(which, plant_fmu, controller_fmu, plant_6dof_fmu):
    path, contract, defaults = {
        "plant": (plant_fmu, PLANT_CONTRACT, PLANT_DEFAULTS),
        "controller": (controller_fmu, CONTROLLER_CONTRACT, CONTROLLER_DEFAULTS),
        # The 6-DOF plant: UavPlant's contract; the Aerosonde starts at its 25 m/s cruise.
        "plant6dof": (plant_6dof_fmu, PLANT_CONTRACT, {**PLANT_DEFAULTS, "initial.airspeed": 25}),
    }[which]
    md = read_model_description(path)
    assert md.variableNamingConvention == "structured"
    variables = {v.name: v for v in md.modelVariables}
    for name, (causality, unit) in contract.items():
        assert name in variables, f"{name} is missing"
        v = variables[name]
        assert (v.causality, v.unit) == (causality, unit), name
        assert v.type == "Real", name
    for name, value in defaults.items():
        assert float(variables[name].start) == value, name


@pytest.mark.parametrize("which", ["plant", "plant6dof"])
def test_plant_and_controller_names_match(which, plant_fmu, plant_6dof_fmu, controller_fmu):
    """What connect_by_name relies on: every plant output the controller needs and every
    command has a counterpart of the same name and opposite causality."""
    path = {"plant": plant_fmu, "plant6dof": plant_6dof_fmu}[which]
    plant = {v.name: v.causality for v in read_model_description(path).modelVariables}
    controller = {v.name: v.causality for v in read_model_description(controller_fmu).modelVariables}
    for group in ("position", "velocity", "wind"):
        for axis in ("north", "east", "down"):
            name = f"{group}.{axis}"
            assert (plant[name], controller[name]) == ("output", "input"), name
    for name in ("command.airspeed", "command.course", "command.altitude"):
        assert (controller[name], plant[name]) == ("output", "input"), name


def test_the_fmus_have_different_guids(plant_fmu, controller_fmu, plant_6dof_fmu):
    guids = [read_model_description(p).guid for p in (plant_fmu, controller_fmu, plant_6dof_fmu)]
    for g in guids:
        assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}", g)
    assert len(set(guids)) == 3


def test_the_binary_accepts_the_guid_of_its_model_description(fmu):
    with Slave(fmu) as slave:
        slave.instantiate()
        assert slave.fmu.component
        assert slave.errors() == []
        slave.initialize()
        slave.step(0.2)
        assert all(math.isfinite(x) for x in slave.get_many(slave.names("output")) if not isinstance(x, bool))


@pytest.mark.parametrize("guid", ["{00000000-0000-0000-0000-000000000000}", "", "not-a-guid"])
def test_a_wrong_guid_is_refused(fmu, guid):
    with Slave(fmu, guid=guid or None) as slave:
        if not guid:
            # An empty GUID: fmpy would substitute the real one for None, so pass it raw.
            slave.fmu.guid = ""
        with pytest.raises(Exception, match="Failed to instantiate"):
            slave.instantiate()
        assert not slave.fmu.component
        errors = slave.errors()
        assert len(errors) == 1, errors
        assert "GUID" in errors[0] and "does not match" in errors[0]
        assert read_model_description(fmu).guid in errors[0]


def test_a_guid_of_the_other_fmu_is_refused(plant_fmu, controller_fmu):
    other = read_model_description(controller_fmu).guid
    with Slave(plant_fmu, guid=other) as slave:
        with pytest.raises(Exception, match="Failed to instantiate"):
            slave.instantiate()
        assert any(other in m for m in slave.errors())


@pytest.mark.parametrize("which", ["plant", "controller"])
def test_declared_output_dependencies_are_complete(which, plant_fmu, controller_fmu):
    """ModelStructure/Outputs: an output that changes at the same communication point when an
    input is set must list that input in its dependencies (``dependencies=""`` declares that
    it has none). Masters order their calls, and detect algebraic loops, by these."""
    path = plant_fmu if which == "plant" else controller_fmu
    md = read_model_description(path)
    declared = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.outputs}
    with initialized(path, steps=25) as slave:
        outputs = slave.names("output")
        before = slave.get_many(outputs)
        state = slave.get_state()
        undeclared = {}
        for name in slave.names("input"):
            slave.set_state(state)
            slave.set(name, slave.get(name) + 1.0)
            after = slave.get_many(outputs)
            for out, a, b in zip(outputs, before, after):
                if a != b and name not in declared[out]:
                    undeclared.setdefault(out, []).append(name)
        slave.free_state(state)
    assert undeclared == {}, f"outputs that depend directly on undeclared inputs: {undeclared}"
