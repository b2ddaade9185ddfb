"""The factors of a campaign spec: one ``[factors]`` entry read and checked (a list of values, a
range, or a distribution), and the sample drawn from all of them (a grid, random or Latin
hypercube)."""

from __future__ import annotations

import itertools
import math
from statistics import NormalDist
from typing import Any

import numpy as np

from uav_track.campaign.values import MAX_RUNS, Factor, SpecError, typed
from uav_track.parameter_sets import finite_number

DISTRIBUTIONS = {"uniform": ("low", "high"), "loguniform": ("low", "high"), "normal": ("mean", "std")}
FACTOR_KEYS = {"values", "range", "count", "step", "distribution", "low", "high", "mean", "std"}


def derived_value(name: str, value: Any, where: str) -> float:
    if not finite_number(value):
        raise SpecError(f"{where}: {name} must be a finite number, got {value!r}")
    if name == "wind.speed" and value < 0:
        raise SpecError(f"{where}: wind.speed must be >= 0, got {value!r}")
    if name.startswith("mismatch.") and value <= 0:
        raise SpecError(f"{where}: {name} is a ratio and must be > 0, got {value!r}")
    return float(value)


def parse_factor(name: str, spec: Any, variable, method: str, where: str, line: int) -> Factor:
    kind = variable.type if variable is not None else "Real"
    check = (lambda x: typed(x, variable, where)) if variable is not None else (lambda x: derived_value(name, x, where))
    if isinstance(spec, list):
        spec = {"values": spec}
    if not isinstance(spec, dict):
        raise SpecError(f"{where}: factor {name} needs values = [...], range = [low, high] or distribution = \"...\"")
    unknown = sorted(set(spec) - FACTOR_KEYS)
    if unknown:
        raise SpecError(f"{where}: unknown key {unknown[0]!r} in factor {name} ({', '.join(sorted(FACTOR_KEYS))})")
    forms = [k for k in ("values", "range", "distribution") if k in spec]
    if len(forms) != 1:
        raise SpecError(f"{where}: factor {name} needs exactly one of values, range, distribution")
    f = Factor(name, line, type=kind)
    if "values" in spec:
        values = spec["values"]
        if not isinstance(values, list) or not values:
            raise SpecError(f"{where}: {name}: values must be a non-empty list")
        f.levels = [check(x) for x in values]
        return f
    if "range" in spec:
        r = spec["range"]
        if not (isinstance(r, list) and len(r) == 2 and all(finite_number(x) for x in r)):
            raise SpecError(f"{where}: {name}: range must be [low, high], got {r!r}")
        if kind not in ("Real", "Integer"):
            raise SpecError(f"{where}: {name} is {kind}: give values = [...], not a range")
        lo, hi = float(r[0]), float(r[1])
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            raise SpecError(f"{where}: {name}: bad range [{r[0]}, {r[1]}]: low must be <= high")
        check(lo), check(hi)
        f.low, f.high = lo, hi
        if "count" in spec and "step" in spec:
            raise SpecError(f"{where}: {name}: give count or step, not both")
        if "count" in spec:
            n = spec["count"]
            if isinstance(n, bool) or not isinstance(n, int) or n < 1 or (n > 1 and lo == hi):
                raise SpecError(f"{where}: {name}: count must be an integer >= 1 (1 for an empty range), got {n!r}")
            if n > MAX_RUNS:
                raise SpecError(f"{where}: {name}: count = {n} is more levels than a campaign may fly ({MAX_RUNS})")
            f.levels = [check(x) for x in np.linspace(lo, hi, n)] if n > 1 else [check(lo)]
        elif "step" in spec:
            s = spec["step"]
            if not finite_number(s) or not s > 0:
                raise SpecError(f"{where}: {name}: step must be a finite number > 0, got {s!r}")
            levels = (hi - lo) / s + 1e-9
            if not levels < MAX_RUNS:
                raise SpecError(f"{where}: {name}: step = {s!r} makes more levels than a campaign may fly ({MAX_RUNS})")
            n = int(math.floor(levels)) + 1
            f.levels = [check(lo + k * s) for k in range(n)]
        elif kind == "Integer":
            if lo != int(lo) or hi != int(hi):
                raise SpecError(f"{where}: {name} is Integer: its range needs integer ends")
            if hi - lo + 1 > MAX_RUNS:
                raise SpecError(f"{where}: {name}: the range has {int(hi - lo + 1)} integers, more levels than a "
                                f"campaign may fly ({MAX_RUNS})")
            f.levels = list(range(int(lo), int(hi) + 1))
        elif method == "grid":
            raise SpecError(f"{where}: {name}: a grid needs count = n or step = s for the range of a Real")
        return f
    dist = spec["distribution"]
    if dist not in DISTRIBUTIONS:
        raise SpecError(f"{where}: {name}: distribution must be one of {', '.join(DISTRIBUTIONS)}, got {dist!r}")
    if method == "grid":
        raise SpecError(f"{where}: {name}: a distribution needs sampling.method = \"random\" or \"lhs\"")
    if kind != "Real":
        raise SpecError(f"{where}: {name} is {kind}: distributions are for Real parameters (use a range or values)")
    params = {}
    for key in DISTRIBUTIONS[dist]:
        value = spec.get(key)
        if not finite_number(value):
            raise SpecError(f"{where}: {name}: a {dist} distribution needs {' and '.join(DISTRIBUTIONS[dist])} (numbers)")
        params[key] = float(value)
    extra = sorted(set(spec) - {"distribution", *DISTRIBUTIONS[dist]})
    if extra:
        raise SpecError(f"{where}: {name}: {extra[0]} is not a parameter of a {dist} distribution")
    if dist in ("uniform", "loguniform") and not params["low"] < params["high"]:
        raise SpecError(f"{where}: {name}: bad range: low {params['low']:g} must be < high {params['high']:g}")
    if dist == "loguniform" and params["low"] <= 0:
        raise SpecError(f"{where}: {name}: loguniform needs low > 0")
    if dist == "normal" and not params["std"] > 0:
        raise SpecError(f"{where}: {name}: std must be > 0")
    if dist != "normal":
        check(params["low"]), check(params["high"])
    f.distribution, f.params = dist, params
    return f


