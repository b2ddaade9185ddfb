"""Campaign spec files: reading, validation against the FMUs' model descriptions, and sampling.

A spec is a TOML file (``examples/campaign_winds.toml`` is the documented example)::

    [fmus]                        # paths relative to the spec file
    plant = "../target/fmu/UavPlant.fmu"
    controller = "../target/fmu/TrackingController.fmu"

    [name_map]                    # optional: controller-side name = plant-side name (connect_by_name)

    [scenario]
    parameters = "../scenarios/paper.json"   # optional: the parameter set every run starts from
    step = 0.2                    # communication step h (s)
    duration = 300.0              # flight time (s)
    settle = 170.0                # the metrics look at t >= settle (s)
    bound = 10.0                  # a run passes when its max distance after settle <= bound (m)

    [sampling]
    method = "grid"               # "grid" (every combination), "random" or "lhs" (Latin hypercube)
    seed = 2026                   # the sample and every run's seed follow from it
    runs = 200                    # random / lhs only
    seed_to = ["plant.environment.turbulenceSeed"]   # optional: parameters given each run's seed

    [fixed]                       # the same start value in every run (over the scenario file's)
    "plant.environment.turbulence" = true

    [factors]                     # what varies
    "wind.speed" = { values = [0, 2, 4, 6] }                    # a list (any type)
    "wind.from" = { range = [0, 315], step = 45 }               # a range: step, count, or integers
    "controller.ell" = { distribution = "uniform", low = 0.05, high = 0.2 }   # random / lhs

``scenario.parameters`` names a parameter-set file (``scenarios/*.json``, relative to the spec;
the format of :mod:`uav_track.parameter_sets`): its values are every run's start values, under
``[fixed]`` and the factors, which win over them (a wind or mismatch factor over the file's
``environment.wind*`` or ``airframe.*`` of the plant).
Parameter names are ``plant.<variable>`` or ``controller.<variable>`` (the variable names of the
model descriptions, ``docs/interface.md``, "Parameter files and campaigns"); values are typed by each variable's
declared type (Real, Integer, Boolean, String) and checked against its declared min and max.
Derived factors name what a user thinks in and set FMU parameters from it:

* ``wind.speed`` (m/s) and ``wind.from`` (deg, 0 = north, 270 = west) set
  ``plant.environment.windNorth`` / ``windEast`` (one of them may be fixed instead);
* ``mismatch.mass`` and ``mismatch.drag`` (ratios) set the plant's ``airframe.mass`` /
  ``airframe.parasiticDrag`` to that ratio times the controller's (design-model) value.

Ranges: ``range = [low, high]`` with ``count = n`` (n evenly spaced values, both ends included)
or ``step = s`` (low, low + s, ... up to high); without either, an Integer parameter takes every
integer of the range; in random / lhs sampling a range is sampled uniformly. Distributions
(random / lhs only): ``uniform`` (low, high), ``loguniform`` (low, high > 0), ``normal`` (mean,
std). Every problem is reported before any run as one line naming the spec file and line.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import tomllib
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from fmpy import read_model_description

from uav_track.campaign.factors import FACTOR_KEYS, derived_value, parse_factor, sample
from uav_track.campaign.values import MAX_RUNS, Factor, SpecError, start_value, typed
from uav_track.master import wind_vector
from uav_track.parameter_sets import ParameterSetError, finite_number, read_bounded_text, read_parameter_set

SECTIONS = ("fmus", "name_map", "scenario", "sampling", "fixed", "factors")
SCENARIO_DEFAULTS = {"step": 0.2, "duration": 300.0, "settle": 170.0, "bound": 10.0}
METHODS = ("grid", "random", "lhs")
#: Derived factors: name -> (unit, meaning).
DERIVED = {
    "wind.speed": ("m/s", "steady wind speed"),
    "wind.from": ("deg", "direction the wind blows from (0 = north, 270 = west)"),
    "mismatch.mass": ("1", "plant airframe.mass / controller airframe.mass"),
    "mismatch.drag": ("1", "plant airframe.parasiticDrag / controller airframe.parasiticDrag"),
}
_MISMATCH = {"mismatch.mass": "airframe.mass", "mismatch.drag": "airframe.parasiticDrag"}
#: Derived factor -> the parameters it sets.
_SETS = {
    "wind.speed": ("plant.environment.windNorth", "plant.environment.windEast"),
    "wind.from": ("plant.environment.windNorth", "plant.environment.windEast"),
    **{derived: (f"plant.{variable}",) for derived, variable in _MISMATCH.items()},
}


@dataclass
class Run:
    """One flight: its index, seed, the spec-level inputs and the FMU start values."""

    run: int
    seed: int
    inputs: dict[str, Any]
    plant: dict[str, Any]
    controller: dict[str, Any]


@dataclass
class Campaign:
    path: str
    plant_fmu: str
    controller_fmu: str
    name_map: dict[str, str]
    scenario: dict[str, float]
    method: str
    seed: int
    factors: list[Factor]
    fixed: dict[str, Any]
    runs: list[Run]
    plant_vars: dict = field(repr=False, default_factory=dict)
    controller_vars: dict = field(repr=False, default_factory=dict)
    #: The scenario file every run starts from (``scenario.parameters``), None without one.
    parameters: str | None = None

    @property
    def factor_names(self) -> list[str]:
        return [f.name for f in self.factors]

    def parameter_columns(self) -> list[str]:
        """Every FMU parameter some run sets, ``plant.*`` then ``controller.*``, first use first."""
        seen: dict[str, None] = {}
        for side in ("plant", "controller"):
            for r in self.runs:
                for name in getattr(r, side):
                    seen.setdefault(f"{side}.{name}", None)
        return list(seen)

    def fingerprint(self, fmu_hashes: tuple[str, str]) -> str:
        """Identifies the campaign: its runs, scenario, name map and the two FMUs' contents."""
        body = json.dumps(
            {
                "runs": [[r.run, r.seed, r.plant, r.controller] for r in self.runs],
                "scenario": self.scenario,
                "name_map": self.name_map,
                "fmus": list(fmu_hashes),
            },
            sort_keys=True,
            default=str,
        )
        return hashlib.sha256(body.encode()).hexdigest()[:16]


