"""Checks made before a run starts: can the output be written, does the work fit in memory.

Both raise an error naming the offending value, so a command line can refuse with one line and
exit status 2 before it simulates or writes anything.
"""

from __future__ import annotations

import os
from pathlib import Path

from loco_io.errors import OutputPathError, ResourceLimitError

__all__ = [
    "available_memory_bytes",
    "check_memory",
    "check_output_file",
    "check_output_folder",
]


def check_output_file(path: str | Path, what: str = "output") -> Path:
    """Check that ``path`` can be written as a file, before any work starts.

    Parameters
    ----------
    path : str or Path
        The file a run will write (it may exist; it is then replaced).
    what : str
        Name used in messages, e.g. ``"-o/--output"``.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    OutputPathError
        ``path`` is a folder, its folder is missing or is a file, or the folder is not
        writable.
    """
    path = Path(path)
    folder = path.parent
    if path.is_dir():
        raise OutputPathError(f"{what}: {str(path)!r} is a folder; give a file name")
    if not folder.exists():
        raise OutputPathError(
            f"{what}: the folder {str(folder)!r} of {str(path)!r} does not exist; create it first"
        )
    if not folder.is_dir():
        raise OutputPathError(f"{what}: {str(folder)!r} is a file, not a folder ({str(path)!r})")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputPathError(f"{what}: cannot write into the folder {str(folder)!r}")
    return path


def check_output_folder(folder: str | Path, what: str = "--out") -> Path:
    """Check that ``folder`` can be created (or exists) and be written, before any work starts.

    Raises
    ------
    OutputPathError
        ``folder`` is an existing file, a path through a file, or its nearest existing parent
        is not writable.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise OutputPathError(f"{what} {str(folder)!r} is an existing file, not a folder")
    probe = folder
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir():
        raise OutputPathError(f"{what} {str(folder)!r}: {str(probe)!r} is a file, not a folder")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise OutputPathError(f"{what} {str(folder)!r}: cannot write into {str(probe)!r}")
    return folder


def available_memory_bytes() -> int | None:
    """Memory the system can still give (bytes), or ``None`` where it cannot be read."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(n_bytes: float, what: str) -> None:
    """Refuse work that would need more memory than the machine has available.

    Parameters
    ----------
    n_bytes : float
        Estimated memory the work needs (bytes).
    what : str
        What needs it, with the value that sets the size, e.g. ``"--duration 1e9s"``.

    Raises
    ------
    ResourceLimitError
        ``n_bytes`` exceeds the available memory (the message gives both figures).
    """
    available = available_memory_bytes()
    if available is not None and n_bytes > available:
        raise ResourceLimitError(
            f"{what} would need about {_size(n_bytes)} of memory, the machine has "
            f"{_size(available)} available; choose a smaller value"
        )


def _size(n: float) -> str:
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n < 1024 or unit == "PiB":
            return f"{n:.3g} {unit}"
        n /= 1024
    return f"{n:.3g} PiB"
