"""Exceptions of rmp-pin: one hierarchy under :class:`RmpPinError`.

Each exception carries the data needed to debug it (field, value, allowed range;
file, row, column). The command line turns any :class:`RmpPinError` into a
one-paragraph message and exit status 2.
"""

from __future__ import annotations

from typing import Any


class RmpPinError(Exception):
    """Base class of every error rmp-pin raises on purpose."""


class ParameterError(RmpPinError, ValueError):
    """A parameter is outside its allowed range.

    Attributes:
        field: Name of the offending field.
        value: The value it was given.
        allowed: Human-readable statement of the allowed range.
    """

    def __init__(self, field: str, value: Any, allowed: str, owner: str = "") -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        self.owner = owner
        where = f"{owner}.{field}" if owner else field
        super().__init__(f"{where} = {value!r} is not allowed: expected {allowed}")


class InputDataError(RmpPinError, ValueError):
    """A table (file or DataFrame) given by the user is malformed.

    Attributes:
        source: File path, or a description such as ``"<DataFrame>"``.
        row: Zero-based data row at fault (not counting the header), if known.
        column: Column at fault, if known.
        reason: What is wrong and, where possible, how to fix it.
    """

    def __init__(
        self,
        source: str,
        reason: str,
        row: int | None = None,
        column: str | None = None,
    ) -> None:
        self.source = source
        self.row = row
        self.column = column
        self.reason = reason
        where = [str(source)]
        if row is not None:
            where.append(f"row {row}")
        if column is not None:
            where.append(f"column {column!r}")
        super().__init__(f"{', '.join(where)}: {reason}")


class ModelError(RmpPinError):
    """The Pinocchio model does not have the structure rmp-pin expects."""


class SimulationError(RmpPinError):
    """A simulation could not be carried out (for instance a singular mass matrix)."""


class OutputPathError(RmpPinError, OSError):
    """An output path cannot be written (a parent is a file, no permission, no space...).

    Attributes:
        path: The output path the user asked for.
        reason: What the operating system said.
        flag: The command-line flag that gave ``path`` (empty if none).
    """

    def __init__(self, path: str, reason: str, flag: str = "") -> None:
        self.path = path
        self.reason = reason
        self.flag = flag
        shown = repr(path) if path == "" else path
        super().__init__(f"cannot write {shown}{f' ({flag})' if flag else ''}: {reason}")
