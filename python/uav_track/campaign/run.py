"""One closed-loop flight of a campaign, as it runs on a Dask worker (or in any Python process).

The FMUs travel as :class:`FmuBlob` (the ``.fmu`` bytes and their SHA-256), not as paths: no
shared file system is assumed. Each worker process extracts each FMU once (keyed by its hash)
and each of its threads keeps its own plant and controller instance per FMU pair, reset with
``fmi2Reset`` between runs (``master.connect_by_name`` reuses :class:`master.Slave` objects), so a
multi-threaded worker (``dask worker``'s default) flies one run per thread in parallel. After a
failed run the thread's pair is freed and its next run instantiates again from the same
extracted folders. A plant or controller made with PythonFMU (it runs Python in this
interpreter) flies one run at a time per process. On a cluster the workers import it from the
installed package; its tasks reach them by value (``uav_track.campaign.ship``).

:func:`fly` measures a run from the plant's position and the trajectory's own formula (eq. (16),
``master.inclined_orbit``, with the controller's trajectory parameters), not from the controller's
outputs; for another ``trajectory.kind`` it falls back to the controller's ``reference.*`` outputs
and says so in the ``reference`` column. Metrics (:data:`METRICS`):

=========================  =====  ============================================================
``max_distance``           m      max ||eta - eta_d|| for t >= settle
``rms_distance``           m      RMS of the same
``final_distance``         m      ||eta - eta_d|| at the end of the flight
``time_to_bound``          s      first time after which the distance stays <= bound
                                  (empty: never)
``saturation_time``        s      time a design-model envelope limit was active (``saturated``)
``airspeed_command_min``,  m/s    range of ``command.airspeed``
``airspeed_command_max``
``altitude_command_min``,  m      range of ``command.altitude``
``altitude_command_max``
``course_rate_max``        rad/s  largest |d command.course / dt| (unwrapped)
=========================  =====  ============================================================

A run that raises, gets an FMI error status or produces a non-finite position or command is a
failure: ``status = "failed"`` and ``message`` says what happened; it never stops the campaign.
"""

from __future__ import annotations

import atexit
import hashlib
import io
import math
import os
import shutil
import tempfile
import threading
import time
import zipfile
from dataclasses import dataclass
from typing import Any

import numpy as np

from uav_track.master import CoSimulationError, Slave, connect_by_name, inclined_orbit

METRICS = (
    "max_distance",
    "rms_distance",
    "final_distance",
    "time_to_bound",
    "saturation_time",
    "airspeed_command_min",
    "airspeed_command_max",
    "altitude_command_min",
    "altitude_command_max",
    "course_rate_max",
)
AXES = ("north", "east", "down")
COMMANDS = ("command.airspeed", "command.course", "command.altitude")
ORBIT = {  # controller parameter -> inclined_orbit argument
    "trajectory.radius": "radius",
    "trajectory.groundSpeed": "ground_speed",
    "trajectory.altitude": "altitude",
    "trajectory.altitudeAmplitude": "amplitude",
}


@dataclass(frozen=True)
class FmuBlob:
    """An FMU's bytes, for shipping to workers; equal hashes mean the same FMU."""

    name: str
    sha256: str
    guid: str
    data: bytes

    @classmethod
    def of(cls, path: str) -> "FmuBlob":
        from fmpy import read_model_description

        with open(path, "rb") as f:
            data = f.read()
        return cls(os.path.basename(path), hashlib.sha256(data).hexdigest(), read_model_description(path).guid, data)

    def __repr__(self) -> str:  # not the megabytes
        return f"FmuBlob({self.name!r}, sha256={self.sha256[:12]})"

    def wire(self) -> tuple[str, str, str, bytes]:
        """The blob as plain data, for a task graph the Dask scheduler unpickles without this
        module (``uav_track.campaign.ship``)."""
        return (self.name, self.sha256, self.guid, self.data)

    @classmethod
    def received(cls, value: "FmuBlob | tuple") -> "FmuBlob":
        return value if isinstance(value, FmuBlob) else cls(*value)


# ---- per-process and per-thread caches ----------------------------------------------------------

# A worker process extracts each FMU once (keyed by its hash, shared by its threads) and keeps
# one instance pair per thread: FMI instances are not to be called from two threads at once,
# and a Dask worker runs one task per thread (``dask worker`` defaults to one thread per core).
_lock = threading.RLock()
_folders: dict[str, str] = {}
_local = threading.local()  # .pairs: {(plant sha, controller sha): (Slave, Slave)} of this thread
_every_pair: list[tuple[Slave, Slave]] = []  # of all threads, for forget()
#: FMUs that run Python in this interpreter (PythonFMU) fly one at a time per process: they hold
#: the GIL anyway, and the master's repair of PythonFMU's instantiate counts references of the slave
#: module, which another thread running that module would disturb.
_python_fmu = threading.RLock()
#: How often this process extracted an FMU and instantiated a pair (for the tests and benches).
counters = {"extractions": 0, "instantiations": 0, "runs": 0, "cpu": 0.0}


