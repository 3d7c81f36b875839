"""Recorded potentiometer traces: the data model and its CSV format.

CSV format
----------
A header naming at least ``time_s, reading`` (any order, extra columns ignored, ``#`` lines are
comments). Optional columns: ``servo`` (servo id, selects the calibration of that servo) and
``angle_deg`` (a reference angle, e.g. the truth of a synthetic trace, used only for reporting
errors). Times must be strictly increasing (s); readings are raw counts.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from identification.errors import CalibrationFileError, FitError
from identification.io.files import open_text
from loco_io import open_atomic

TRACE_COLUMNS: tuple[str, ...] = ("time_s", "reading")


@dataclass(frozen=True, eq=False)
class TraceData:
    """A time series of potentiometer readings of one servo.

    Parameters
    ----------
    time_s : ndarray, shape (n,)
        Sample times (s), strictly increasing.
    reading : ndarray, shape (n,)
        Raw readings (counts).
    servo : ndarray of str, shape (n,), optional
        Servo id per sample.
    angle_deg : ndarray, shape (n,), optional
        Reference angle (deg), if known.
    """

    time_s: NDArray[np.float64]
    reading: NDArray[np.float64]
    servo: NDArray[np.str_] | None = None
    angle_deg: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        if len(self.time_s) != len(self.reading):
            raise FitError(f"trace has {len(self.time_s)} times but {len(self.reading)} readings")
        if len(self.time_s) > 1 and np.any(np.diff(self.time_s) <= 0):
            raise FitError("trace times must be strictly increasing")

    def __len__(self) -> int:
        return len(self.time_s)


def _cell_float(text: str, path: Path, row: int, column: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CalibrationFileError(
            path, f"expected a number, got {text!r}", row=row, column=column
        ) from None
    if not math.isfinite(value):
        raise CalibrationFileError(path, f"value {text!r} is not finite", row=row, column=column)
    return value


def read_trace_csv(path: str | Path) -> TraceData:
    """Read a trace CSV (format in the module docstring).

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    TraceData
        The trace.

    Raises
    ------
    CalibrationFileError
        On missing columns, bad cells or non-increasing times (file, row and column named).
    """
    path = Path(path)
    with open_text(path) as stream:
        reader = csv.reader(stream)
        header = next((r for r in reader if r and not r[0].lstrip().startswith("#")), None)
        if header is None:
            raise CalibrationFileError(path, "file is empty; expected a header line", row=1)
        header = [h.strip() for h in header]
        missing = [c for c in TRACE_COLUMNS if c not in header]
        if missing:
            raise CalibrationFileError(
                path,
                f"missing column(s) {missing}; found {header}",
                row=reader.line_num,
                column=missing[0],
            )
        idx = {c: header.index(c) for c in header}
        optional = [c for c in ("servo", "angle_deg") if c in idx]
        cols: dict[str, list] = {c: [] for c in (*TRACE_COLUMNS, *optional)}
        last_time = -math.inf
        for record in reader:
            if not record or record[0].lstrip().startswith("#") or not any(map(str.strip, record)):
                continue
            row = reader.line_num
            if len(record) < len(header):
                raise CalibrationFileError(
                    path, "row has fewer cells than the header", row=row, column=header[len(record)]
                )
            for c in cols:
                text = record[idx[c]].strip()
                cols[c].append(text if c == "servo" else _cell_float(text, path, row, c))
            if cols["time_s"][-1] <= last_time:
                raise CalibrationFileError(
                    path,
                    f"time {cols['time_s'][-1]} s is not after the previous {last_time} s; "
                    "sort the trace by time and remove duplicates",
                    row=row,
                    column="time_s",
                )
            last_time = cols["time_s"][-1]
    if not cols["time_s"]:
        raise CalibrationFileError(path, "no data rows after the header", row=2)
    return TraceData(
        time_s=np.array(cols["time_s"]),
        reading=np.array(cols["reading"]),
        servo=np.array(cols["servo"], dtype=str) if "servo" in cols else None,
        angle_deg=np.array(cols["angle_deg"]) if "angle_deg" in cols else None,
    )


def write_trace_csv(trace: TraceData, path: str | Path) -> Path:
    """Write a trace CSV atomically (``time_s, reading[, servo][, angle_deg]``).

    Parameters
    ----------
    trace : TraceData
        The trace.
    path : str or Path
        Destination file.

    Returns
    -------
    Path
        The destination path.
    """
    names = ["time_s", "reading"]
    columns: list[NDArray] = [trace.time_s, trace.reading]
    if trace.servo is not None:
        names.append("servo")
        columns.append(trace.servo)
    if trace.angle_deg is not None:
        names.append("angle_deg")
        columns.append(trace.angle_deg)

    with open_atomic(path) as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(names)
        for values in zip(*columns, strict=True):
            writer.writerow([v if isinstance(v, str) else f"{v:.9g}" for v in values])

    return Path(path)


def write_table_csv(path: str | Path, columns: dict[str, NDArray]) -> Path:
    """Write numeric columns as a CSV table atomically.

    Parameters
    ----------
    path : str or Path
        Destination file.
    columns : dict of str to ndarray
        Column name -> values (all the same length).

    Returns
    -------
    Path
        The destination path.
    """
    with open_atomic(path) as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(list(columns))
        for values in zip(*columns.values(), strict=True):
            writer.writerow([f"{float(v):.9g}" for v in values])

    return Path(path)
