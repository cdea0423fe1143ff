"""The simulation loop's recorder: one row per control instant, filled by named blocks.

The numeric columns' order is :data:`rmp_pin.schema.TIMESERIES_BLOCKS` and nowhere else:
:meth:`TimeseriesRecorder.record` takes each block by its name. Rows go into a
preallocated array; the commands' ``info`` dictionaries are stored as one list of values
per key (``None`` where a step did not report the key), not one dictionary per row.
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
        self._info: dict[str, list[InfoValue | None]] = {}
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
        columns_by_key = self._info
        for key, value in info.items():
            column = columns_by_key.get(key)
            if column is None:
                column = columns_by_key[key] = []
            if len(column) < n:
                column.extend([None] * (n - len(column)))
            column.append(value)
        self._n = n + 1

    def take(self) -> pd.DataFrame:
        """The rows recorded since the last take, as the time-series DataFrame; then empty.

        Columns: :data:`~rmp_pin.schema.TIMESERIES_COLUMNS`, ``strategy``, then one
        ``info_<key>`` per key reported in these rows, sorted (:func:`info_column`).
        """
        n = self._n
        frame = pd.DataFrame(self._values[:n], columns=list(TIMESERIES_COLUMNS))
        frame[STRATEGY_COLUMN] = pd.Series(self._strategies, dtype="string")
        for key in sorted(self._info):
            values = self._info[key]
            values.extend([None] * (n - len(values)))
            frame[INFO_PREFIX + key] = info_column(values)
        self._start()
        return frame


__all__ = ["BLOCK_NAMES", "TimeseriesRecorder", "info_column"]
