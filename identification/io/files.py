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

from identification.errors import CalibrationFileError

__all__ = ["MAX_FILE_BYTES", "open_text", "read_text_file"]

MAX_FILE_BYTES = 512 * 1024**2
"""Largest input file read (bytes); sweeps and traces are far smaller."""


def read_text_file(path: str | Path, hint: str = "check the path") -> str:
    """The text of a UTF-8 file (a BOM is skipped).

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
    path = Path(path)
    if path.is_dir():
        raise CalibrationFileError(path, "is a folder, not a file; give the file's path")
    if not path.is_file():
        raise CalibrationFileError(path, f"file not found; {hint}")
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise CalibrationFileError(
            path, f"file is {size / 1024**2:.0f} MiB, larger than the {MAX_FILE_BYTES // 1024**2} "
            "MiB an input file may have"
        )
    data = path.read_bytes()
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise CalibrationFileError(
            path,
            f"not UTF-8 (byte 0x{data[exc.start]:02x} at offset {exc.start}); save the file "
            "as UTF-8",
            row=line,
        ) from None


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
