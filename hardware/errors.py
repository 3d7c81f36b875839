"""Exception hierarchy of the :mod:`hardware` package.

Every error raised on bad input, a broken serial channel or an unreadable camera frame derives
from :class:`HardwareError`, so callers can catch the whole package's failures in one clause.
"""

from __future__ import annotations


class HardwareError(Exception):
    """Base class of every error raised by :mod:`hardware`."""


class ConfigError(HardwareError):
    """A configuration value is invalid (the message names the field and the value)."""


class ProtocolError(HardwareError):
    """A message frame is malformed or cannot be encoded.

    Parameters
    ----------
    message : str
        What is wrong and what to do about it.
    field : str
        Name of the offending frame field (``"id"``, ``"type"``, ``"address"``, ``"time"``,
        ``"data"``, ``"checksum"``, ``"frame"``).
    offset : int, optional
        Byte offset of the problem, counted from the frame's ``#`` (or from the start of the
        stream for errors reported by :class:`hardware.protocol.FrameDecoder`).
    """

    def __init__(self, message: str, *, field: str, offset: int | None = None) -> None:
        self.field = field
        self.offset = offset
        where = f"field {field!r}" + ("" if offset is None else f" at byte {offset}")
        super().__init__(f"{where}: {message}")


class TransportError(HardwareError):
    """The serial channel cannot be opened, read or written (names the port/URL)."""


class LinkError(HardwareError):
    """The board did not answer as expected (timeout, wrong reply, unknown address)."""


class VisionError(HardwareError):
    """A camera frame cannot be read or processed."""


class MarkerNotFoundError(VisionError):
    """No valid three-disc marker in the image (too few blobs, or not the expected triangle)."""
