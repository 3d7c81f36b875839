"""Exceptions of :mod:`cosim.learning.qlearning`."""

from __future__ import annotations

from cosim.errors import CosimError

__all__ = ["CheckpointError", "QLearningError"]


class QLearningError(CosimError, ValueError):
    """Bad Q-learning settings or spaces (the message names the value and where it came from)."""


class CheckpointError(QLearningError):
    """A checkpoint that does not belong to the run, or that cannot be read."""
