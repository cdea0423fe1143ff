"""Read a motion record as the user holds it: either kind, any column layout.

:func:`read_record` is the one entry point of the command line: a displacement record
(:class:`~rmp_pin.motion.recorded_ship_motion.RecordedShipMotion`) or an inertial one
(:class:`~rmp_pin.motion.imu_ship_motion.ImuShipMotion`), in rmp-pin's schema or through a
:class:`~rmp_pin.motion.column_map.ColumnMap`. Without a map (and ``missing_dof="error"``)
the file is read by the readers' own ``from_csv``, exactly as before; with one, the map
reads the mapped columns only, converts them (angles keep their declared unit so the
readers' unit checks apply), and the reader's errors and warnings name the log's own
columns.
"""

from __future__ import annotations

import os
from typing import Any

import pandas as pd

from rmp_pin.exceptions import InputDataError, ParameterError
from rmp_pin.motion.column_map import ColumnMap, MappedTable
from rmp_pin.motion.imu_ship_motion import ImuShipMotion
from rmp_pin.motion.recorded_ship_motion import (
    DEFAULT_LOWPASS_HZ,
    DEFAULT_MAX_GAP_S,
    RecordedShipMotion,
    _Options,
    _Where,
)

RECORD_KINDS: tuple[str, ...] = ("displacement", "imu")
"""``"displacement"``: the six displacements; ``"imu"``: an inertial sensor's log."""


def read_record(
    data: str | os.PathLike[str] | pd.DataFrame,
    *,
    kind: str = "displacement",
    column_map: ColumnMap | None = None,
    missing_dof: str = "error",
    convention: str = "z-up",
    lowpass_hz: float | None = DEFAULT_LOWPASS_HZ,
    max_gap_s: float = DEFAULT_MAX_GAP_S,
    keep_s: float | None = None,
    sensor_point_in_ship_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
    sensor_rotation_deg: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> RecordedShipMotion | ImuShipMotion:
    """A motion record, read (module docstring).

    Args:
        data: A CSV file or a DataFrame (not modified).
        kind: One of :data:`RECORD_KINDS`.
        column_map: The log's column names, units and signs; ``None``: the schema's names.
        missing_dof: ``"zero"``: absent displacements are zero (listed in
            ``describe()["checks"]["column_map"]["zeroed_dofs"]``); ``"error"``.
        convention: ``"z-up"`` or ``"ned"``.
        lowpass_hz: Zero-phase low-pass cut-off [Hz], ``None`` to disable.
        max_gap_s: Largest allowed interval between samples [s].
        keep_s: Seconds from the first sample that will be used [s], or ``None``.
        sensor_point_in_ship_m: The inertial sensor's (or the accelerometers') point [m].
        sensor_rotation_deg: An inertial sensor's axes in the ship's, z-y-x Euler angles
            (roll, pitch, yaw) [deg] (:mod:`rmp_pin.motion.imu_ship_motion`, *Mounting*);
            ``kind="imu"`` only.

    Raises:
        InputDataError: The record breaks its schema or the map (names source, row and
            the log's column).
        ParameterError: An option is out of range.
    """
    if kind not in RECORD_KINDS:
        raise ParameterError("kind", kind, " or ".join(map(repr, RECORD_KINDS)), "read_record")
    reader: type[RecordedShipMotion] | type[ImuShipMotion] = (
        RecordedShipMotion if kind == "displacement" else ImuShipMotion
    )
    options = _Options(
        convention, lowpass_hz, max_gap_s, keep_s, sensor_point_in_ship_m, sensor_rotation_deg
    )
    options.check()
    if reader is RecordedShipMotion and any(sensor_rotation_deg):
        raise ParameterError(
            "sensor_rotation_deg",
            sensor_rotation_deg,
            "(0, 0, 0) for a displacement record (a mounting rotation is an inertial "
            "sensor's: kind='imu')",
            "read_record",
        )
    is_file = not isinstance(data, pd.DataFrame)
    if column_map is None and missing_dof == "error":
        keywords: dict[str, Any] = {
            "convention": convention,
            "lowpass_hz": lowpass_hz,
            "max_gap_s": max_gap_s,
            "keep_s": keep_s,
            "sensor_point_in_ship_m": sensor_point_in_ship_m,
        }
        if reader is ImuShipMotion:
            keywords["sensor_rotation_deg"] = sensor_rotation_deg
        if isinstance(data, pd.DataFrame):
            return reader.from_dataframe(data, **keywords)
        return reader.from_csv(data, **keywords)
    column_map = column_map or ColumnMap.identity(_names(data))
    mapped = column_map.read(
        data, missing_dof=missing_dof, displacement_record=reader is RecordedShipMotion
    )
    source = str(data) if is_file else "<DataFrame>"
    table: dict[Any, Any] = {name: mapped.table[name].to_numpy() for name in mapped.table}
    where = _Where(source, is_file, pd.RangeIndex(len(mapped.table)))
    try:
        motion = reader._from_columns(list(table), table, len(mapped.table), where, options)
    except InputDataError as error:
        raise mapped.error(error) from error
    _report_mapping(motion, mapped)
    return motion


def _names(data: str | os.PathLike[str] | pd.DataFrame) -> list[str]:
    if isinstance(data, pd.DataFrame):
        return [str(c) for c in data.columns]
    return [str(c) for c in pd.read_csv(data, nrows=0).columns]


def _report_mapping(motion: RecordedShipMotion | ImuShipMotion, mapped: MappedTable) -> None:
    """The map's report in the checks; warnings renamed to the log's columns."""
    motion.checks["column_map"] = mapped.describe()
    renamed = []
    for warning in motion.warnings:
        column, sep, rest = warning.partition(": ")
        if sep and column in mapped.sources:
            warning = f"{mapped.sources[column]!r} (read as {column}): {rest}"
        renamed.append(warning)
    object.__setattr__(motion, "warnings", tuple(renamed))


__all__ = ["RECORD_KINDS", "read_record"]
