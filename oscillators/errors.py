"""Exceptions raised by :mod:`oscillators`.

Every error derives from :class:`OscillatorError`, so ``except OscillatorError`` catches
all of them; messages name the offending value and say what to change.
"""

from __future__ import annotations

__all__ = [
    "AnalysisError",
    "CompilationError",
    "CompilerNotFoundError",
    "LoopConsistencyError",
    "NetworkError",
    "OscillatorError",
    "ParameterError",
]


class OscillatorError(Exception):
    """Base class of every error raised by the oscillators package."""


class ParameterError(OscillatorError, ValueError):
    """A parameter value is out of bounds, has the wrong shape or is not finite."""


class NetworkError(OscillatorError, ValueError):
    """A coupling graph is malformed (unknown node, duplicate or self edge, ...)."""


class LoopConsistencyError(NetworkError):
    """The phase biases around a closed loop of couplings do not sum to a multiple of 2 pi."""


class CompilerNotFoundError(OscillatorError, RuntimeError):
    """No C compiler was found for CasADi's generated code."""


class CompilationError(OscillatorError, RuntimeError):
    """The C compiler failed on CasADi's generated code."""


class AnalysisError(OscillatorError, ValueError):
    """A trajectory cannot be analysed as asked (too short, not oscillating, ...)."""
