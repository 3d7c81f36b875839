"""Calibration sweeps: the data model and its CSV format.

CSV format
----------
A header line naming at least the columns ``servo, direction, angle_deg, reading, time_s``
(any order; extra columns are ignored; lines starting with ``#`` are comments), then one row
per sample:

- ``servo``: servo identifier (text, e.g. ``0`` or ``hip``);
- ``direction``: ``up`` (angle increasing) or ``down`` (angle decreasing);
- ``angle_deg``: commanded servo angle (deg);
- ``reading``: raw potentiometer reading (ADC counts);
- ``time_s``: time stamp of the reading (s).

Consecutive rows of the same servo and direction form one sweep segment; within a segment the
angles must be strictly increasing (``up``) or strictly decreasing (``down``). An optional
integer ``sweep`` column, when present, starts a new segment whenever its value changes.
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

REQUIRED_COLUMNS: tuple[str, ...] = ("servo", "direction", "angle_deg", "reading", "time_s")
DIRECTIONS: tuple[str, ...] = ("up", "down")


@dataclass(frozen=True, eq=False)
class SweepData:
    """Potentiometer readings recorded while sweeping servos through known angles.

    Parameters
    ----------
    servo : ndarray of str, shape (n,)
        Servo identifier of each sample.
    direction : ndarray of str, shape (n,)
        ``"up"`` or ``"down"`` for each sample.
    angle_deg : ndarray of float, shape (n,)
        Commanded angle (deg).
    reading : ndarray of float, shape (n,)
        Potentiometer reading (ADC counts).
    time_s : ndarray of float, shape (n,)
        Time stamp (s).
    """

    servo: NDArray[np.str_]
    direction: NDArray[np.str_]
    angle_deg: NDArray[np.float64]
    reading: NDArray[np.float64]
    time_s: NDArray[np.float64]

    def __post_init__(self) -> None:
        n = len(self.angle_deg)
        for name in REQUIRED_COLUMNS:
            if len(getattr(self, name)) != n:
                raise FitError(
                    f"SweepData column {name!r} has {len(getattr(self, name))} entries, "
                    f"expected {n} like angle_deg"
                )
        bad = set(np.unique(self.direction)) - set(DIRECTIONS)
        if bad:
            raise FitError(f"SweepData directions must be 'up' or 'down', got {sorted(bad)}")

    def __len__(self) -> int:
        return len(self.angle_deg)

    @property
    def servos(self) -> list[str]:
        """Servo identifiers in order of first appearance."""
        _, first = np.unique(self.servo, return_index=True)
        return [str(self.servo[i]) for i in sorted(first)]

    def select(self, mask: NDArray[np.bool_]) -> SweepData:
        """Return the samples where ``mask`` is true."""
        return SweepData(
            servo=self.servo[mask],
            direction=self.direction[mask],
            angle_deg=self.angle_deg[mask],
            reading=self.reading[mask],
            time_s=self.time_s[mask],
        )

    def for_servo(self, servo: str | int) -> SweepData:
        """Return the samples of one servo."""
        return self.select(self.servo == str(servo))

    @property
    def direction_sign(self) -> NDArray[np.float64]:
        """+1 for ``up`` samples, -1 for ``down`` samples."""
        return np.where(self.direction == "up", 1.0, -1.0)


def _parse_float(text: str, path: Path, row: int, column: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise CalibrationFileError(
            path, f"expected a number, got {text!r}; fix or delete the row", row=row, column=column
        ) from None
    if not math.isfinite(value):
        raise CalibrationFileError(
            path, f"value {text!r} is not finite (NaN/inf); remove the row", row=row, column=column
        )
    return value


def _check_segments(path: Path, rows: list[int], cols: dict[str, list]) -> None:
    """Check angle order within each sweep segment (see the module docstring)."""
    sweep = cols.get("sweep")
    for i in range(1, len(rows)):
        same = (
            cols["servo"][i] == cols["servo"][i - 1]
            and cols["direction"][i] == cols["direction"][i - 1]
            and (sweep is None or sweep[i] == sweep[i - 1])
        )
        if not same:
            continue
        step = cols["angle_deg"][i] - cols["angle_deg"][i - 1]
        if step == 0:
            raise CalibrationFileError(
                path,
                f"duplicate angle {cols['angle_deg'][i]} deg in a {cols['direction'][i]!r} "
                f"sweep of servo {cols['servo'][i]!r} (previous row has the same angle); "
                "remove one of them",
                row=rows[i],
                column="angle_deg",
            )
        if (step < 0) == (cols["direction"][i] == "up"):
            raise CalibrationFileError(
                path,
                f"angle {cols['angle_deg'][i]} deg after {cols['angle_deg'][i - 1]} deg is out of "
                f"order for direction {cols['direction'][i]!r} (unsorted sweep); sort the sweep or "
                "add a 'sweep' column that separates sweeps",
                row=rows[i],
                column="angle_deg",
            )


def read_sweeps_csv(path: str | Path) -> SweepData:
    """Read calibration sweeps from a CSV file (format in the module docstring).

    Parameters
    ----------
    path : str or Path
        The CSV file.

    Returns
    -------
    SweepData
        The samples in file order.

    Raises
    ------
    CalibrationFileError
        On a missing file, missing columns, non-numeric or NaN cells, an unknown direction,
        unsorted or duplicate angles; the message names the file, row and column.
    """
    path = Path(path)
    with open_text(path) as stream:
        reader = csv.reader(stream)
        header = next((r for r in reader if r and not _is_comment(r)), None)
        if header is None:
            raise CalibrationFileError(path, "file is empty; expected a header line", row=1)
        header = [h.strip() for h in header]
        missing = [c for c in REQUIRED_COLUMNS if c not in header]
        if missing:
            raise CalibrationFileError(
                path,
                f"missing column(s) {missing}; the header must name {list(REQUIRED_COLUMNS)}, "
                f"found {header}",
                row=reader.line_num,
                column=missing[0],
            )
        index = {name: header.index(name) for name in header}
        wanted = list(REQUIRED_COLUMNS) + (["sweep"] if "sweep" in index else [])
        cols: dict[str, list] = {c: [] for c in wanted}
        rows: list[int] = []
        for record in reader:
            if not record or _is_comment(record) or all(not c.strip() for c in record):
                continue
            row = reader.line_num
            if len(record) < len(header):
                raise CalibrationFileError(
                    path,
                    f"row has {len(record)} cells, the header has {len(header)}",
                    row=row,
                    column=header[len(record)],
                )
            cell = {c: record[index[c]].strip() for c in wanted}
            direction = cell["direction"].lower()
            if direction not in DIRECTIONS:
                raise CalibrationFileError(
                    path,
                    f"direction must be 'up' or 'down', got {cell['direction']!r}",
                    row=row,
                    column="direction",
                )
            if not cell["servo"]:
                raise CalibrationFileError(path, "servo id is empty", row=row, column="servo")
            cols["servo"].append(cell["servo"])
            cols["direction"].append(direction)
            for c in ("angle_deg", "reading", "time_s"):
                cols[c].append(_parse_float(cell[c], path, row, c))
            if "sweep" in cols:
                cols["sweep"].append(cell["sweep"])
            rows.append(row)
    if not rows:
        raise CalibrationFileError(path, "no data rows after the header", row=2)
    _check_segments(path, rows, cols)
    return SweepData(
        servo=np.array(cols["servo"], dtype=str),
        direction=np.array(cols["direction"], dtype=str),
        angle_deg=np.array(cols["angle_deg"], dtype=float),
        reading=np.array(cols["reading"], dtype=float),
        time_s=np.array(cols["time_s"], dtype=float),
    )


def _is_comment(record: list[str]) -> bool:
    return record[0].lstrip().startswith("#")


def write_sweeps_csv(data: SweepData, path: str | Path) -> Path:
    """Write sweeps to a CSV file atomically (format in the module docstring).

    Parameters
    ----------
    data : SweepData
        The samples.
    path : str or Path
        Destination file.

    Returns
    -------
    Path
        The destination path.
    """
    with open_atomic(path) as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(REQUIRED_COLUMNS)
        for s, d, a, r, t in zip(
            data.servo, data.direction, data.angle_deg, data.reading, data.time_s, strict=True
        ):
            writer.writerow([s, d, f"{a:.6g}", f"{r:.6g}", f"{t:.6f}"])

    return Path(path)