# ---- locating a key's line ---------------------------------------------------------------------


def _normal(key: str) -> str:
    return ".".join(part.strip().strip("\"'") for part in re.split(r"\.(?=(?:[^\"']*[\"'][^\"']*[\"'])*[^\"']*$)", key))


class _Lines:
    """Line numbers of tables and keys of a TOML text (1-based; 0 when not found)."""

    _header = re.compile(r"^\s*\[([^\[\]]+)\]\s*(#.*)?$")
    _key = re.compile(r"""^\s*((?:"[^"]*"|'[^']*'|[A-Za-z0-9_\-]+)(?:\s*\.\s*(?:"[^"]*"|'[^']*'|[A-Za-z0-9_\-]+))*)\s*=""")

    def __init__(self, text: str) -> None:
        self.where: dict[str, int] = {}
        table = ""
        for number, line in enumerate(text.splitlines(), 1):
            m = self._header.match(line)
            if m:
                table = _normal(m.group(1))
                self.where.setdefault(table, number)
                continue
            m = self._key.match(line)
            if m:
                full = (table + "." if table else "") + _normal(m.group(1))
                self.where.setdefault(full, number)

    def __call__(self, *path: str) -> int:
        full = ".".join(path)
        while full:
            if full in self.where:
                return self.where[full]
            full = full.rpartition(".")[0]
        return 0


# ---- reading ----------------------------------------------------------------------------------


def _flatten(table: dict, prefix: str = "") -> dict[str, Any]:
    """Bare dotted keys (``plant.environment.windEast = ...``) become nested tables in TOML; a
    factor is a table with one of FACTOR_KEYS, anything else nested is flattened back."""
    out = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and not (set(value) & FACTOR_KEYS):
            out.update(_flatten(value, name + "."))
        else:
            out[name] = value
    return out


def _variables(path: str) -> dict:
    md = read_model_description(path)
    return {v.name: v for v in md.modelVariables}


