"""Exceptions of :mod:`loco_io`; every one derives from :class:`LocoIOError`."""

from __future__ import annotations

__all__ = [
    "DurationError",
    "InputFileError",
    "LocoIOError",
    "OutputPathError",
    "ResourceLimitError",
]


class LocoIOError(Exception):
    """Base class of every error raised by :mod:`loco_io`."""


class DurationError(LocoIOError, ValueError):
    """A duration cannot be read, or is negative or not finite."""


class OutputPathError(LocoIOError, ValueError):
    """An output file cannot be written where it was asked for."""


class ResourceLimitError(LocoIOError, ValueError):
    """The work asked for would need more memory than the machine has."""


class InputFileError(LocoIOError, ValueError):
    """An input file cannot be read as text: missing, a folder, too large, not UTF-8.

    Attributes
    ----------
    path, what, reason, line
        The file, its role in the message (``"scenario"``, ``"--params"``), why it cannot be
        read, and the line of the problem (or ``None``).
    """

    def __init__(self, path, what: str, reason: str, line: int | None = None) -> None:
        self.path, self.what, self.reason, self.line = path, what, reason, line
        at = f" (line {line})" if line is not None else ""
        super().__init__(f"{what} {str(path)!r}{at}: {reason}")
