"""The terms of a campaign spec shared by its reader (:mod:`.spec`) and its factor parser
(:mod:`.factors`): the error a spec is refused with, a factor, the most runs a campaign may
fly, and values typed by the model description's declared type and range."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from uav_track.parameter_sets import finite_number

#: Most runs a campaign may have, and so most levels of one factor: a typo such as step = 1e-9
#: is refused at once instead of enumerating 10^9 levels (at ~8 runs/s a worker, 100 000 runs
#: are 3.5 h on one worker).
MAX_RUNS = 100_000


class SpecError(ValueError):
    """A spec that cannot be run; the message is ``FILE:LINE: what is wrong``."""


@dataclass
class Factor:
    name: str
    line: int
    levels: list | None = None  # values, or the grid levels of a range
    low: float | None = None
    high: float | None = None
    distribution: str | None = None
    params: dict = field(default_factory=dict)
    type: str = "Real"  # of the target variable ("Real" for derived factors)


def _bound(v, attr):
    raw = getattr(v, attr, None)
    try:
        return float(raw) if raw not in (None, "") else None
    except ValueError:
        return None


def typed(value: Any, variable, where: str) -> Any:
    """``value`` as the declared type of ``variable``, inside its declared [min, max]; raises
    SpecError("<where>: ...") otherwise."""
    kind = variable.type
    if kind == "Boolean":
        if not isinstance(value, bool):
            raise SpecError(f"{where}: {variable.name} is Boolean, got {value!r} (write true or false)")
        return value
    if kind == "String":
        if not isinstance(value, str):
            raise SpecError(f"{where}: {variable.name} is a String, got {value!r} (write it in quotes)")
        return value
    if kind not in ("Real", "Integer"):
        raise SpecError(f"{where}: {variable.name} is of type {kind}, which campaigns do not set")
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise SpecError(f"{where}: {variable.name} is {kind}, got {value!r}")
    if not finite_number(value):
        raise SpecError(f"{where}: {variable.name} = {value!r} is not finite (as a 64-bit float)")
    if kind == "Integer":
        if float(value) != int(value):
            raise SpecError(f"{where}: {variable.name} is Integer, got {value!r}")
        value = int(value)
    else:
        value = float(value)
    lo, hi = _bound(variable, "min"), _bound(variable, "max")
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        unit = f" {variable.unit}" if getattr(variable, "unit", None) else ""
        raise SpecError(f"{where}: {variable.name} = {value!r} is outside its declared range [{lo:g}, {hi:g}]{unit}")
    return value


def start_value(variable) -> Any:
    """The model description's start value, typed (None if it has none)."""
    raw = variable.start
    if raw is None:
        return None
    if variable.type == "Real":
        return float(raw)
    if variable.type == "Integer":
        return int(raw)
    if variable.type == "Boolean":
        return raw in (True, "true", "1", 1)
    return raw
