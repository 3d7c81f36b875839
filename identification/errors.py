"""Exception hierarchy of the :mod:`identification` package.

Every error raised on bad user input derives from :class:`IdentificationError`, so callers can
catch the whole package's failures with one ``except`` clause.
"""

from __future__ import annotations

from pathlib import Path


class IdentificationError(Exception):
    """Base class of every error raised by :mod:`identification`."""


class CalibrationFileError(IdentificationError):
    """A sweeps/trace CSV or calibration JSON file is malformed.

    Parameters
    ----------
    path : str or Path
        The offending file.
    message : str
        What is wrong and what to do about it.
    row : int, optional
        1-based line number in the file (the header is line 1).
    column : str, optional
        Name of the offending column or JSON key.
    """

    def __init__(
        self,
        path: str | Path,
        message: str,
        *,
        row: int | None = None,
        column: str | None = None,
    ) -> None:
        self.path = Path(path)
        self.row = row
        self.column = column
        where = str(self.path)
        if row is not None:
            where += f", row {row}"
        if column is not None:
            where += f", column {column!r}"
        super().__init__(f"{where}: {message}")


class CalibrationRangeError(IdentificationError):
    """A value lies outside the range a calibration was fitted on."""


class FitError(IdentificationError):
    """A fit cannot be made from the data given (too few points, bad arguments)."""


class ModelError(IdentificationError):
    """A process, noise or servo model was given invalid parameters."""
