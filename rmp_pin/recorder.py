"""The simulation loop's recorder: one row per control instant, filled by named blocks.

The numeric columns' order is :data:`rmp_pin.schema.TIMESERIES_BLOCKS` and nowhere else:
:meth:`TimeseriesRecorder.record` takes each block by its name. Rows go into a
preallocated array; of the commands' ``info`` dictionaries only a tuple of values per row
is kept, grouped in runs of rows that report the same keys (not one dictionary per row).
:meth:`TimeseriesRecorder.take` returns the rows recorded so far as a DataFrame and starts
afresh, so that a long trial can be written span by span.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from rmp_pin.schema import INFO_PREFIX, STRATEGY_COLUMN, TIMESERIES_BLOCKS, TIMESERIES_COLUMNS

InfoValue = float | str


BLOCK_NAMES = tuple(name for name, _ in TIMESERIES_BLOCKS)
"""The keyword arguments of :meth:`TimeseriesRecorder.record`, in the row's order."""

_blocks_in_row_order = operator.itemgetter(*BLOCK_NAMES)


def info_column(values: list[InfoValue | None]) -> pd.Series:
    """One ``info_<key>`` column: string if any value is text, else float64.

    Missing values (``None``) are ``""`` in a string column and NaN in a float one.
    """
    if any(isinstance(value, str) for value in values):
        return pd.Series(["" if value is None else str(value) for value in values], dtype="string")
    return pd.Series(
        [np.nan if value is None else float(value) for value in values], dtype="float64"
    )


class TimeseriesRecorder:
    """Rows of the time series (:mod:`rmp_pin.schema`), at most ``capacity`` before a take.

    Args:
        capacity: Rows held between two :meth:`take` calls.
    """

    def __init__(self, capacity: int) -> None:
        self.capacity = capacity
        self._start()

    def _start(self) -> None:
        self._values = np.empty((self.capacity, len(TIMESERIES_COLUMNS)))
        self._strategies: list[str] = []
        # Runs of rows whose info has the same keys: (keys, first row, one values tuple per row).
        self._runs: list[tuple[tuple[str, ...], int, list[tuple[InfoValue, ...]]]] = []
        self._keys: tuple[str, ...] | None = None
        self._run_values: list[tuple[InfoValue, ...]] = []
        self._n = 0

    def __len__(self) -> int:
        return self._n

    def record(
        self, strategy: str, info: Mapping[str, InfoValue], **blocks: ArrayLike | Sequence[float]
    ) -> None:
        """Append one row: each block of :data:`BLOCK_NAMES` by name, strategy and info.

        A block is a sequence of as many values as its columns (``time_s=(t,)``).
        """
        n = self._n
        np.concatenate(_blocks_in_row_order(blocks), out=self._values[n])
        self._strategies.append(strategy)
        keys = tuple(info)
        if keys != self._keys:
            self._keys, self._run_values = keys, []
            self._runs.append((keys, n, self._run_values))
        self._run_values.append(tuple(info.values()))
        self._n = n + 1

    def _info_values(self, key: str) -> list[InfoValue | None]:
        """The values of ``key`` in every row (``None`` where a row did not report it)."""
        values: list[InfoValue | None] = []
        for keys, _, rows in self._runs:
            if key in keys:
                i = keys.index(key)
                values.extend(row[i] for row in rows)
            else:
                values.extend([None] * len(rows))
        return values

    def take(self) -> pd.DataFrame:
        """The rows recorded since the last take, as the time-series DataFrame; then empty.

        Columns: :data:`~rmp_pin.schema.TIMESERIES_COLUMNS`, ``strategy``, then one
        ``info_<key>`` per key reported in these rows, sorted (:func:`info_column`).
        """
        n = self._n
        frame = pd.DataFrame(self._values[:n], columns=list(TIMESERIES_COLUMNS))
        frame[STRATEGY_COLUMN] = pd.Series(self._strategies, dtype="string")
        for key in sorted({key for keys, _, _ in self._runs for key in keys}):
            frame[INFO_PREFIX + key] = info_column(self._info_values(key))
        self._start()
        return frame


__all__ = ["BLOCK_NAMES", "TimeseriesRecorder", "info_column"]
