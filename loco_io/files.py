"""Reading users' input files with errors that name the file and what is wrong with it."""

from __future__ import annotations

from pathlib import Path

__all__ = ["MAX_INPUT_BYTES", "read_text"]

#: Largest input text file read whole (bytes): 256 MiB.
MAX_INPUT_BYTES = 256 * 2**20


def read_text(
    path: str | Path,
    what: str = "file",
    error: type[Exception] = ValueError,
    max_bytes: int = MAX_INPUT_BYTES,
) -> str:
    """The UTF-8 text of ``path``, or ``error`` with a one-line reason.

    Parameters
    ----------
    path
        The file.
    what
        How the message names the file's role (e.g. ``"--params"``, ``"scenario"``).
    error
        Exception class raised (the calling package's own error type).
    max_bytes
        Larger files are refused before they are read.

    Raises
    ------
    error
        Missing file, a folder, unreadable, larger than ``max_bytes``, or not UTF-8 (with the
        byte offset of the first bad byte).
    """
    p = Path(path)
    where = f"{what} {str(p)!r}"
    if not p.exists():
        raise error(f"{where}: no such file")
    if p.is_dir():
        raise error(f"{where} is a folder; give a file")
    try:
        size = p.stat().st_size
        if size > max_bytes:
            raise error(
                f"{where} is {size / 2**20:.1f} MiB, over the {max_bytes / 2**20:g} MiB limit"
            )
        data = p.read_bytes()
    except OSError as e:
        raise error(f"{where}: cannot read it ({e.strerror or e})") from e
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise error(
            f"{where} is not UTF-8 text (byte {e.start}: {data[e.start:e.start + 1]!r}); save it "
            f"as UTF-8"
        ) from e
