"""Exceptions raised by :mod:`oscillators.controllers`.

They derive from the package-wide :class:`~oscillators.errors.OscillatorError` (and
:class:`~oscillators.errors.ParameterError` for bad values), so callers can catch either
level; messages name the offending value, where it came from, and what to change.
"""

from __future__ import annotations

from ..errors import OscillatorError, ParameterError

__all__ = [
    "ControllerError",
    "ControllerParameterError",
    "FitError",
]


class ControllerError(OscillatorError):
    """Base class of every error raised by the controller family."""


class ControllerParameterError(ControllerError, ParameterError):
    """A controller parameter is out of bounds, missing, unknown, NaN or of the wrong length."""


class FitError(ControllerError, ValueError):
    """A target trajectory cannot be fitted (too short, not finite, bad period, ...)."""