def load(path: str, seed: int | None = None) -> Campaign:
    """Reads, validates and samples a spec; raises SpecError naming the line of the first problem."""
    text = read_bounded_text(path, SpecError)  # a regular file of at most 1 MiB, UTF-8
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"\(at line (\d+), column (\d+)\)", str(e))
        where = f"{path}:{m.group(1)}" if m else path
        raise SpecError(f"{where}: not valid TOML: {re.sub(r' *[(]at line.*', '', str(e))}") from None
    except RecursionError:
        raise SpecError(f"{path}: not valid TOML for this reader: nested too deeply") from None
    lines = _Lines(text)

    def at(*keys: str) -> str:
        n = lines(*keys)
        return f"{path}:{n}" if n else path

    for section in data:
        if section not in SECTIONS:
            raise SpecError(f"{at(section)}: unknown section [{section}] (sections: {', '.join(SECTIONS)})")
        if not isinstance(data[section], dict):
            raise SpecError(f"{at(section)}: {section} must be a table [{section}]")
    base = os.path.dirname(os.path.abspath(path))

    # FMUs and their model descriptions.
    fmus = data.get("fmus", {})
    found = {}
    for side in ("plant", "controller"):
        if side not in fmus:
            raise SpecError(f"{at('fmus')}: [fmus] needs {side} = \"path/to/{side}.fmu\"")
        for key in fmus:
            if key not in ("plant", "controller"):
                raise SpecError(f"{at('fmus', key)}: unknown key fmus.{key} (plant, controller)")
        if not isinstance(fmus[side], str):
            raise SpecError(f"{at('fmus', side)}: fmus.{side} must be a path in quotes")
        file = os.path.normpath(os.path.join(base, fmus[side]))
        if not os.path.isfile(file):
            hint = " (build it: cargo run --release -p fmu-build)" if file.endswith(("UavPlant.fmu", "TrackingController.fmu")) else ""
            raise SpecError(f"{at('fmus', side)}: {side} FMU {file} not found{hint}")
        try:
            found[side] = (file, _variables(file))
        except Exception as e:  # not a zip, no model description, ...
            raise SpecError(f"{at('fmus', side)}: {file} is not a readable FMU: {e}") from None
    (plant_fmu, pvars), (controller_fmu, cvars) = found["plant"], found["controller"]
    sides = {"plant": pvars, "controller": cvars}

    name_map = data.get("name_map", {})
    for ours, theirs in name_map.items():
        if not isinstance(theirs, str) or theirs not in pvars:
            raise SpecError(f"{at('name_map', ours)}: name_map maps {ours!r} to {theirs!r}, which the plant FMU does not have")

    scenario = dict(SCENARIO_DEFAULTS)
    parameters = data.get("scenario", {}).get("parameters")
    for key, value in data.get("scenario", {}).items():
        if key == "parameters":
            continue
        if key not in SCENARIO_DEFAULTS:
            raise SpecError(f"{at('scenario', key)}: unknown key scenario.{key} "
                            f"({', '.join(SCENARIO_DEFAULTS)}, parameters)")
        if not finite_number(value):
            raise SpecError(f"{at('scenario', key)}: scenario.{key} must be a finite number, got {value!r}")
        scenario[key] = float(value)
    for key in ("step", "duration", "bound"):
        if scenario[key] <= 0:
            raise SpecError(f"{at('scenario', key)}: scenario.{key} must be > 0, got {scenario[key]:g}")
    if scenario["step"] > scenario["duration"]:
        raise SpecError(f"{at('scenario', 'step')}: scenario.step {scenario['step']:g} s is longer than duration {scenario['duration']:g} s")
    if not 0 <= scenario["settle"] < scenario["duration"]:
        raise SpecError(f"{at('scenario', 'settle')}: scenario.settle must be in [0, duration), got {scenario['settle']:g}")

    sampling = data.get("sampling", {})
    for key in sampling:
        if key not in ("method", "seed", "runs", "seed_to"):
            raise SpecError(f"{at('sampling', key)}: unknown key sampling.{key} (method, seed, runs, seed_to)")
    method = sampling.get("method", "grid")
    if method not in METHODS:
        raise SpecError(f"{at('sampling', 'method')}: sampling.method must be one of {', '.join(METHODS)}, got {method!r}")
    campaign_seed = sampling.get("seed", 0) if seed is None else seed
    if isinstance(campaign_seed, bool) or not isinstance(campaign_seed, int) or campaign_seed < 0:
        raise SpecError(f"{at('sampling', 'seed')}: sampling.seed must be an integer >= 0, got {campaign_seed!r}")
    n_runs = sampling.get("runs")
    if method == "grid" and n_runs is not None:
        raise SpecError(f"{at('sampling', 'runs')}: sampling.runs is for random / lhs; a grid flies every combination")
    if method != "grid" and (isinstance(n_runs, bool) or not isinstance(n_runs, int) or n_runs < 1):
        raise SpecError(f"{at('sampling', 'runs') if 'runs' in sampling else at('sampling')}: {method} sampling needs runs = N (an integer >= 1)")
    if method != "grid" and n_runs > MAX_RUNS:
        raise SpecError(f"{at('sampling', 'runs')}: runs = {n_runs} is more than a campaign may fly ({MAX_RUNS})")

    def target(name: str, where: str):
        side, _, variable = name.partition(".")
        if name in DERIVED:
            return None
        if side not in sides or not variable:
            raise SpecError(f"{where}: {name!r} is neither plant.<variable>, controller.<variable> nor one of {', '.join(DERIVED)}")
        v = sides[side].get(variable)
        if v is None:
            close = [n for n in sides[side] if n.lower() == variable.lower() or n.split(".")[-1] == variable.split(".")[-1]]
            hint = f" (did you mean {side}.{close[0]}?)" if close else ""
            raise SpecError(f"{where}: the {side} FMU has no variable {variable!r}{hint}")
        if v.causality != "parameter":
            raise SpecError(f"{where}: {name} is {'an' if v.causality[0] in 'aeiou' else 'a'} {v.causality}, not a parameter")
        return v

    seed_to = sampling.get("seed_to", [])
    if isinstance(seed_to, str):
        seed_to = [seed_to]
    for name in seed_to:
        v = target(name, at("sampling", "seed_to"))
        if v is None or v.type != "Integer":
            raise SpecError(f"{at('sampling', 'seed_to')}: seed_to names Integer parameters; {name} is not one")

    base = {}
    if parameters is not None:
        where = at("scenario", "parameters")
        if not isinstance(parameters, str):
            raise SpecError(f"{where}: scenario.parameters must be a path in quotes")
        parameters = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), parameters))
        try:
            from_file = read_parameter_set(parameters)
        except ParameterSetError as e:
            raise SpecError(f"{where}: {e}") from None
        for side in ("plant", "controller"):
            for variable, value in getattr(from_file, side).items():
                name = f"{side}.{variable}"
                base[name] = typed(value, target(name, f"{where}: {parameters}"), f"{where}: {parameters}")

    fixed = {}
    for name, value in _flatten(data.get("fixed", {})).items():
        where = at("fixed", name)
        v = target(name, where)
        fixed[name] = typed(value, v, where) if v is not None else derived_value(name, value, where)

    factors = []
    for name, spec in _flatten(data.get("factors", {})).items():
        where = at("factors", name)
        if name in fixed:
            raise SpecError(f"{where}: {name} is both fixed and a factor")
        v = target(name, where)
        factors.append(parse_factor(name, spec, v, method, where, lines("factors", name)))
    if not factors and method == "grid":
        raise SpecError(f"{at('factors')}: no [factors]: a campaign needs something that varies")

    # Derived factors may not fight the parameters they set.
    given = set(fixed) | {f.name for f in factors}
    for derived, sets in _SETS.items():
        if derived in given:
            for name in sets:
                if name in given:
                    raise SpecError(f"{at('factors', derived) if derived not in fixed else at('fixed', derived)}: {derived} sets {name}, which is given too")
                if name.partition(".")[2] not in pvars:
                    raise SpecError(f"{at('factors', derived) if derived not in fixed else at('fixed', derived)}: {derived} sets {name}, which the plant FMU does not have")
            if derived.startswith("mismatch.") and _MISMATCH[derived] not in cvars:
                raise SpecError(f"{at('factors', derived)}: {derived} needs controller.{_MISMATCH[derived]}, which the controller FMU does not have")
    # The scenario file's values the derived factors set instead.
    for derived, sets in _SETS.items():
        if derived in given:
            for name in sets:
                base.pop(name, None)
    if ("wind.speed" in given) != ("wind.from" in given):
        missing = "wind.from" if "wind.speed" in given else "wind.speed"
        where = at("factors", "wind.speed" if "wind.speed" in given else "wind.from")
        raise SpecError(f"{where}: wind.speed and wind.from go together; give {missing} as a factor or in [fixed]")

    if method == "grid":
        combinations = math.prod(len(f.levels) for f in factors)
        if combinations > MAX_RUNS:
            raise SpecError(f"{at('factors')}: the grid has {combinations} combinations, more than a campaign may fly "
                            f"({MAX_RUNS})")
    samples = sample(factors, method, campaign_seed, n_runs)
    runs = []
    for index, inputs in enumerate(samples):
        run_seed = int(np.random.SeedSequence([campaign_seed, index]).generate_state(1)[0]) % 2147483647
        values = {**base, **fixed, **inputs}
        plant, controller = {}, {}
        for name, value in values.items():
            if name in DERIVED:
                continue
            side, _, variable = name.partition(".")
            (plant if side == "plant" else controller)[variable] = value
        for name in seed_to:
            side, _, variable = name.partition(".")
            (plant if side == "plant" else controller)[variable] = run_seed
        if "wind.speed" in values:
            wn, we = wind_vector(float(values["wind.speed"]), float(values["wind.from"]))
            plant["environment.windNorth"], plant["environment.windEast"] = wn + 0.0, we + 0.0  # no -0.0
        for derived, variable in _MISMATCH.items():
            if derived in values:
                design = controller.get(variable, start_value(cvars[variable]))
                plant[variable] = float(values[derived]) * float(design)
        # Sampled and derived values must be acceptable too: checked here, before any run.
        for side, chosen in (("plant", plant), ("controller", controller)):
            for variable, value in chosen.items():
                source = next((f for f in factors if f.name in (f"{side}.{variable}",)), None)
                derived_from = [f for f in factors if f.name in DERIVED]
                line = source.line if source else (derived_from[0].line if derived_from else 0)
                where = f"{path}:{line}" if line else path
                chosen[variable] = typed(value, sides[side][variable], f"{where}: run {index}")
        runs.append(Run(index, run_seed, dict(inputs), plant, controller))
    return Campaign(path, plant_fmu, controller_fmu, dict(name_map), scenario, method, campaign_seed,
                    factors, fixed, runs, pvars, cvars, parameters)