def _scratch() -> str | None:
    """The Dask worker's own scratch folder (removed by Dask with the worker, also after a
    crash, at the next start), or None outside a worker."""
    try:
        from distributed import get_worker

        return get_worker().local_directory
    except (ImportError, ValueError):
        return None


def _folder(blob: FmuBlob) -> str:
    with _lock:
        folder = _folders.get(blob.sha256)
        if folder is None or not os.path.isdir(folder):
            if hashlib.sha256(blob.data).hexdigest() != blob.sha256:
                raise ValueError(f"{blob.name}: the bytes received do not match their SHA-256")
            scratch = _scratch()
            folder = tempfile.mkdtemp(prefix=f"uav-campaign-{blob.sha256[:12]}-", dir=scratch)
            if scratch is None:
                atexit.register(shutil.rmtree, folder, True)
            with zipfile.ZipFile(io.BytesIO(blob.data)) as z:
                z.extractall(folder)
            _folders[blob.sha256] = folder
            counters["extractions"] += 1
        return folder


def _pairs() -> dict:
    pairs = getattr(_local, "pairs", None)
    if pairs is None:
        pairs = _local.pairs = {}
    return pairs


def _pair(plant: FmuBlob, controller: FmuBlob) -> tuple[Slave, Slave]:
    key = (plant.sha256, controller.sha256)
    pair = _pairs().get(key)
    if pair is None:
        with _lock:  # one at a time: fmpy's model description reader (lxml's schema) is not thread-safe
            pair = (Slave(_folder(plant), "plant"), Slave(_folder(controller), "controller"))
            _every_pair.append(pair)
            counters["instantiations"] += 1
        _pairs()[key] = pair
    return pair


def _close(pair) -> None:
    with _lock:
        if pair in _every_pair:
            _every_pair.remove(pair)
    for slave in pair or ():
        try:
            slave.close()
        except Exception:
            pass  # an instance in the fatal state: the folder stays, the next pair starts anew


def _drop(plant: FmuBlob, controller: FmuBlob) -> None:
    _close(_pairs().pop((plant.sha256, controller.sha256), None))


def forget() -> None:
    """Frees every kept instance (of every thread: call it when no flight is running) and
    removes the extracted folders of this process."""
    with _lock:
        pairs = list(_every_pair)
    for pair in pairs:
        _close(pair)
    _pairs().clear()
    with _lock:
        for folder in _folders.values():
            shutil.rmtree(folder, ignore_errors=True)
        _folders.clear()


def _runs_python(slave: Slave) -> bool:
    return (slave.model_description.generationTool or "").startswith("PythonFMU")


# ---- one run ----------------------------------------------------------------------------------


def _effective(slave: Slave, given: dict[str, Any], name: str) -> Any:
    if name in given:
        return given[name]
    return slave.start(name) if name in slave.variables else None


def fly(plant: FmuBlob | tuple, controller: FmuBlob | tuple, run: dict[str, Any]) -> dict[str, Any]:
    """Flies one run; returns ``{"run", "status", "message", "reference", <METRICS>}`` (and
    ``"_process"``: this process's counters, which the campaign does not write). The FMUs are
    :class:`FmuBlob` or their :meth:`FmuBlob.wire` tuples. Safe to call from several threads
    at once (each flies its own instance pair). A run with ``"master": "native"`` flies through
    the native master instead (``native_master.fly``: the same row, bit for bit)."""
    if run.get("master") == "native":
        return _fly_native(plant, controller, run)
    plant, controller = FmuBlob.received(plant), FmuBlob.received(controller)
    try:
        p, c = _pair(plant, controller)
    except Exception as e:  # e.g. not an FMI 2.0 or 3.0 Co-Simulation FMU: this run's failure
        return _finish({"run": run["run"], "status": "failed", "reference": "", "message": f"{type(e).__name__}: {e}"},
                       time.process_time())
    if _runs_python(p) or _runs_python(c):
        with _python_fmu:
            return _fly(plant, controller, p, c, run)
    return _fly(plant, controller, p, c, run)


def _fly_native(plant: FmuBlob | tuple, controller: FmuBlob | tuple, run: dict[str, Any]) -> dict[str, Any]:
    """The run through this thread's ``uav-track-master --serve`` (``native_master``)."""
    from uav_track import native_master

    cpu = time.process_time()
    row: dict[str, Any] = {"run": run["run"], "status": "failed", "message": "", "reference": ""}
    try:
        folders = _folder(FmuBlob.received(plant)), _folder(FmuBlob.received(controller))
        answer = native_master.flight(*folders, run)
    except native_master.NativeMasterError as e:  # e.g. the FMU crashed the server
        return _finish({**row, "message": str(e)}, cpu)
    except Exception as e:  # e.g. the bytes received do not match their SHA-256
        return _finish({**row, "message": f"{type(e).__name__}: {e}"}, cpu)
    with _lock:
        counters["runs"] += bool(answer.get("flew"))
        counters["cpu"] += float(answer.get("cpu", 0.0))
    return _finish(answer["row"], cpu)


