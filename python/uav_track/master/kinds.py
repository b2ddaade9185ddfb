"""The variable types the master reads and writes, by each FMI version's names, and how it
converts their values; fmpy's functions for a type are ``get``/``set`` + its name
(``getReal``, ``setFloat64``, ...)."""

from __future__ import annotations

from typing import Any, NamedTuple


class Kind(NamedTuple):
    """One type: ``to_fmu`` converts a value for ``set<Type>``, ``from_fmu`` (None: as it is)
    what ``get<Type>`` returns, ``dtype`` is its recorded column's numpy type."""

    to_fmu: Any
    from_fmu: Any
    dtype: Any


def _string(b):
    return b.decode("utf-8", "replace") if isinstance(b, bytes) else b


_FLOAT = Kind(float, None, float)
_INTEGER = Kind(int, None, "int64")

#: The base types of FMI 2.0.
FMI2 = {
    "Real": _FLOAT,
    "Integer": _INTEGER,
    "Boolean": Kind(lambda v: 1 if v else 0, bool, bool),
    "String": Kind(str, _string, object),
}

#: The scalar types of FMI 3.0 (not Binary or Clock; arrays neither).
FMI3 = {
    "Float64": _FLOAT, "Float32": _FLOAT,
    "Int8": _INTEGER, "UInt8": _INTEGER, "Int16": _INTEGER, "UInt16": _INTEGER,
    "Int32": _INTEGER, "UInt32": _INTEGER, "Int64": _INTEGER, "UInt64": Kind(int, None, "uint64"),
    "Boolean": Kind(bool, bool, bool),
    "String": Kind(str, None, object),
}
