"""The report of a campaign: one HTML page and one PNG sheet from a results CSV.

Shows the distribution of the max distance after the settle time (histogram and CDF) against the
bound, the pass rate, for wind campaigns (factors wind.speed and wind.from) the pass rate over
speed x direction, the max distance against each factor (box plots for a factor with few
levels, scatter otherwise), the ten worst runs with the inputs that vary, their time inside the
bound, saturation time and airspeed command range, and for each of them a parameter file
(``replay/run-NNNNN.json``, the main job's ParameterSet format) and the exact command that flies
that run alone with the main job and draws its Fig. 3 panels: the campaign's plant and
controller FMUs, its name map (``replay/name_map.json``) and every parameter it set, so that the
replay's metrics are the campaign's (``tests/python/test_campaign.py``). Numbers are rounded to
what they mean: distances to 0.1 m (0.01 m below 1 m), times and airspeeds to 0.1, parameters to
3 significant digits; the CSV keeps every digit.
"""

from __future__ import annotations

import base64
import csv
import json
import math
import os
import shlex

import numpy as np

from uav_track.campaign.run import METRICS
from uav_track.parameter_sets import ParameterSet, write_parameter_set
from uav_track.paths import ROOT


class ReportError(ValueError):
    pass


def _number(text: str) -> float:
    try:
        return float(text) if text != "" else math.nan
    except ValueError:
        return math.nan


def _value(text: str):
    """A table cell back as the value the FMU was given (bool, int, float or string)."""
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def _load(results: str):
    try:
        with open(results, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise ReportError(f"{results}: cannot read: {e.strerror}") from None
    if not rows or "max_distance" not in rows[0]:
        raise ReportError(f"{results}: not a campaign results file (no rows, or no max_distance column)")
    try:
        with open(results + ".json") as f:
            meta = json.load(f)
    except (OSError, ValueError):
        raise ReportError(f"{results}.json (written by `campaign run` beside the results) is missing or unreadable") from None
    return rows, meta


def _worst(rows, n=10):
    """The n runs that flew with the largest max distance (failures have their own table)."""
    return sorted((r for r in rows if r["status"] == "ok"), key=lambda r: (-_number(r["max_distance"]), int(r["run"])))[:n]


def _declared(fmu: str) -> dict:
    """name -> start value (typed) of an FMU's variables; {} if the file is gone."""
    try:
        from fmpy import read_model_description

        md = read_model_description(fmu)
    except Exception:
        return {}
    starts = {}
    for v in md.modelVariables:
        if v.start is not None:
            starts[v.name] = {"Real": float, "Integer": int, "Boolean": lambda x: str(x).lower() in ("true", "1")}.get(v.type, str)(v.start)
        else:
            starts[v.name] = None
    return starts


def _shown_path(path: str) -> str:
    rel = os.path.relpath(os.path.abspath(path), ROOT)
    return path if rel.startswith("..") else rel


def _replay(row, meta, folder: str, scenario, declared=None) -> tuple[str, str]:
    """Writes the run's ParameterSet (and the campaign's name map); returns (file, the main-job
    command that flies it alone: the campaign's plant and controller FMUs, name map, step and
    duration, and every parameter the campaign set)."""
    plant_vars, controller_vars = declared or (_declared(meta["plant_fmu"]), _declared(meta["controller_fmu"]))
    plant = {k[6:]: _value(v) for k, v in row.items() if k.startswith("plant.") and v != ""}
    controller = {k[11:]: _value(v) for k, v in row.items() if k.startswith("controller.") and v != ""}
    # The main job flies the paper's wind unless the file sets one: always give the run's (the
    # plant's own start value when the campaign did not set it).
    for name in ("environment.windNorth", "environment.windEast"):
        if name in plant_vars:
            plant.setdefault(name, plant_vars[name] if plant_vars[name] is not None else 0.0)
    # The campaign flew the controller's own link.hold (off unless the spec sets it): written
    # out, so the replay does not depend on the main job's default (--hold tells sameStep).
    if "link.hold" in controller_vars or not controller_vars:
        controller.setdefault("link.hold", controller_vars.get("link.hold") or "off")
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, f"run-{int(row['run']):05d}.json")
    write_parameter_set(path, ParameterSet(controller=controller, plant=plant,
                                           comment=f"run {row['run']} of campaign {row['campaign']} ({meta['spec']})"))
    command = ["bash", "scripts/fly-paper-scenario.sh", "--params", _shown_path(path),
               "--plant-fmu", _shown_path(meta["plant_fmu"]), "--controller-fmu", _shown_path(meta["controller_fmu"])]
    if meta.get("name_map"):
        name_map = os.path.join(folder, "name_map.json")
        with open(name_map, "w", encoding="utf-8") as f:
            json.dump(meta["name_map"], f, indent=2, sort_keys=True)
        command += ["--name-map", _shown_path(name_map)]
    command += ["--step", f"{scenario['step']!r}", "--duration", f"{scenario['duration']!r}",
                "--out", os.path.join("out", "replay", f"run-{int(row['run']):05d}")]
    return path, " ".join(shlex.quote(c) for c in command)