def sample(factors: list[Factor], method: str, seed: int, n_runs: int | None) -> list[dict[str, Any]]:
    if method == "grid":
        combos = itertools.product(*[f.levels for f in factors])
        return [dict(zip([f.name for f in factors], combo)) for combo in combos]
    rng = np.random.default_rng(seed)
    columns = {}
    for f in factors:
        if method == "lhs":  # one sample in each of n equal-probability strata, strata shuffled
            u = (rng.permutation(n_runs) + rng.random(n_runs)) / n_runs
        else:
            u = rng.random(n_runs)
        columns[f.name] = [_quantile(f, float(x)) for x in u]
    return [{name: columns[name][k] for name in columns} for k in range(n_runs)]


def _quantile(f: Factor, u: float) -> Any:
    """The factor's value at probability u in [0, 1): inverse CDF sampling (random and LHS alike)."""
    if f.distribution == "normal":
        return NormalDist(f.params["mean"], f.params["std"]).inv_cdf(min(max(u, 1e-12), 1 - 1e-12))
    if f.distribution == "loguniform":
        lo, hi = math.log(f.params["low"]), math.log(f.params["high"])
        return math.exp(lo + u * (hi - lo))
    if f.distribution == "uniform":
        return f.params["low"] + u * (f.params["high"] - f.params["low"])
    if f.levels is not None:  # a list, an Integer range, or a range with count / step: its levels
        return f.levels[min(int(u * len(f.levels)), len(f.levels) - 1)]
    return f.low + u * (f.high - f.low)
