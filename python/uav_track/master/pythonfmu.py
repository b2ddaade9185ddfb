"""The guard around the instantiation of a PythonFMU FMU (FMI 2.0 only: PythonFMU 0.7 writes no
FMI 3.0 units), used by ``fmi2.py``.

A PythonFMU FMU (generationTool "PythonFMU ...") loaded by fmpy runs its slave module in THIS
interpreter. PythonFMU 0.7.0's fmi2Instantiate releases one reference it does not own: its
findClass takes the slave module's __dict__ from PyModule_GetDict (a borrowed reference) and
Py_DECREFs it. Each instantiation so takes one reference from the module's globals; once they
reach zero the dict is freed while the module still points at it, and the next full garbage
collection -- wherever it happens to run, e.g. while a later flight records its signals --
dies with SIGSEGV (tests/python/test_failing_flight.py reproduces it). The guard below counts
the module dict's references across fmi2Instantiate (after a collection on both sides) and
gives back exactly what was taken, so it is a no-op for a PythonFMU without the bug.
"""

from __future__ import annotations

import os

class _PythonFmuGuard:
    """Context manager around ``fmi2Instantiate`` of a PythonFMU FMU (no-op for other FMUs)."""

    def __init__(self, unzipdir: str, model_description) -> None:
        self.globals = None
        if not (model_description.generationTool or "").startswith("PythonFMU"):
            return
        resources = os.path.join(unzipdir, "resources")
        try:
            with open(os.path.join(resources, "slavemodule.txt"), encoding="utf-8") as f:
                module_name = f.readline().strip()
            import importlib
            import sys

            if resources not in sys.path:
                sys.path.insert(0, resources)  # what PythonFMU's instantiate does first
            self.globals = vars(importlib.import_module(module_name))
        except Exception:  # noqa: BLE001 - PythonFMU itself will report why it cannot load
            self.globals = None

    def __enter__(self) -> "_PythonFmuGuard":
        import gc
        import sys

        # Collections on both sides: instantiation re-executes the slave module's code, whose
        # transient classes hold the globals until collected.
        if self.globals is not None:
            gc.collect()
            self.before = sys.getrefcount(self.globals)
        return self

    def __exit__(self, *exc) -> None:
        if self.globals is None:
            return
        import ctypes
        import gc
        import sys

        gc.collect()
        for _ in range(self.before - sys.getrefcount(self.globals)):
            ctypes.pythonapi.Py_IncRef(ctypes.py_object(self.globals))
