"""How rmp-pin reads a number written as text: plain decimal notation only.

Python's ``float()`` accepts far more than a number column or a command-line flag should:
``"1_0"`` (digit grouping: read as 10, so a typo passes silently), ``"nan"``, ``"inf"``,
``"infinity"`` and ``"  +Infinity "``. Every number rmp-pin reads from text — cells of a
user's table (ship motion records, TRIALS.csv, predicted MIIs) and number flags of the
command line — goes through :func:`parse_decimal` instead:

    optional sign, digits, optional fraction, optional exponent
    (``12``, ``-0.5``, ``.5``, ``5.``, ``3e-4``, ``+1.25E+03``), spaces or tabs around it allowed.

Anything else is not a number, with one message (:data:`DECIMAL_SYNTAX`) for every
reader. NaN and inf are refused here, as text; a number too large for a float
(``1e400``) parses to ``inf`` and is refused by the range of its quantity
(:mod:`rmp_pin.limits`).
"""

from __future__ import annotations

import numbers
import re

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.compute as pc
from numpy.typing import NDArray

DECIMAL_REGEX = r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
"""A plain decimal number: optional sign, digits, optional fraction, optional exponent."""

DECIMAL_SYNTAX = (
    "a plain decimal number: optional sign, digits, optional fraction and exponent, "
    "e.g. -1.25 or 3e-4; no '_', NaN or inf"
)
"""What every reader says a number must look like."""

_DECIMAL = re.compile(rf"[ \t]*{DECIMAL_REGEX}[ \t]*")
_DECIMAL_ANCHORED = rf"^[ \t]*{DECIMAL_REGEX}[ \t]*$"  # for pyarrow (RE2), same language


def parse_decimal(text: str) -> float | None:
    """The number ``text`` writes in plain decimal notation, or ``None`` if it is not one.

    Args:
        text: The text as the user wrote it; spaces or tabs around the number are allowed.

    Returns:
        The float (``inf`` if the number is too large for a float), or ``None``.
    """
    if _DECIMAL.fullmatch(text) is None:
        return None
    return float(text)


def _is_number(cell: object) -> bool:
    return isinstance(cell, numbers.Real) and not isinstance(cell, (bool, np.bool_))


def parse_decimal_cells(
    cells: pd.Series | pa.ChunkedArray | pa.Array | NDArray[np.float64],
) -> tuple[NDArray[np.float64], int | None]:
    """A column of a table as floats, and the position of its first cell that is no number.

    Text cells must be plain decimals (:func:`parse_decimal`); cells that already are
    numbers (a numeric pandas column, or numbers in an ``object`` column) are taken as
    they are, NaN and inf included (the caller checks finiteness and range). A text
    column held by pyarrow is checked and converted without Python objects.

    Args:
        cells: The column: a pandas Series, a pyarrow array of strings (no nulls), or
            a NumPy array of numbers (taken as it is).

    Returns:
        ``(values, first_bad)``: the floats (NaN where a cell is not a number) and the
        zero-based position of the first cell that is not a number, or ``None``.
    """
    if isinstance(cells, np.ndarray):
        return np.asarray(cells, dtype=float), None
    if isinstance(cells, pd.Series):
        if pd.api.types.is_bool_dtype(cells.dtype):
            return np.full(len(cells), np.nan), 0 if len(cells) else None
        if pd.api.types.is_numeric_dtype(cells.dtype):
            return cells.to_numpy(dtype=float, na_value=np.nan), None
        if not (pd.api.types.is_string_dtype(cells.dtype) and cells.dtype != object):
            return _parse_objects(cells.tolist())
        cells = pa.array(cells, type=pa.string())
    is_decimal = pc.fill_null(pc.match_substring_regex(cells, _DECIMAL_ANCHORED), False)
    bad = np.flatnonzero(~np.asarray(is_decimal, dtype=bool))
    if bad.size:
        return np.full(len(cells), np.nan), int(bad[0])
    parsed = pc.cast(pc.utf8_trim_whitespace(cells), pa.float64())
    return np.asarray(parsed, dtype=float), None


def _parse_objects(cells: list[object]) -> tuple[NDArray[np.float64], int | None]:
    values = np.empty(len(cells))
    for row, cell in enumerate(cells):
        value = parse_decimal(cell) if isinstance(cell, str) else None
        if value is None and _is_number(cell):
            value = float(cell)  # type: ignore[arg-type]
        if value is None:
            return np.full(len(cells), np.nan), row
        values[row] = value
    return values, None


__all__ = ["DECIMAL_REGEX", "DECIMAL_SYNTAX", "parse_decimal", "parse_decimal_cells"]
