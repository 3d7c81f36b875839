"""Exception hierarchy of the :mod:`multibody` package."""

from __future__ import annotations


class MultibodyError(Exception):
    """Base class of every error raised by :mod:`multibody`."""


class MorphologyError(MultibodyError):
    """A morphology file or description is invalid.

    The message names the file, the offending key (e.g. ``connections[2].rotation_deg``) and
    value, and what to change.
    """


class SimulationDiverged(MultibodyError):
    """The multibody simulation blew up (NaN, exploding velocity or solver failure).

    Attributes
    ----------
    time : float
        Simulated time at which divergence was detected, s.
    body : str
        Name of the body (rigid cluster) that diverged, or ``"solver"``.
    """

    def __init__(self, message: str, time: float, body: str) -> None:
        super().__init__(message)
        self.time = float(time)
        self.body = body


class SettingsError(MultibodyError):
    """A simulation setting or a call argument has an invalid value."""
