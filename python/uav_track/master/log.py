"""The FMUs' log messages, for both FMI versions: one :class:`LogMessage` per message, kept in the
``log`` list of the :class:`~uav_track.master.slave.Slave` whose instance logged it.

FMI 2.0's logger is variadic (a printf format), which ctypes cannot receive; fmpy's native proxy
formats the message and forwards it to ONE Python function for the whole process, the last one
registered, with the componentEnvironment pointer the FMU hands back unchanged. FMI 3.0's
``logMessage`` callback takes the finished text and is given per instance. Both versions end in
:func:`deliver`, which routes a message by the slave's id to that slave's log (``fmi2.py`` passes
the id as the componentEnvironment, ``fmi3.py`` binds it in the instance's callback). The status
numbers are those of ``fmi2Status`` and ``fmi3Status`` alike (0 OK ... 4 Fatal; 5 Pending is
FMI 2.0's only).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

#: Status names, indexed by ``fmi2Status`` / ``fmi3Status``.
STATUS_NAMES = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")


@dataclass(frozen=True)
class LogMessage:
    """One message an FMU passed to the logger callback."""

    instance: str
    status: int
    category: str
    message: str

    @property
    def status_name(self) -> str:
        return STATUS_NAMES[self.status] if 0 <= self.status < len(STATUS_NAMES) else str(self.status)

    def __str__(self) -> str:
        return f"[{self.status_name}] {self.instance} ({self.category}): {self.message}"


#: slave id -> that slave's log; a slave registers its log when created and removes it when freed.
_sinks: dict[int, list[LogMessage]] = {}
_ids = itertools.count(1)


def text(b: bytes | str | None) -> str:
    """A C string as text (``None`` as ``""``); text is returned as it is."""
    if isinstance(b, bytes):
        return b.decode("utf-8", "replace")
    return b if b is not None else ""


def deliver(environment, instance_name, status, category, message) -> None:
    """Appends one message to the log of the slave with id ``environment``."""
    record = LogMessage(text(instance_name), int(status), text(category), text(message))
    sink = _sinks.get(environment or 0)
    if sink is not None:
        sink.append(record)
    else:
        # Instances created by other masters in this process (e.g. fmpy.simulate_fmu, whose
        # default logger goes through the same native proxy): print as fmpy does.
        print(f"[{record.status_name.upper()}] {record.message}")
