"""How a campaign's code reaches Dask workers that have none of the project's files.

The project is not an installed package (yet), so a scheduler and workers started the ordinary
way (``dask scheduler``, ``dask worker ADDRESS`` in the project's Python environment) cannot
import ``campaign_run`` or ``cosim``. Two things need them:

* the **scheduler** unpickles every task graph it receives (distributed 2026.8): a task whose
  function is ``campaign_run.fly`` (pickled by reference) fails there with "Error during
  deserialization of the task graph ... No module named 'campaign_run'";
* the **workers** run the flights and keep, per process, the extracted FMUs and per thread an
  FMU instance pair between runs: they need real, long-lived modules.

So the graph holds nothing the scheduler would have to import: each task's callable is a small
function pickled *by value* (cloudpickle, through :class:`ByValue`), its arguments plain data,
and the code itself is data: :func:`bundle` reads ``cosim.py`` and ``campaign_run.py``, and
that bundle travels as one Dask future (like the FMU files), keyed by its SHA-256. On a worker,
the first task of a campaign writes the bundle into the worker's scratch folder and imports it
as the modules ``cosim`` and ``campaign_run`` (once per process and code version, under a
lock); later tasks with the same hash use them as they are, so the per-process FMU caches of
``campaign_run`` live as long as the worker.

Why not the alternatives: ``cloudpickle.register_pickle_by_value(campaign_run)`` is not honoured
for task functions (distributed pickles the graph with plain pickle, which ignores that
registry -- tried: the same scheduler error), and a by-value module gets fresh globals in every
task, losing the FMU caches. ``Client.upload_file`` would fix the scheduler by importing and
reloading our modules *in the scheduler's process* (which then needs fmpy and numpy, and which
may be the caller's own process, as in the tests), and its plugins stay registered on a shared
cluster, replayed on every worker that joins. Shipping the code as data needs neither, reaches
workers that join or restart mid-campaign with their first task, and a later Python package
(``pip install`` on every node) only has to replace :func:`bundle`'s files by its import.
"""

from __future__ import annotations

import hashlib
import os
from typing import Any, Callable

import cloudpickle

HERE = os.path.dirname(os.path.abspath(__file__))
#: The worker code, in import order (campaign_run imports cosim, and native_master for a run
#: through the native master).
MODULES = ("cosim", "native_master", "campaign_run")


def bundle(folder: str = HERE) -> dict[str, Any]:
    """The worker code as data: ``{"sha256", "modules": [(name, source bytes), ...]}``."""
    modules = []
    digest = hashlib.sha256()
    for name in MODULES:
        with open(os.path.join(folder, f"{name}.py"), "rb") as f:
            source = f.read()
        modules.append((name, source))
        digest.update(name.encode() + b"\0" + source + b"\0")
    return {"sha256": digest.hexdigest(), "modules": modules}


class ByValue:
    """A callable that pickles as ``cloudpickle.loads(<the function by value>)``: the plain
    pickle distributed uses for the graph then needs only cloudpickle to unpickle it."""

    def __init__(self, function: Callable) -> None:
        self.function = function

    def __call__(self, *args: Any) -> Any:
        return self.function(*args)

    def __reduce__(self):
        return cloudpickle.loads, (cloudpickle.dumps(self.function),)


def hold() -> ByValue:
    """The task that makes a value (an FMU, the code bundle) a Dask future: recomputed from the
    graph if the worker holding it dies."""

    def hold(value):
        return value

    return ByValue(hold)


def remote(function: str) -> ByValue:
    """A task callable ``(code, *args)`` that, on the worker, makes sure ``code`` (a
    :func:`bundle`) is imported and returns ``campaign_run.<function>(*args)``."""

    def call(code, *args):  # defined here: cloudpickle sends it by value
        import importlib.util
        import sys
        import tempfile
        import threading
        import types

        module = sys.modules.get("campaign_run")
        if getattr(module, "__campaign_code__", None) != code["sha256"]:
            # One installer per process: a module object every thread finds the same.
            shared = sys.modules.setdefault("_uav_campaign_code", types.ModuleType("_uav_campaign_code"))
            lock = shared.__dict__.setdefault("lock", threading.Lock())
            with lock:
                module = sys.modules.get("campaign_run")
                if getattr(module, "__campaign_code__", None) != code["sha256"]:
                    try:
                        from distributed import get_worker

                        scratch = get_worker().local_directory  # removed with the worker
                    except (ImportError, ValueError):
                        scratch = tempfile.gettempdir()
                    folder = os.path.join(scratch, f"uav-campaign-code-{code['sha256'][:16]}")
                    os.makedirs(folder, exist_ok=True)
                    for name, source in code["modules"]:
                        path = os.path.join(folder, f"{name}.py")
                        with open(path + ".tmp", "wb") as f:
                            f.write(source)
                        os.replace(path + ".tmp", path)
                        spec = importlib.util.spec_from_file_location(name, path)
                        new = importlib.util.module_from_spec(spec)
                        new.__campaign_code__ = code["sha256"]
                        sys.modules[name] = new  # before running it: dataclasses look it up
                        spec.loader.exec_module(new)
                    module = sys.modules["campaign_run"]
        return getattr(module, function)(*args)

    call.__qualname__ = f"remote.<locals>.{function}"
    return ByValue(call)
