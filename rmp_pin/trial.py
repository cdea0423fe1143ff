"""A simulated trial: time series, events and metadata; saved and loaded as files.

The tables' columns: :mod:`rmp_pin.schema` (time series and events).

Files in a trial folder: ``timeseries.parquet`` (or ``.csv``), ``events.csv``,
``metadata.json``, written by :class:`rmp_pin.trial_writer.TrialWriter` — by :meth:`Trial.save`
at once, or chunk by chunk as :func:`rmp_pin.simulation.simulate` runs (the same bytes for
a trial of up to one chunk; a longer one has a Parquet row group per chunk, the same table
read back). A new folder appears whole (one rename); over an existing one each file is
replaced whole (:func:`rmp_pin.atomic.atomic_path`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence, Set
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from rmp_pin.controller import STRATEGIES
from rmp_pin.exceptions import InputDataError, ParameterError
from rmp_pin.schema import (
    EVENT_COLUMNS,
    EVENT_KINDS,
    INFO_PREFIX,
    MAY_BE_NAN,
    Q_COLUMNS,
    STRATEGY_COLUMN,
    TAU_COLUMNS,
    TIMESERIES_COLUMNS,
    V_COLUMNS,
)
from rmp_pin.trial_writer import FORMATS, TimeseriesStats, TrialWriter, trial_summary


def _version() -> str:
    from rmp_pin import __version__

    return __version__


@dataclass
class Trial:
    """The result of :func:`rmp_pin.simulation.simulate`.

    Attributes:
        timeseries: Per-control-instant table (schema in the module docstring).
        events: Events table (:data:`rmp_pin.schema.EVENT_COLUMNS`).
        metadata: Parameters, gains, deck source, settings, rmp-pin version.
    """

    timeseries: pd.DataFrame
    events: pd.DataFrame
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.metadata.setdefault("rmp_pin_version", _version())

    @property
    def mii_times_s(self) -> NDArray[np.float64]:
        """Times of the MII events [s]."""
        return self.events.loc[self.events["kind"] == "mii", "time_s"].to_numpy(float)

    def summary(self) -> dict[str, Any]:
        """Headline figures: duration, MII count and times, falls, strategy shares."""
        return trial_summary(TimeseriesStats.of(self.timeseries), self.events, self.metadata)

    def save(self, folder: str | os.PathLike[str], *, format: str = "parquet") -> Path:
        """Write the trial to ``folder`` (created; existing trial files replaced).

        Args:
            folder: Output folder.
            format: "parquet" or "csv" for the time series.
        """
        if format not in FORMATS:
            raise ParameterError("format", format, '"parquet" or "csv"', "Trial.save")
        with TrialWriter(folder, format=format) as writer:
            writer.write_timeseries(self.timeseries)
            writer.finish(self.events, self.metadata)
        return writer.folder

    @classmethod
    def load(cls, folder: str | os.PathLike[str]) -> Trial:
        """Read a trial written by :meth:`save`; checks files and columns."""
        path = Path(folder)
        if not path.is_dir():
            raise InputDataError(str(path), "not a trial folder (no such directory)")
        parquet, csv = path / "timeseries.parquet", path / "timeseries.csv"
        if parquet.exists():
            ts = pd.read_parquet(parquet)
            source = parquet
        elif csv.exists():
            ts = pd.read_csv(csv, dtype={"strategy": "string"})
            source = csv
        else:
            raise InputDataError(str(path), "no timeseries.parquet or timeseries.csv in it")
        missing = [c for c in (*TIMESERIES_COLUMNS, "strategy") if c not in ts.columns]
        if missing:
            raise InputDataError(str(source), f"missing columns {missing}", column=missing[0])
        _check_numeric(ts, TIMESERIES_COLUMNS, source, may_be_nan=_MAY_BE_NAN)
        time = ts["time_s"].to_numpy(float)
        bad = np.flatnonzero(np.diff(time) <= 0.0)
        if bad.size:
            raise InputDataError(
                str(source),
                "time_s is not strictly increasing",
                row=int(bad[0]) + 1,
                column="time_s",
            )
        _check_allowed(ts, "strategy", STRATEGIES, source)
        events_path = path / "events.csv"
        if not events_path.exists():
            raise InputDataError(str(path), "no events.csv in it")
        events = pd.read_csv(
            events_path,
            keep_default_na=False,
            dtype={c: "string" for c in EVENT_COLUMNS if EVENT_COLUMNS[c] == "string"},
            na_values={
                c: ["", "NaN", "nan"] for c in EVENT_COLUMNS if EVENT_COLUMNS[c] == "float64"
            },
        )
        missing = [c for c in EVENT_COLUMNS if c not in events.columns]
        if missing:
            raise InputDataError(str(events_path), f"missing columns {missing}", column=missing[0])
        floats = [c for c in EVENT_COLUMNS if EVENT_COLUMNS[c] == "float64"]
        _check_numeric(events, floats, events_path, may_be_nan=set(floats) - {"time_s"})
        _check_allowed(events, "kind", EVENT_KINDS, events_path)
        events = events.astype(EVENT_COLUMNS)
        meta_path = path / "metadata.json"
        try:
            metadata = json.loads(meta_path.read_text(encoding="utf-8"))
        except FileNotFoundError as error:
            raise InputDataError(str(path), "no metadata.json in it") from error
        except json.JSONDecodeError as error:
            raise InputDataError(
                str(meta_path), f"not valid JSON: {error}", row=error.lineno
            ) from error
        ts["strategy"] = ts["strategy"].astype("string")
        return cls(ts, events, metadata)


_MAY_BE_NAN = MAY_BE_NAN


def _check_numeric(
    frame: pd.DataFrame, columns: Sequence[str], source: Path, may_be_nan: Set[str]
) -> None:
    """Convert ``columns`` to float in place; name the first cell that is not a number."""
    for column in columns:
        values = pd.to_numeric(frame[column], errors="coerce").astype(float)
        allowed = np.isfinite(values) | (np.isnan(values) & (column in may_be_nan))
        if column in may_be_nan:
            # A NaN the file wrote is allowed, a cell that does not parse is not.
            allowed &= ~(values.isna() & frame[column].notna())
        bad = np.flatnonzero(~np.asarray(allowed))
        if bad.size:
            row = int(bad[0])
            raise InputDataError(
                str(source),
                f"{frame[column].iloc[row]!r} is not a finite number",
                row=row,
                column=column,
            )
        frame[column] = values


def _check_allowed(frame: pd.DataFrame, column: str, allowed: Sequence[str], source: Path) -> None:
    """Name the first cell of ``column`` whose value is not one of ``allowed``."""
    bad = np.flatnonzero(~frame[column].astype("string").isin(allowed))
    if bad.size:
        row = int(bad[0])
        raise InputDataError(
            str(source),
            f"{column} {frame[column].iloc[row]!r} is not one of {list(allowed)}",
            row=row,
            column=column,
        )


__all__ = [
    "INFO_PREFIX",
    "Q_COLUMNS",
    "STRATEGY_COLUMN",
    "TAU_COLUMNS",
    "TIMESERIES_COLUMNS",
    "V_COLUMNS",
    "Trial",
]
