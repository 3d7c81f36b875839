"""Reading a measurement or calibration file as text, with errors that name the file.

Why: every reader must refuse a folder, a huge or binary file and text that is not UTF-8 with
one :class:`~identification.errors.CalibrationFileError` naming the file (and the line),
instead of a Python traceback.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import loco_io
from identification.errors import CalibrationFileError

__all__ = ["MAX_FILE_BYTES", "open_text", "read_text_file"]

MAX_FILE_BYTES = loco_io.MAX_INPUT_BYTES
"""Largest input file read (bytes); sweeps and traces are far smaller."""


def read_text_file(path: str | Path, hint: str = "check the path") -> str:
    """The text of a UTF-8 file (:func:`loco_io.read_text`; a BOM is skipped).

    Parameters
    ----------
    path : str or Path
        The file.
    hint : str
        What to do when the file is missing (end of the message).

    Raises
    ------
    CalibrationFileError
        Missing, a folder, larger than :data:`MAX_FILE_BYTES`, or not UTF-8 text (the line of
        the first bad byte is named).
    """
    return loco_io.read_text(
        path,
        max_bytes=MAX_FILE_BYTES,
        hint=hint,
        error=lambda e: CalibrationFileError(Path(path), e.reason, row=e.line),
    )


@contextmanager
def open_text(path: str | Path, hint: str = "check the path") -> Iterator[io.StringIO]:
    """The file's text (:func:`read_text_file`) as a stream for :mod:`csv`.

    A :class:`csv.Error` raised in the ``with`` block (a NUL byte, a field over the csv
    module's size limit) becomes a :class:`CalibrationFileError` naming the line.
    """
    text = read_text_file(path, hint)
    stream = io.StringIO(text, newline="")
    try:
        yield stream
    except csv.Error as exc:
        read = text[: stream.tell()]
        line = read.count("\n") + (0 if read.endswith("\n") else 1)
        raise CalibrationFileError(path, f"cannot read it as CSV: {exc}", row=line) from None
