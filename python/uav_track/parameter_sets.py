"""Parameter sets: start values for the two FMUs of a closed loop, by variable name, as JSON.

The project's one parameter-set format: the scenario files in ``scenarios/`` (the paper's, each
aircraft's; fmu-build reads the same files for the SSP archives), ``uav-track fly --params FILE``,
the identify command's output, a campaign spec's ``[scenario] parameters`` and the campaign
report's replay sets. :class:`ParameterSet` is what they pass around; :func:`read_parameter_set`
reads one the way the FMUs read a file a parameter names (:func:`read_bounded_text`, also used
for the campaign specs) and refuses anything else in one line (:class:`ParameterSetError`).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uav_track.paths import ROOT

#: The folder of the scenario files (one parameter set each).
SCENARIOS = os.path.join(ROOT, "scenarios")
#: How many files a chain of ``extends`` may name (a cycle is refused, not followed); as
#: fmu-build's ``MAX_EXTENDS``.
MAX_EXTENDS = 8


def scenario_file(name: str) -> str:
    """The path of ``scenarios/<name>.json`` (``paper``, ``light_turbulence``, ``aerosonde_6dof``,
    ``jsbsim_c172x``, ...)."""
    return os.path.join(SCENARIOS, f"{name}.json")

__all__ = [
    "ParameterSet",
    "ParameterSetError",
    "read_parameter_set",
    "write_parameter_set",
    "scenario_file",
    "paper_scenario",
    "SCENARIOS",
    "read_bounded_text",
    "finite_number",
    "MAX_FILE_BYTES",
]


@dataclass
class ParameterSet:
    """Start values for the two FMUs of a closed loop, by FMU variable name.

    Stored as a JSON file (``read_parameter_set`` / ``write_parameter_set``)::

        {
          "comment": "what these values are for, where they came from",
          "extends": "paper.json",
          "controller": {"link.latency": 1.6, "ell": 0.1},
          "plant": {"environment.windEast": 3.0}
        }

    ``controller`` and ``plant`` map variable names (as in ``docs`` / the model descriptions) to
    numbers, booleans or strings; both are optional. ``extends`` (optional) names another set,
    relative to this file's folder, whose values are read first: this file's win. ``uav-track fly --params FILE`` and
    ``connect_by_name(**parameter_set.start_values())`` take it. Values given on the command line
    win over the file.
    """

    controller: dict[str, Any] = field(default_factory=dict)
    plant: dict[str, Any] = field(default_factory=dict)
    comment: str = ""

    def start_values(self) -> dict[str, dict[str, Any]]:
        """``plant_start`` and ``controller_start`` for :func:`connect_by_name`."""
        return {"plant_start": dict(self.plant), "controller_start": dict(self.controller)}

    def wind(self) -> dict[str, Any]:
        """The plant's steady wind, its ``environment.wind*`` values (the paper's:
        ``{"environment.windNorth": 0.0, "environment.windEast": 3.0, "environment.windDown": 0.0}``)."""
        return {name: value for name, value in self.plant.items() if name.startswith("environment.wind")}

    def merged(self, other: "ParameterSet") -> "ParameterSet":
        """This set with ``other``'s values on top."""
        return ParameterSet(
            controller={**self.controller, **other.controller},
            plant={**self.plant, **other.plant},
            comment=self.comment or other.comment,
        )


class ParameterSetError(ValueError):
    """A parameter file that cannot be used; the message names the file and what is wrong."""


#: The largest parameter-set or campaign-spec file read, bytes: the limit the FMUs apply to any
#: file a parameter names (``MAX_PARAMETER_FILE_BYTES`` of ``src/param_file.rs``).
MAX_FILE_BYTES = 1 << 20


