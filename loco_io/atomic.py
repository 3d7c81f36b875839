"""Atomic file output: every file appears complete or not at all, with one file mode.

Each writer writes a temporary file in the destination folder, named
``.loco-tmp-<pid>-<name>.<random><suffix>``, gives it the mode :data:`FILE_MODE` and moves it
into place with :func:`os.replace` (atomic on POSIX within one file system). On any failure
the temporary file is removed and an existing destination is left untouched. A process killed
mid-write leaves its temporary file behind; :func:`clean_stale_temporaries` removes such
leftovers (those whose writing process no longer runs) when the next run starts writing into
the folder.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

__all__ = [
    "FILE_MODE",
    "TEMP_PREFIX",
    "atomic_path",
    "clean_stale_temporaries",
    "move_into_place",
    "open_atomic",
    "save_figure",
    "write_bytes",
    "write_json",
    "write_npz",
    "write_text",
]

FILE_MODE = 0o644
"""Mode of every file written (owner read/write, everyone read), whatever the umask."""

TEMP_PREFIX = ".loco-tmp-"
"""Name prefix of the temporary files (hidden, recognisable, followed by the writer's pid)."""


@contextmanager
def atomic_path(path: str | Path, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; on success it replaces ``path``.

    For writers that want a file name (``savefig``, zip files, animation writers).

    Parameters
    ----------
    path : str or Path
        Destination file; its folder must exist.
    suffix : str, optional
        Suffix of the temporary file (default ``path``'s, so writers that infer the format
        from the name still see it).

    Yields
    ------
    Path
        The temporary file (already created, empty, mode 0600 until moved).
    """
    path = Path(path)
    folder = path.parent
    fd, name = tempfile.mkstemp(
        prefix=f"{TEMP_PREFIX}{os.getpid()}-{path.name}.",
        suffix=path.suffix if suffix is None else suffix,
        dir=folder,
    )
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        move_into_place(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def move_into_place(tmp: str | Path, path: str | Path) -> Path:
    """Give a finished file the mode :data:`FILE_MODE` and move it atomically onto ``path``.

    ``tmp`` must be on the same file system as ``path`` (best: in the same folder).

    Returns
    -------
    Path
        The destination path.
    """
    os.chmod(tmp, FILE_MODE)
    os.replace(tmp, path)
    return Path(path)


@contextmanager
def open_atomic(path: str | Path, mode: str = "w") -> Iterator[IO[Any]]:
    """Open a stream whose content replaces ``path`` when the ``with`` block succeeds.

    Parameters
    ----------
    path : str or Path
        Destination file.
    mode : {"w", "wb"}
        Text (UTF-8, no newline translation) or binary.
    """
    if mode not in ("w", "wb"):
        raise ValueError(f"open_atomic: mode must be 'w' or 'wb', got {mode!r}")
    with atomic_path(path) as tmp:
        if mode == "w":
            with open(tmp, "w", newline="", encoding="utf-8") as stream:
                yield stream
        else:
            with open(tmp, "wb") as stream:
                yield stream


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path."""
    with open_atomic(path, "wb") as stream:
        stream.write(data)
    return Path(path)


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8, newlines as given) to ``path`` atomically; returns the path."""
    with open_atomic(path, "w") as stream:
        stream.write(text)
    return Path(path)


def _plain(obj: object) -> object:
    """JSON fallback: numpy scalars and arrays to Python values, paths to strings."""
    if isinstance(obj, Path):
        return str(obj)
    item = getattr(obj, "item", None)
    tolist = getattr(obj, "tolist", None)
    if tolist is not None and getattr(obj, "ndim", 0) > 0:
        return tolist()
    if item is not None:
        return item()
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def write_json(
    path: str | Path,
    obj: object,
    *,
    indent: int | None = 2,
    allow_nan: bool = True,
    default: Callable[[object], object] | None = None,
) -> Path:
    """Write ``obj`` as JSON atomically (numpy values and paths converted).

    Parameters
    ----------
    path : str or Path
        Destination file.
    obj : object
        JSON-ready data; numpy scalars/arrays and paths are converted.
    indent : int or None
        Indentation (default 2).
    allow_nan : bool
        If false, NaN and infinities raise ``ValueError`` before anything is written.
    default : callable, optional
        Replaces the numpy/path conversion.
    """
    text = json.dumps(obj, indent=indent, allow_nan=allow_nan, default=default or _plain)
    return write_text(path, text)


def write_npz(path: str | Path, arrays: Mapping[str, Any], *, compressed: bool = True) -> Path:
    """Write named arrays as a NumPy ``.npz`` archive atomically.

    Parameters
    ----------
    path : str or Path
        Destination file (``.npz``).
    arrays : mapping
        ``{name: array}``.
    compressed : bool
        ``numpy.savez_compressed`` (default) or ``numpy.savez``.
    """
    import numpy as np

    save = np.savez_compressed if compressed else np.savez
    with open_atomic(path, "wb") as stream:
        save(stream, **arrays)
    return Path(path)


def save_figure(fig: Any, path: str | Path, **savefig: Any) -> Path:
    """Save a matplotlib figure atomically (format from ``path``'s suffix unless given).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure; not closed.
    path : str or Path
        Destination (``.png``, ``.pdf``, ``.svg``, ...).
    **savefig
        Passed to ``Figure.savefig`` (``dpi``, ``bbox_inches``, ...).
    """
    path = Path(path)
    savefig.setdefault("format", path.suffix.lstrip(".").lower() or "png")
    with atomic_path(path) as tmp:
        fig.savefig(tmp, **savefig)
    return path


def _writer_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def clean_stale_temporaries(folder: str | Path) -> list[Path]:
    """Remove temporary files that an interrupted earlier writer left in ``folder``.

    A temporary file (name starting with :data:`TEMP_PREFIX`) is stale when the process whose
    id its name carries no longer runs on this machine; files of live writers (other
    processes writing into the same folder at the same time) are kept. A missing folder is
    fine (nothing to clean). Folders shared between machines are not supported.

    Parameters
    ----------
    folder : str or Path
        The folder a run is about to write into (not searched recursively).

    Returns
    -------
    list of Path
        The files removed.
    """
    folder = Path(folder)
    if not folder.is_dir():
        return []
    removed = []
    for entry in folder.iterdir():
        name = entry.name
        if not name.startswith(TEMP_PREFIX) or not entry.is_file():
            continue
        pid_text = name[len(TEMP_PREFIX) :].split("-", 1)[0]
        if pid_text.isdigit() and _writer_alive(int(pid_text)):
            continue
        try:
            entry.unlink()
        except FileNotFoundError:  # its writer finished meanwhile
            continue
        removed.append(entry)
    return removed
