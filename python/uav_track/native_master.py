"""Campaign flights through the native master (``uav-track-master --serve``, crate ``master/``).

:func:`fly` gives the row of :func:`campaign_run.fly` for the same run -- bit for bit the same
metrics on our FMUs -- with the stepping loop and the metrics in Rust: no Python
call per FMI call. Each thread that flies keeps one long-lived ``uav-track-master --serve``
process (its FMU instance pairs live there, reset between runs) and talks to it in JSON lines:
one request ``{"plant", "controller", "run", "series"}`` a flight, one answer ``{"row", "cpu",
"flew"}``. A subprocess rather than an extension module: an FMU that crashes (a third-party
FMU's segfault, an abort) kills that process, not the Dask worker; the flight is then a
``failed`` row naming the signal and the next flight starts a new process. It also needs no
Python build tool: the binary is built by ``cargo build --release`` with the rest.

Opt in with ``"master": "native"`` in a run (``campaign.py run --master native``, or
``run_campaign(..., master="native")``); the fmpy master stays the default and the reference.
The binary: ``$UAV_TRACK_MASTER_BIN`` of the worker, else the run's ``master_binary`` (the path
on the machine that started the campaign) where that file exists, else
``target/release/uav-track-master`` of this checkout (``$CARGO_TARGET_DIR`` honoured), else
``uav-track-master`` on ``PATH``.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import tempfile
import threading
from typing import Any

from uav_track.paths import ROOT

BINARY_NAME = "uav-track-master"


class NativeMasterError(RuntimeError):
    """The native master cannot be started, or it died during a flight."""


def binary() -> str:
    """The ``uav-track-master`` executable to run (see the module docstring)."""
    given = os.environ.get("UAV_TRACK_MASTER_BIN")
    if given:
        return given
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    candidate = os.path.join(target, "release", BINARY_NAME)
    if os.path.isfile(candidate):
        return candidate
    found = shutil.which(BINARY_NAME)
    if found:
        return found
    raise NativeMasterError(f"{BINARY_NAME} not found: build it (cargo build --release -p uav-track-master) "
                            "or set UAV_TRACK_MASTER_BIN")


def _environment() -> dict[str, str]:
    """The server's environment: this interpreter's libpython and module path, for PythonFMU
    FMUs (which run Python but expect the process to provide it)."""
    import sys
    import sysconfig

    env = dict(os.environ)
    library = os.path.join(sysconfig.get_config_var("LIBDIR") or "", sysconfig.get_config_var("LDLIBRARY") or "")
    if os.path.isfile(library) and "UAV_TRACK_MASTER_LIBPYTHON" not in env:
        env["UAV_TRACK_MASTER_LIBPYTHON"] = library
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    return env


def _died(code: int | None) -> str:
    if code is None:
        return "stopped answering"
    if code < 0:
        try:
            return f"was killed by signal {-code} ({signal.Signals(-code).name})"
        except ValueError:
            return f"was killed by signal {-code}"
    return f"exited with status {code}"


class Master:
    """One ``uav-track-master --serve`` process; :meth:`request` flies one flight."""

    def __init__(self, path: str | None = None) -> None:
        self.path = path or binary()
        # The FMUs' own output (the server points its stdout there) and the server's errors.
        self._stderr = tempfile.TemporaryFile()
        try:
            self.process = subprocess.Popen([self.path, "--serve"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                            stderr=self._stderr, bufsize=0, env=_environment())
        except OSError as e:
            self._stderr.close()
            raise NativeMasterError(f"cannot start {self.path}: {e.strerror or e}") from None
        self._lock = threading.Lock()

    def alive(self) -> bool:
        return self.process.poll() is None

    def _stderr_tail(self) -> str:
        try:
            self._stderr.seek(0, os.SEEK_END)
            size = self._stderr.tell()
            self._stderr.seek(max(0, size - 400))
            return " ".join(self._stderr.read().decode("utf-8", "replace").split())
        except (OSError, ValueError):
            return ""

    def request(self, plant: str, controller: str, run: dict[str, Any], series: bool = False) -> dict[str, Any]:
        """Flies ``run`` on the FMUs at ``plant`` and ``controller`` (extracted folders or .fmu
        files); the server's answer. Raises :class:`NativeMasterError` if the server dies."""
        line = json.dumps({"plant": plant, "controller": controller, "run": run, "series": series},
                          allow_nan=False).encode() + b"\n"
        with self._lock:
            try:
                self.process.stdin.write(line)
                self.process.stdin.flush()
                answer = self.process.stdout.readline()
            except (BrokenPipeError, OSError):
                answer = b""
            if not answer:
                try:
                    code = self.process.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    code = None
                tail = self._stderr_tail()
                raise NativeMasterError(f"{BINARY_NAME} {_died(code)} during the flight" + (f": {tail}" if tail else ""))
        out = json.loads(answer)
        if "error" in out:
            raise NativeMasterError(out["error"])
        return out

    def close(self) -> None:
        if self.process.poll() is None:
            try:
                self.process.stdin.close()
                self.process.wait(timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                self.process.kill()
                self.process.wait()
        for stream in (self.process.stdout, self._stderr):
            try:
                stream.close()
            except OSError:
                pass

    def __enter__(self) -> "Master":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


_local = threading.local()  # .masters: {binary path: Master} of this thread
_all: list[Master] = []
_all_lock = threading.Lock()


def _master(path: str) -> Master:
    masters = getattr(_local, "masters", None)
    if masters is None:
        masters = _local.masters = {}
    m = masters.get(path)
    if m is None or not m.alive():
        if m is not None:
            m.close()
        m = masters[path] = Master(path)
        with _all_lock:
            _all.append(m)
    return m


def forget() -> None:
    """Stops every server process of this Python process (call when no flight is running)."""
    with _all_lock:
        masters, _all[:] = list(_all), []
    for m in masters:
        m.close()
    masters_here = getattr(_local, "masters", None)
    if masters_here:
        masters_here.clear()


def flight(plant: str, controller: str, run: dict[str, Any], series: bool = False) -> dict[str, Any]:
    """Flies ``run`` on this thread's server: ``{"row", "cpu", "flew"}`` (and ``"series"`` when
    asked). ``plant`` and ``controller`` are extracted FMU folders or ``.fmu`` files; ``run`` is
    what ``campaign_run.fly`` takes (its ``master_binary`` chooses the executable). Raises
    :class:`NativeMasterError` if the server cannot start or dies (it is restarted next time)."""
    given = run.get("master_binary")  # the runner's path: used where it exists (this machine)
    path = os.environ.get("UAV_TRACK_MASTER_BIN") or (given if given and os.path.isfile(given) else binary())
    request = {k: v for k, v in run.items() if k not in ("master", "master_binary")}
    return _master(path).request(os.path.abspath(plant), os.path.abspath(controller), request, series)


def fly(plant: str, controller: str, run: dict[str, Any]) -> dict[str, Any]:
    """One run, the row of :func:`campaign_run.fly` (``run``, ``status``, ``message``,
    ``reference`` and the metrics; without its ``_process`` counters): a failed row, not an
    exception, when the server dies. ``campaign_run.fly`` of a run with ``"master": "native"``
    comes here with the FMU blobs extracted."""
    try:
        return flight(plant, controller, run)["row"]
    except NativeMasterError as e:
        return {"run": run["run"], "status": "failed", "message": " ".join(str(e).split()), "reference": ""}


def fly_paths(plant: str, controller: str, run: dict[str, Any], series: bool = False,
              master: Master | None = None) -> tuple[dict[str, Any], dict[str, Any] | None]:
    """One run on FMUs given as paths (folders or .fmu files): ``(row, series)``, the series
    ``{"time", "plant": {name: list}, "controller": {...}}`` when asked (a non-finite value is
    ``None``). A fresh server unless ``master`` is given."""
    own = master is None
    m = master or Master()
    try:
        answer = m.request(os.path.abspath(plant), os.path.abspath(controller), run, series)
    finally:
        if own:
            m.close()
    return answer["row"], answer.get("series")