def _not_regular(mode: int) -> str | None:
    import stat

    for test, what in ((stat.S_ISREG, None), (stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return what
    return "not a regular file"


def read_bounded_text(path: str, error: type[Exception], limit: int = MAX_FILE_BYTES) -> str:
    """The UTF-8 text of the regular file ``path``, read the way the FMUs read a file a parameter
    names (``src/param_file.rs``): anything but a regular file is refused (checked before and
    after opening), it is opened without blocking (a FIFO nobody writes cannot hang the caller),
    its size is checked against ``limit`` before reading and the read stops one byte past it.
    Every problem raises ``error("<path>: ...")``, one line."""
    try:
        kind = _not_regular(os.stat(path).st_mode)
    except OSError as e:
        raise error(f"{path}: cannot read: {e.strerror}") from None
    if kind:
        raise error(f"{path}: is {kind}, not a regular file; only regular files are read")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except OSError as e:
        raise error(f"{path}: cannot read: {e.strerror}") from None
    with os.fdopen(fd, "rb") as f:
        st = os.fstat(f.fileno())
        kind = _not_regular(st.st_mode)
        if kind:
            raise error(f"{path}: is {kind}, not a regular file; only regular files are read")
        shown = f"{limit}-byte ({limit >> 20} MiB)" if limit % (1 << 20) == 0 else f"{limit}-byte"
        if st.st_size > limit:
            raise error(f"{path}: {st.st_size} bytes is larger than the {shown} limit")
        data = f.read(limit + 1)
    if len(data) > limit:
        raise error(f"{path}: grew past the {shown} limit while it was read")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise error(f"{path}: not UTF-8 text (byte {e.start})") from None


def finite_number(value: Any) -> bool:
    """A number (not a boolean) that is finite as a float: an integer too large for a float
    (JSON and TOML allow any number of digits) is not."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def _name(name: str) -> str:
    """A name for a one-line message: as it is when printable, else quoted with escapes."""
    return name if name.isprintable() else repr(name)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:20]}...({len(text)} characters)"


def read_parameter_set(path: str) -> ParameterSet:
    """Reads a :class:`ParameterSet` JSON file, and the files it extends; raises
    :class:`ParameterSetError` naming the file and the problem (missing, not a regular file, over
    :data:`MAX_FILE_BYTES`, not UTF-8, not JSON, unknown section, a value that is not a finite
    number, a boolean or a string, a chain of ``extends`` that is too long or a cycle)."""
    chain = [os.path.abspath(path)]
    own, base = _read_one(path)
    sets = [own]
    while base is not None:
        file = os.path.join(os.path.dirname(chain[-1]), base)
        if len(chain) >= MAX_EXTENDS or os.path.abspath(file) in chain:
            raise ParameterSetError(f"{path}: extends {file} in a chain of more than {MAX_EXTENDS} files or a cycle")
        chain.append(os.path.abspath(file))
        parent, base = _read_one(file)
        sets.append(parent)
    result = sets.pop()
    while sets:
        result = result.merged(sets.pop())
    result.comment = own.comment
    return result


def _read_one(path: str) -> tuple[ParameterSet, str | None]:
    """One parameter-set file and the file it extends (None: none)."""
    import json

    text = read_bounded_text(path, ParameterSetError)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise ParameterSetError(f"{path}: line {e.lineno}: not JSON: {e.msg}") from None
    except RecursionError:
        raise ParameterSetError(f"{path}: not JSON this reader takes: nested too deeply") from None
    except ValueError as e:  # an integer of more than 4300 digits
        raise ParameterSetError(f"{path}: not JSON this reader takes: {str(e).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise ParameterSetError(f"{path}: expected a JSON object with 'controller' and/or 'plant'")
    unknown = sorted(set(data) - {"controller", "plant", "comment", "extends"})
    if unknown:
        raise ParameterSetError(f"{path}: unknown section {unknown[0]!r} (sections: controller, plant, comment, "
                                "extends)")
    sections = {}
    for section in ("controller", "plant"):
        values = data.get(section, {})
        if not isinstance(values, dict):
            raise ParameterSetError(f"{path}: '{section}' must be an object of name: value")
        for name, value in values.items():
            if not (isinstance(value, (bool, str)) or finite_number(value)):
                raise ParameterSetError(f"{path}: {section}.{_name(name)} = {_short(value)} is not a finite number, "
                                        "a boolean or a string")
        sections[section] = dict(values)
    for key in ("comment", "extends"):
        if not isinstance(data.get(key, ""), str):
            raise ParameterSetError(f"{path}: '{key}' must be a string")
    return ParameterSet(comment=data.get("comment", ""), **sections), data.get("extends")


def paper_scenario() -> ParameterSet:
    """The paper's scenario, ``scenarios/paper.json``: its gains, orbit, wind and start (the
    FMUs' start values, spelled once)."""
    return read_parameter_set(scenario_file("paper"))


def write_parameter_set(path: str, parameters: ParameterSet) -> None:
    """Writes a :class:`ParameterSet` as the JSON that :func:`read_parameter_set` reads."""
    import json

    data: dict[str, Any] = {}
    if parameters.comment:
        data["comment"] = parameters.comment
    data["controller"] = dict(parameters.controller)
    data["plant"] = dict(parameters.plant)
    with open(path, "w", encoding="utf-8") as f:
        json.dump(data, f, indent=2)
        f.write("\n")
