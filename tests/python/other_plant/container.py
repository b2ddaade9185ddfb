"""An fmpy container FMU (fmpy 0.3.32: fmpy.container_fmu.cli.create_container_fmu) holding
UavPlant.fmu and TrackingController.fmu, connected by name as in docs/interface.md."""

from __future__ import annotations

import tempfile
import uuid
from pathlib import Path

PLANT_TO_CONTROLLER = [f"{g}.{a}" for g in ("position", "velocity", "wind") for a in ("north", "east", "down")]
CONTROLLER_TO_PLANT = [f"command.{a}" for a in ("airspeed", "course", "altitude")]
#: Container variable -> (component, variable).
EXPOSED = {
    "windEast": ("plant", "environment.windEast", "parameter"),
    "north": ("plant", "position.north", "output"),
    "east": ("plant", "position.east", "output"),
    "down": ("plant", "position.down", "output"),
    "trackingError": ("controller", "error.tracking", "output"),
    "referenceNorth": ("controller", "reference.north", "output"),
    "referenceEast": ("controller", "reference.east", "output"),
    "referenceDown": ("controller", "reference.down", "output"),
}


def create(plant_fmu: Path, controller_fmu: Path, out: Path, step: float = 0.2, wind_east: float = 3.0) -> Path:
    from fmpy import read_model_description
    from fmpy.container_fmu.cli import create_container_fmu
    from fmpy.container_fmu.config import Component, Configuration, Connection
    from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable

    components = {}
    for name, path in (("plant", plant_fmu), ("controller", controller_fmu)):
        components[name] = Component(name=name, filename=Path(path), modelDescription=read_model_description(str(path)))
    var = {n: {v.name: v for v in c.modelDescription.modelVariables} for n, c in components.items()}
    connections = [Connection(components["plant"], [var["plant"][n]], components["controller"], [var["controller"][n]])
                   for n in PLANT_TO_CONTROLLER]
    connections += [Connection(components["controller"], [var["controller"][n]], components["plant"], [var["plant"][n]])
                    for n in CONTROLLER_TO_PLANT]
    guid = "{" + str(uuid.uuid4()) + "}"
    md = ModelDescription()
    md.fmiVersion = "2.0"
    md.modelName = "UavTrackingContainer"
    md.guid = guid
    md.instantiationToken = guid
    md.description = "UavPlant + TrackingController in an fmpy container FMU"
    md.coSimulation = CoSimulation()
    md.coSimulation.modelIdentifier = "container_fmu"
    md.coSimulation.fixedInternalStepSize = step
    md.coSimulation.canHandleVariableCommunicationStepSize = True
    md.defaultExperiment = DefaultExperiment(startTime="0", stopTime="300", stepSize=str(step))
    # fmpy's container binary reserves value reference 0 for the independent variable (time) and
    # reads variable k of container.json for value reference k + 1: declare time first, unmapped.
    md.modelVariables.append(ModelVariable(name="time", type="Real", causality="independent",
                                           variability="continuous"))
    mappings = {}
    for name, (comp, target, causality) in EXPOSED.items():
        v = ModelVariable(name=name, type="Real", causality=causality,
                          variability="fixed" if causality == "parameter" else "continuous")
        if causality == "parameter":
            v.initial = "exact"
            v.start = str(wind_east)
        md.modelVariables.append(v)
        mappings[v] = [(components[comp], var[comp][target])]
    for i, v in enumerate(md.modelVariables):
        v.valueReference = i
    md.outputs = []
    config = Configuration(parallelDoStep=False, modelDescription=md, components=list(components.values()),
                           connections=connections, variableMappings=mappings)
    out = Path(out)
    with tempfile.TemporaryDirectory() as d:
        _with_fixed_connection_types(create_container_fmu, config, Path(d), out)
    return out


def _with_fixed_connection_types(create_container_fmu, config, unzipdir, out):
    """fmpy 0.3.32 writes the connections' variableType as the FMI 2 type name ("Real") while
    its container binary accepts only FMI 3 names ("Float64", ...) and refuses to instantiate
    ("unknown variant `Real`"); the variables get the translation, the connections do not.
    Translate the connections too, around fmpy's own write_configuration."""
    import json

    import fmpy.container_fmu.cli as cli

    original = cli.write_configuration
    names = {"Real": "Float64", "Integer": "Int32"}

    def write_configuration(configuration, filename):
        original(configuration, filename)
        data = json.loads(Path(filename).read_text(encoding="utf-8"))
        for c in data["connections"]:
            c["variableType"] = names.get(c["variableType"], c["variableType"])
        Path(filename).write_text(json.dumps(data, indent=4), encoding="utf-8")

    cli.write_configuration = write_configuration
    try:
        create_container_fmu(config, unzipdir, out)
    finally:
        cli.write_configuration = original
