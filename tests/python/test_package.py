"""The Python package (python/uav_track): its modules import only downwards, in the layers
ARCHITECTURE.md draws, and nothing in the repository edits the import path to find code."""

from __future__ import annotations

import ast
import re
import subprocess
from pathlib import Path

import uav_track

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = Path(uav_track.__file__).resolve().parent

#: Each module of the package and the layer it is on: a module imports from lower layers only.
LAYERS = {
    "uav_track": 0, "uav_track.paths": 0,
    "uav_track.arguments": 1, "uav_track.parameter_sets": 1,
    # the master, a package on floor 2 with floors of its own (its __init__ re-exports, on top)
    "uav_track.master.log": 2.1, "uav_track.master.kinds": 2.1, "uav_track.master.pythonfmu": 2.1,
    "uav_track.master.reference": 2.1, "uav_track.master.fmi2": 2.2, "uav_track.master.fmi3": 2.2,
    "uav_track.master.slave": 2.3, "uav_track.master.connect": 2.4, "uav_track.master": 2.5,
    "uav_track.trajectory_curves": 3, "uav_track.native_master": 3,
    "uav_track.fly": 4,
    "uav_track.identify": 4, "uav_track.identify.experiments": 4, "uav_track.identify.fits": 5,
    "uav_track.identify.write": 5, "uav_track.identify.altitude_loop": 5.5, "uav_track.identify.coupling": 5.6,
    "uav_track.identify.report": 5.6, "uav_track.identify.autopilot": 6, "uav_track.identify.check": 7,
    "uav_track.campaign.values": 3.8, "uav_track.campaign.factors": 3.9,
    "uav_track.campaign": 4, "uav_track.campaign.spec": 4, "uav_track.campaign.run": 4,
    "uav_track.campaign.ship": 5, "uav_track.campaign.report": 5, "uav_track.campaign.runner": 6,
    "uav_track.cli": 8, "uav_track.__main__": 9,
}


def _module(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _imports(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found |= {f"{node.module}.{a.name}" for a in node.names}
    return {name for name in found if name in LAYERS}


def test_every_module_of_the_package_has_a_layer():
    modules = {_module(p) for p in PACKAGE.rglob("*.py")}
    assert modules == set(LAYERS), (sorted(modules - set(LAYERS)), sorted(set(LAYERS) - modules))


def test_the_package_imports_only_downwards():
    upward = []
    for path in PACKAGE.rglob("*.py"):
        here = _module(path)
        for name in _imports(path):
            if name != here and LAYERS[name] >= LAYERS[here] and not here.startswith(name + "."):
                upward.append(f"{here} (layer {LAYERS[here]}) imports {name} (layer {LAYERS[name]})")
    assert not upward, upward


def test_the_command_modules_are_the_console_scripts():
    from uav_track.cli import COMMANDS

    assert {module for module, _ in COMMANDS.values()} <= set(LAYERS)
    pyproject = (PACKAGE.parent / "pyproject.toml").read_text()
    assert 'uav-track = "uav_track.cli:main"' in pyproject


def test_no_file_of_the_repository_edits_the_import_path():
    """Code is found because it is installed (the package) or beside the script or test that
    imports it (pytest's default import mode puts a test's folder on the path). The one edit of
    the import path left is not about our code: the master's guard around a PythonFMU FMU's
    instantiation imports the FMU's slave module from the FMU's own resources folder, exactly as
    PythonFMU's fmi2Instantiate does in the same process a moment later."""
    # An edit of the import path: insert/append/extend/remove, an assignment or an item store
    # (reading it, as the native master does to hand it to its server, is no edit).
    edit = re.compile("sys" + r"\.path(\.(insert|append|extend|remove)\(|\s*\+?=[^=]|\[)")
    files = subprocess.run(["git", "ls-files", "*.py"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    uses = {f: n for f in files if (n := len(edit.findall((ROOT / f).read_text(encoding="utf-8"))))}
    assert uses == {"python/uav_track/master/pythonfmu.py": 1}, uses
