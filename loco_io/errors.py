"""Exceptions of :mod:`loco_io`; every one derives from :class:`LocoIOError`."""

from __future__ import annotations

__all__ = ["DurationError", "LocoIOError", "OutputPathError", "ResourceLimitError"]


class LocoIOError(Exception):
    """Base class of every error raised by :mod:`loco_io`."""


class DurationError(LocoIOError, ValueError):
    """A duration cannot be read, or is negative or not finite."""


class OutputPathError(LocoIOError, ValueError):
    """An output file cannot be written where it was asked for."""


class ResourceLimitError(LocoIOError, ValueError):
    """The work asked for would need more memory than the machine has."""
