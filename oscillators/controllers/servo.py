"""Servo-safe output stage and the first-order servo lag used as a stand-in body.

Every controller's raw set-points pass through :func:`servo_safe` inside its compiled step:
one clamp to the actuator range and, optionally, a rate limit relative to the previous
command. No controller can therefore command outside the servo's range.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .errors import ControllerParameterError

__all__ = ["ServoLag", "ServoLimits", "servo_safe"]


def _per_module(value: float | Sequence[float], n: int, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape != (n,):
        raise ControllerParameterError(
            f"ServoLimits.{name} must be a scalar or have one value per module ({n}), "
            f"got shape {arr.shape}"
        )
    return arr.copy()


@dataclass(frozen=True)
class ServoLimits:
    """Actuator range and optional rate limit applied to every controller output.

    Parameters
    ----------
    lower, upper
        Range of the servo (rad); scalars or one value per module. The Y1 module's
        hinge spans +-90 deg.
    max_rate
        Largest change of the command per second (rad/s); ``inf`` disables the rate
        limit. The S3003 servo does about 60 deg / 0.23 s = 4.55 rad/s at 4.8 V.
    """

    lower: float | tuple[float, ...] = -math.pi / 2
    upper: float | tuple[float, ...] = math.pi / 2
    max_rate: float = math.inf

    def __post_init__(self) -> None:
        lo = np.atleast_1d(np.asarray(self.lower, dtype=float))
        hi = np.atleast_1d(np.asarray(self.upper, dtype=float))
        if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise ControllerParameterError(
                f"ServoLimits range must be finite (rad), got [{self.lower}, {self.upper}]"
            )
        if (lo.size == hi.size or 1 in (lo.size, hi.size)) and np.any(lo > hi):
            raise ControllerParameterError(
                f"ServoLimits needs lower <= upper (rad), got [{self.lower}, {self.upper}]"
            )
        if math.isnan(self.max_rate) or self.max_rate <= 0:
            raise ControllerParameterError(
                f"ServoLimits.max_rate must be > 0 rad/s (inf for none), got {self.max_rate}"
            )

    def vector(self, n: int) -> np.ndarray:
        """Run-time input of the compiled step: ``[lower (n), upper (n), max_rate]``."""
        lo, hi = _per_module(self.lower, n, "lower"), _per_module(self.upper, n, "upper")
        if np.any(lo > hi):
            raise ControllerParameterError(
                f"ServoLimits needs lower <= upper per module (rad), got {lo} and {hi}"
            )
        return np.concatenate([lo, hi, [self.max_rate]])


def servo_safe(u: ca.SX, u_prev: ca.SX, lim: ca.SX, dt: ca.SX) -> ca.SX:
    """Symbolic clamp (and rate limit) of raw set-points ``u`` (rad).

    Parameters
    ----------
    u
        Raw set-points, one per module (rad).
    u_prev
        Previous (safe) commands (rad).
    lim
        ``[lower (n), upper (n), max_rate]`` as from :meth:`ServoLimits.vector`.
    dt
        Control step (s).
    """
    n = u.shape[0]
    lo, hi, rate = lim[:n], lim[n : 2 * n], lim[2 * n]
    # u <- clip(u, u_prev - rate dt, u_prev + rate dt), then clip to [lo, hi]
    # (rate = inf gives +-inf bounds, i.e. no rate limit; dt > 0 always)
    step = rate * dt
    limited = ca.fmin(ca.fmax(u, u_prev - step), u_prev + step)
    return ca.fmin(ca.fmax(limited, lo), hi)


@dataclass(frozen=True)
class ServoLag:
    """First-order lag ``tau dy/dt = u - y`` standing in for servo + body in tests/benchmarks.

    Discretised exactly over a control step held constant (zero-order hold):
    ``y+ = u + (y - u) exp(-dt / tau)``. ``tau = 0`` is an ideal servo (``y+ = u``).

    Parameters
    ----------
    tau
        Time constant (s), >= 0.
    """

    tau: float = 0.0

    def __post_init__(self) -> None:
        if not math.isfinite(self.tau) or self.tau < 0:
            raise ControllerParameterError(
                f"ServoLag.tau must be finite and >= 0 s, got {self.tau}"
            )

    def decay(self, dt: float) -> float:
        """Factor ``exp(-dt / tau)`` over one step of ``dt`` s (0 for an ideal servo)."""
        return 0.0 if self.tau == 0 else math.exp(-dt / self.tau)
