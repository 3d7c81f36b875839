"""Reading users' input files, with errors that name the file and what is wrong with it.

Every package reads its input files (scenarios, gait parameters, morphologies, calibration
sweeps, traces) through :func:`read_text`, so a folder, a missing, huge or binary file and text
that is not UTF-8 get the same one-line reason everywhere instead of a traceback.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from loco_io.errors import InputFileError

__all__ = ["MAX_INPUT_BYTES", "read_text"]

#: Largest input text file read whole (bytes): 512 MiB (sweeps and traces are far smaller).
MAX_INPUT_BYTES = 512 * 2**20


def read_text(
    path: str | Path,
    what: str = "file",
    error: type[Exception] | Callable[[InputFileError], Exception] | None = None,
    max_bytes: int = MAX_INPUT_BYTES,
    hint: str = "check the path",
) -> str:
    """The UTF-8 text of ``path`` (a BOM is skipped), or a one-line reason.

    Parameters
    ----------
    path
        The file.
    what
        How the message names the file's role (e.g. ``"--params"``, ``"scenario"``).
    error
        What is raised: an exception class called with the message (the calling package's own
        error type), a callable turning the :class:`InputFileError` into the exception to
        raise, or ``None`` for the :class:`InputFileError` itself.
    max_bytes
        Larger files are refused before they are read.
    hint
        What to do when the file is missing (end of that message).

    Raises
    ------
    InputFileError or ``error``
        Missing file, a folder, unreadable, larger than ``max_bytes``, or not UTF-8 (with the
        byte offset and line of the first bad byte).
    """
    try:
        return _read(Path(path), what, max_bytes, hint)
    except InputFileError as e:
        if error is None:
            raise
        if isinstance(error, type):
            raise error(str(e)) from e
        raise error(e) from e


def _read(p: Path, what: str, max_bytes: int, hint: str) -> str:
    if p.is_dir():
        raise InputFileError(p, what, "is a folder, not a file; give the file's path")
    if not p.exists():
        raise InputFileError(p, what, f"file not found; {hint}")
    try:
        size = p.stat().st_size
        if size > max_bytes:
            raise InputFileError(
                p, what, f"file is {size / 2**20:.0f} MiB, larger than the "
                f"{max_bytes / 2**20:g} MiB an input file may have"
            )
        data = p.read_bytes()
    except OSError as e:
        raise InputFileError(p, what, f"cannot read it ({e.strerror or e})") from e
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise InputFileError(
            p, what, f"not UTF-8 (byte 0x{data[e.start]:02x} at offset {e.start}); save the "
            "file as UTF-8", line=line,
        ) from None
