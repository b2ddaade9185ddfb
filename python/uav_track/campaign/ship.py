"""How a campaign's tasks reach a Dask cluster whose scheduler has none of the project's code.

* The **workers** import the package: a worker started with ``dask worker ADDRESS`` in an
  environment where ``uav_track`` is installed (``pip install -e python/`` after the pinned
  ``requirements.txt``, as ``scripts/python-env.sh`` does) flies the runs with
  :mod:`uav_track.campaign.run`, whose per-process FMU caches and per-thread instance pairs live
  as long as the worker (``docs/campaign-cluster.md``).
* The **scheduler** need not: it unpickles every task graph it receives (distributed 2026.8),
  and a task whose function is ``uav_track.campaign.run.fly`` pickled by reference fails there
  with "Error during deserialization of the task graph ... No module named 'uav_track'" unless
  the package is installed beside the scheduler too. So each task's callable is a small function
  pickled *by value* (cloudpickle, through :class:`ByValue`) and its arguments are plain data:
  the scheduler needs only distributed and cloudpickle.

The client and its workers must fly the same code: each task carries the client's
:func:`code_version` (the SHA-256 of the package's sources), and a worker whose installed
package differs (a stale checkout on another machine) refuses the run with both versions named;
the run did not fly (``campaign: N of M runs did not fly ...``), and ``--resume`` flies it once
that worker runs the client's code.

Why not the alternatives: ``cloudpickle.register_pickle_by_value`` is not honoured for task
functions (distributed pickles the graph with plain pickle, which ignores that registry), and
``Client.upload_file`` imports our modules *in the scheduler's process* and its plugins stay
registered on a shared cluster, replayed on every worker that joins.
"""

from __future__ import annotations

import functools
import hashlib
import os
from typing import Any, Callable

import cloudpickle

#: The package's folder (python/uav_track).
PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@functools.lru_cache(maxsize=None)
def code_version(package: str = PACKAGE) -> str:
    """SHA-256 of every ``.py`` file of the package (their paths below it and their bytes), as
    this process sees them: the same on a client and a worker that run the same code."""
    digest = hashlib.sha256()
    for folder, dirs, files in sorted(os.walk(package)):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(f for f in files if f.endswith(".py")):
            path = os.path.join(folder, name)
            with open(path, "rb") as f:
                source = f.read()
            digest.update(os.path.relpath(path, package).encode() + b"\0" + source + b"\0")
    return digest.hexdigest()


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
    """The task that makes a value (an FMU) a Dask future: recomputed from the graph if the
    worker holding it dies."""

    def hold(value):
        return value

    return ByValue(hold)


def remote(function: str) -> ByValue:
    """A task callable ``(version, *args)`` that, on the worker, returns
    ``uav_track.campaign.run.<function>(*args)`` of the installed package if its
    :func:`code_version` is ``version``, and raises naming both versions otherwise."""

    def call(version, *args):  # defined here: cloudpickle sends it by value
        from uav_track.campaign import run, ship

        here = ship.code_version()
        if here != version:
            raise RuntimeError(f"this worker's uav_track ({ship.PACKAGE}, code {here[:12]}) is not the client's "
                               f"(code {version[:12]}): install the client's checkout on it (pip install -e python/)")
        return getattr(run, function)(*args)

    call.__qualname__ = f"remote.<locals>.{function}"
    return ByValue(call)