def _changed_fmus(rows, meta) -> list[str]:
    """The FMU files whose GUID is not the campaign's any more (rebuilt since): their replays
    may not reproduce the campaign."""
    changed = []
    for side in ("plant", "controller"):
        try:
            from fmpy import read_model_description

            guid = read_model_description(meta[f"{side}_fmu"]).guid
        except Exception:
            changed.append(f"{meta[side + '_fmu']} (missing)")
            continue
        if rows and rows[0].get(f"{side}_guid") and rows[0][f"{side}_guid"] != guid:
            changed.append(meta[f"{side}_fmu"])
    return changed


def _figure(rows, meta, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    bound = float(meta["scenario"]["bound"])
    ok = [r for r in rows if r["status"] == "ok"]
    d = np.array([_number(r["max_distance"]) for r in ok])
    factors = meta["factors"]
    wind = wind_map(rows, meta) is not None
    n_panels = 2 + wind + len(factors)
    cols = 3
    n_rows = math.ceil(n_panels / cols)
    fig, axes = plt.subplots(n_rows, cols, figsize=(15, 4.2 * n_rows), squeeze=False)
    passed = sum(r["pass"] == "true" for r in rows)
    fig.suptitle(f"{os.path.basename(meta['spec'])}: {len(rows)} runs, {len(rows) - len(ok)} failed, "
                 f"pass rate {100.0 * passed / len(rows):.1f} % (max distance after {meta['scenario']['settle']:g} s "
                 f"<= {bound:g} m)")
    a = axes[0, 0]
    if len(d):
        a.hist(d, bins=min(40, max(10, len(d) // 8)), color="tab:blue", alpha=0.8)
    a.axvline(bound, color="k", ls="--", label=f"bound {bound:g} m")
    a.set(xlabel="max distance after settle (m)", ylabel="runs", title="max distance: histogram")
    a.legend(fontsize=8)
    a = axes[0, 1]
    if len(d):
        x = np.sort(d)
        a.step(x, np.arange(1, len(x) + 1) / len(rows), where="post", color="tab:blue")
    a.axvline(bound, color="k", ls="--", label=f"bound {bound:g} m")
    a.set(xlabel="max distance after settle (m)", ylabel="fraction of all runs", title="max distance: CDF (failures never reach 1)", ylim=(0, 1.02))
    a.legend(fontsize=8)
    if wind:
        _wind_panel(axes[0, 2], rows, meta)
    for k, name in enumerate(factors, start=wind):
        a = axes[(2 + k) // cols, (2 + k) % cols]
        x = [_value(r.get(name, "")) for r in ok]
        levels = sorted(set(x), key=lambda v: (isinstance(v, str), v))
        if len(levels) <= 12:
            data = [[di for xi, di in zip(x, d) if xi == level] for level in levels]
            a.boxplot(data, tick_labels=[f"{v:g}" if isinstance(v, float) else str(v) for v in levels])
        else:
            a.plot(x, d, ".", ms=4)
        a.axhline(bound, color="k", ls="--")
        a.set(xlabel=name, ylabel="max distance (m)", title=f"max distance vs {name}")
    for k in range(n_panels, n_rows * cols):
        axes[k // cols, k % cols].axis("off")
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.35 / (4.2 * n_rows)))
    fig.savefig(path, dpi=90)
    plt.close(fig)


#: Parameter columns a derived factor sets (shown through the factor, not again).
DERIVED_COLUMNS = {
    "wind.speed": ("plant.environment.windNorth", "plant.environment.windEast"),
    "wind.from": ("plant.environment.windNorth", "plant.environment.windEast"),
    "mismatch.mass": ("plant.airframe.mass",),
    "mismatch.drag": ("plant.airframe.parasiticDrag",),
}


def _distance(x: float) -> str:
    """A distance in m: to 0.1 m (0.01 m below 1 m), what a tracking error means."""
    if not math.isfinite(x):
        return "-"
    return f"{x:.2f}" if abs(x) < 1.0 else f"{x:.1f}"


def _cell_text(text: str) -> str:
    """A parameter or factor value as the table shows it: integers, booleans and strings as
    they are, other numbers to 3 significant digits (whole numbers from 100 on)."""
    value = _value(text)
    if isinstance(value, float):
        return f"{value:.0f}" if abs(value) >= 100 else f"{value:.3g}"
    return str(value).lower() if isinstance(value, bool) else str(value)


def inputs_shown(rows, meta) -> tuple[list[str], dict[str, str]]:
    """(columns that vary between runs: the factors, then other parameters that vary and are
    not set by a derived factor; parameters equal in every run -> their value)."""
    derived = {c for f in meta["factors"] for c in DERIVED_COLUMNS.get(f, ())}
    params = [c for c in rows[0] if c.startswith(("plant.", "controller.")) and c not in meta["factors"]]
    varying = [c for c in params if c not in derived and len({r.get(c, "") for r in rows}) > 1]
    fixed = {c: rows[0][c] for c in params if c not in derived and len({r.get(c, "") for r in rows}) == 1 and rows[0][c] != ""}
    return meta["factors"] + varying, fixed


def _levels(values: list[float], kind: str) -> tuple[list[str], list[int]]:
    """Labels and the level index of each value: the values themselves when there are at most
    12, else bins (speed: 6 equal bins; direction: 8 sectors of 45 deg around N, NE, ...)."""
    distinct = sorted(set(values))
    if len(distinct) <= 12:
        return [f"{v:g}" for v in distinct], [distinct.index(v) for v in values]
    if kind == "from":
        labels = [f"{c} ({45 * k:g})" for k, c in enumerate(("N", "NE", "E", "SE", "S", "SW", "W", "NW"))]
        return labels, [int(((v % 360.0) + 22.5) // 45.0) % 8 for v in values]
    edges = np.linspace(min(values), max(values), 7)
    labels = [f"{edges[k]:.1f}-{edges[k + 1]:.1f}" for k in range(6)]
    return labels, [min(int(np.searchsorted(edges, v, side="right")) - 1, 5) for v in values]


def wind_map(rows, meta):
    """For a campaign with the factors wind.speed and wind.from: (speed labels, direction
    labels, runs[i][j], passed[i][j]); None otherwise. Failed runs count as not passed."""
    if not {"wind.speed", "wind.from"} <= set(meta["factors"]):
        return None
    speeds, si = _levels([_number(r["wind.speed"]) for r in rows], "speed")
    directions, di = _levels([_number(r["wind.from"]) for r in rows], "from")
    runs = np.zeros((len(speeds), len(directions)), dtype=int)
    passed = np.zeros_like(runs)
    for r, i, j in zip(rows, si, di):
        runs[i, j] += 1
        passed[i, j] += r["pass"] == "true"
    return speeds, directions, runs, passed


def _wind_panel(a, rows, meta) -> None:
    speeds, directions, runs, passed = wind_map(rows, meta)
    rate = np.where(runs > 0, passed / np.maximum(runs, 1), np.nan)
    image = a.imshow(rate, cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto", origin="lower")
    for i in range(len(speeds)):
        for j in range(len(directions)):
            if runs[i, j]:
                a.text(j, i, f"{passed[i, j]}/{runs[i, j]}", ha="center", va="center", fontsize=7)
    a.set_xticks(range(len(directions)), directions, fontsize=7, rotation=45 if len(directions) > 8 else 0)
    a.set_yticks(range(len(speeds)), speeds, fontsize=7)
    a.set(xlabel="wind from (deg)", ylabel="wind speed (m/s)", title="pass rate: wind speed x direction")
    a.figure.colorbar(image, ax=a, fraction=0.046, pad=0.02)


def by_factor(rows, meta) -> dict[str, list[tuple[str, int, int, float, float]]]:
    """For each factor with at most 12 levels: (level, runs, passed, median and largest max
    distance of the runs that flew) per level."""
    tables = {}
    for name in meta["factors"]:
        levels = sorted({_value(r.get(name, "")) for r in rows}, key=lambda v: (isinstance(v, str), v))
        if len(levels) > 12:
            continue
        table = []
        for level in levels:
            group = [r for r in rows if _value(r.get(name, "")) == level]
            d = [_number(r["max_distance"]) for r in group if r["status"] == "ok"]
            text = f"{level:g}" if isinstance(level, float) else str(level)
            table.append((text, len(group), sum(r["pass"] == "true" for r in group),
                          float(np.median(d)) if d else math.nan, max(d) if d else math.nan))
        tables[name] = table
    return tables


def summary_lines(results: str) -> list[str]:
    """The report's figures as text (what ``campaign.py report`` prints)."""
    rows, meta = _load(results)
    ok = [r for r in rows if r["status"] == "ok"]
    passed = sum(r["pass"] == "true" for r in rows)
    s = meta["scenario"]
    lines = [f"{len(rows)} runs, {len(rows) - len(ok)} failed, {passed} passed: pass rate {100.0 * passed / len(rows):.1f} % "
             f"(max distance after {s['settle']:g} s <= {s['bound']:g} m)"]
    d = np.array([_number(r["max_distance"]) for r in ok])
    if len(d):
        q = np.percentile(d, [50, 90, 99, 100])
        lines.append(f"max distance: median {_distance(q[0])} m, 90 % {_distance(q[1])} m, 99 % {_distance(q[2])} m, "
                     f"largest {_distance(q[3])} m")
    for name, table in by_factor(rows, meta).items():
        lines.append(f"{name:>12s}: " + "; ".join(f"{lv}: {p}/{n} pass, median {_distance(med)} m, max {_distance(mx)} m"
                                                 for lv, n, p, med, mx in table))
    wind = wind_map(rows, meta)
    if wind is not None:
        speeds, directions, runs, passed = wind
        w = max(6, *(len(d) for d in directions))
        lines.append("pass rate by wind speed (m/s) x from (deg) " + " ".join(f"{d:>{w}s}" for d in directions))
        for i, speed in enumerate(speeds):
            lines.append(f"{speed:>42s} " + " ".join(f"{100 * passed[i, j] / runs[i, j]:{w - 1}.0f}%" if runs[i, j]
                                                     else " " * (w - 1) + "-" for j in range(len(directions))))
    return lines


def write_report(results: str, out: str | None = None) -> str:
    """Writes ``report.html``, ``report.png`` and ``replay/*.json`` into ``out``; returns the HTML path."""
    rows, meta = _load(results)
    out = out or os.path.splitext(results)[0] + "-report"
    os.makedirs(out, exist_ok=True)
    png = os.path.join(out, "report.png")
    _figure(rows, meta, png)
    scenario = meta["scenario"]
    ok = [r for r in rows if r["status"] == "ok"]
    d = np.array([_number(r["max_distance"]) for r in ok])
    passed = sum(r["pass"] == "true" for r in rows)
    worst = _worst(rows)
    shown, fixed = inputs_shown(rows, meta)
    wind = wind_map(rows, meta)
    if wind is not None:
        speeds, directions, runs, n_passed = wind
        wind = {"directions": directions, "rows": [
            (speed, [{"hue": f"{120 * n_passed[i, j] / runs[i, j]:.0f}", "passed": n_passed[i, j], "runs": runs[i, j],
                      "percent": f"{100 * n_passed[i, j] / runs[i, j]:.0f}"} if runs[i, j] else None
                     for j in range(len(directions))])
            for i, speed in enumerate(speeds)]}
    commands, worst_rows = [], []
    declared = _declared(meta["plant_fmu"]), _declared(meta["controller_fmu"])
    for r in worst:
        path, command = _replay(r, meta, os.path.join(out, "replay"), scenario, declared)
        commands.append((r["run"], command))
        enter = _number(r["time_to_bound"])
        saturated = _number(r["saturation_time"])
        lo, hi = _number(r["airspeed_command_min"]), _number(r["airspeed_command_max"])
        worst_rows.append({"run": r["run"], "max_distance": _distance(_number(r["max_distance"])),
                           "rms": _distance(_number(r["rms_distance"])),
                           "enter": "never" if math.isnan(enter) else f"{enter:.1f}",
                           "saturated": "-" if math.isnan(saturated) else f"{saturated:.1f}",
                           "airspeed": None if math.isnan(lo) else (f"{lo:.1f}", f"{hi:.1f}"),
                           "cells": [_cell_text(r.get(c, "")) for c in shown]})
    failed = [r for r in rows if r["status"] != "ok"]
    with open(png, "rb") as f:
        image = base64.b64encode(f.read()).decode()
    context = {
        "spec": os.path.basename(meta["spec"]), "runs": len(rows), "method": meta["method"], "seed": meta["seed"],
        "duration": f"{scenario['duration']:g}", "step": f"{scenario['step']:g}", "failed": len(rows) - len(ok),
        "pass_rate": f"{100.0 * passed / len(rows):.1f}", "settle": f"{scenario['settle']:g}",
        "bound": f"{scenario['bound']:g}", "results": os.path.abspath(results), "fingerprint": meta["fingerprint"],
        "fixed": [(c, _cell_text(v)) for c, v in fixed.items()], "changed": _changed_fmus(rows, meta),
        "quantiles": [_distance(q) for q in np.percentile(d, [50, 90, 99, 100])] if len(d) else None,
        "wind": wind,
        "factors": [(name, [(level, n, p, f"{100.0 * p / n:.0f}", _distance(med), _distance(mx))
                            for level, n, p, med, mx in table]) for name, table in by_factor(rows, meta).items()],
        "png": image, "shown": shown, "worst": worst_rows, "commands": commands,
        "failures": {"count": len(failed), "rows": [{"run": r["run"], "cells": [_cell_text(r.get(c, "")) for c in shown],
                                                     "message": r["message"]} for r in failed[:30]]} if failed else None,
    }
    page = os.path.join(out, "report.html")
    with open(page, "w", encoding="utf-8") as f:
        f.write(_template().render(context))
    return page


def _template():
    """``templates/report.html.j2`` (Jinja2, every value escaped)."""
    import jinja2

    environment = jinja2.Environment(loader=jinja2.PackageLoader("uav_track.campaign", "templates"),
                                     autoescape=True, trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True,
                                     undefined=jinja2.StrictUndefined)
    return environment.get_template("report.html.j2")