def _fly(plant: FmuBlob, controller: FmuBlob, p: Slave, c: Slave, run: dict[str, Any]) -> dict[str, Any]:
    cpu = time.process_time()
    scenario = run["scenario"]
    name_map = run.get("name_map") or {}
    row: dict[str, Any] = {"run": run["run"], "status": "failed", "message": "", "reference": ""}
    try:
        positions = [name_map.get(f"position.{a}", f"position.{a}") for a in AXES]
        kind = _effective(c, run["controller"], "trajectory.kind")
        formula = kind in (None, "inclinedOrbit")
        wanted = [n for n in COMMANDS if n in c.variables]
        if "saturated" in c.variables:
            wanted.append("saturated")
        if not formula:
            wanted += [f"reference.{a}" for a in AXES]
        try:
            result = connect_by_name(
                p, c, step=scenario["step"], duration=scenario["duration"],
                plant_start=run["plant"], controller_start=run["controller"], name_map=name_map,
                plant_signals=positions, controller_signals=wanted,
            )
        except BaseException:
            _drop(plant, controller)
            raise
        with _lock:
            counters["runs"] += 1
        t = result.time
        eta = np.column_stack([result.plant[n] for n in positions])
        if formula:
            orbit = {arg: _effective(c, run["controller"], name) for name, arg in ORBIT.items()}
            eta_d = inclined_orbit(t, **{k: v for k, v in orbit.items() if v is not None})
            eta_d[:, 0] += _effective(c, run["controller"], "trajectory.centerNorth") or 0.0
            eta_d[:, 1] += _effective(c, run["controller"], "trajectory.centerEast") or 0.0
            row["reference"] = "eq16"
        else:
            eta_d = np.column_stack([result.controller[f"reference.{a}"] for a in AXES])
            row["reference"] = "controller"
        bad = ~np.isfinite(eta).all(axis=1)
        for name in wanted:
            if name != "saturated":
                bad |= ~np.isfinite(result.controller[name].astype(float))
        if bad.any():
            k = int(np.argmax(bad))
            _drop(plant, controller)
            row["message"] = f"non-finite position or command at t = {t[k]:g} s"
            return _finish(row, cpu)
        row.update(measure(t, eta, eta_d, result.controller, scenario))
        row["status"] = "ok"
    except CoSimulationError as e:
        row["message"] = str(e)
    except Exception as e:  # anything else a run raises is its failure, not the campaign's
        row["message"] = f"{type(e).__name__}: {e}"
    return _finish(row, cpu)


def _finish(row: dict[str, Any], cpu: float) -> dict[str, Any]:
    with _lock:
        counters["cpu"] += time.process_time() - cpu
        process = {"pid": os.getpid(), **counters, "folders": sorted(_folders.values()), "pairs": len(_every_pair)}
    row["message"] = " ".join(row["message"].split())  # one line in the table
    row["_process"] = process
    return row


def measure(t, eta, eta_d, controller: dict, scenario: dict) -> dict[str, float | None]:
    """The metrics of one flight (see the module docstring)."""
    distance = np.linalg.norm(eta - eta_d, axis=1)
    after = t >= scenario["settle"] - 1e-9
    outside = np.nonzero(distance > scenario["bound"])[0]
    if len(outside) == 0:
        enter = float(t[0])
    elif outside[-1] + 1 < len(t):
        enter = float(t[outside[-1] + 1])
    else:
        enter = None
    out: dict[str, float | None] = {
        "max_distance": float(distance[after].max()),
        "rms_distance": float(math.sqrt(np.mean(distance[after] ** 2))),
        "final_distance": float(distance[-1]),
        "time_to_bound": enter,
        "saturation_time": None,
    }
    if "saturated" in controller:  # each row after the first closes one step
        out["saturation_time"] = float(np.count_nonzero(controller["saturated"][1:]) * scenario["step"])
    for name, key in (("command.airspeed", "airspeed_command"), ("command.altitude", "altitude_command")):
        values = controller.get(name)
        out[f"{key}_min"] = float(values.min()) if values is not None else None
        out[f"{key}_max"] = float(values.max()) if values is not None else None
    course = controller.get("command.course")
    out["course_rate_max"] = (
        float(np.abs(np.diff(np.unwrap(course))).max() / scenario["step"]) if course is not None and len(course) > 1 else None
    )
    return out
