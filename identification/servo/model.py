"""Servo dynamics: a rate-limited second-order model, its fit to responses, python-control export.

Model (R, SPEC section 5): ``theta'' = wn^2 (u - theta) - 2 zeta wn theta'`` with the velocity
clipped to ``|theta'| <= rate_limit``; ``u`` is the commanded angle held between samples.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import optimize

if TYPE_CHECKING:  # python-control is imported on use: it costs ~0.5 s at import
    import control

from identification.errors import FitError, ModelError


@dataclass(frozen=True)
class ServoModel:
    """Rate-limited second-order servo.

    Parameters
    ----------
    wn : float
        Natural frequency (rad/s).
    zeta : float
        Damping ratio (-).
    rate_limit : float
        Maximum speed (deg/s, or the unit of the command per s); ``inf`` for none.
    """

    wn: float = 25.0
    zeta: float = 0.8
    rate_limit: float = 300.0

    def __post_init__(self) -> None:
        if not (self.wn > 0 and self.zeta > 0 and self.rate_limit > 0):
            raise ModelError(
                f"ServoModel needs wn > 0 rad/s, zeta > 0, rate_limit > 0, got "
                f"{self.wn}, {self.zeta}, {self.rate_limit}"
            )

    def simulate(
        self, time_s: ArrayLike, command: ArrayLike, *, substeps: int | None = None
    ) -> NDArray[np.float64]:
        """Response (deg) to a sampled command (deg), starting at rest at ``command[0]``.

        Parameters
        ----------
        time_s : array_like, shape (N,)
            Uniform sample times (s).
        command : array_like, shape (N,)
            Commanded angle, zero-order hold between samples.
        substeps : int, optional
            Integration substeps per sample (semi-implicit Euler); default keeps
            ``wn h <= 0.02``.

        Returns
        -------
        ndarray, shape (N,)
            Servo angle at the sample times.
        """
        t = np.asarray(time_s, dtype=float)
        u = np.asarray(command, dtype=float)
        if t.shape != u.shape or t.size < 2:
            raise ModelError(f"time and command must match and have >= 2 samples: {t.shape}")
        dt = float(t[1] - t[0])
        n_sub = substeps or self.default_substeps(dt)
        theta, omega = float(u[0]), 0.0
        out = np.empty(t.size)
        out[0] = theta
        for k in range(1, t.size):
            theta, omega = self.advance(theta, omega, float(u[k - 1]), dt, n_sub)
            out[k] = theta
        return out

    def default_substeps(self, dt: float) -> int:
        """Substeps per interval ``dt`` (s) that keep ``wn h <= 0.02``."""
        return max(1, int(np.ceil(self.wn * dt / 0.02)))

    def advance(
        self, theta: float, omega: float, target: float, dt: float, substeps: int | None = None
    ) -> tuple[float, float]:
        """State after holding the command ``target`` (deg) for ``dt`` (s).

        Parameters
        ----------
        theta, omega : float
            Angle (deg) and speed (deg/s) at the start.
        target : float
            Commanded angle (deg), held constant.
        dt : float
            Interval (s), >= 0.
        substeps : int, optional
            Semi-implicit Euler substeps; default :meth:`default_substeps`.

        Returns
        -------
        tuple of float
            ``(theta, omega)`` at the end of the interval.
        """
        if not dt >= 0:
            raise ModelError(f"ServoModel.advance needs dt >= 0 s, got {dt}")
        n_sub = substeps or self.default_substeps(dt)
        h = dt / n_sub
        wn2, c = self.wn**2, 2.0 * self.zeta * self.wn
        vmax = self.rate_limit
        for _ in range(n_sub):
            # v += h (wn^2 (u - theta) - 2 zeta wn v), clipped; theta += h v
            omega += h * (wn2 * (target - theta) - c * omega)
            omega = min(vmax, max(-vmax, omega))
            theta += h * omega
        return theta, omega

    def to_control(self) -> control.TransferFunction:
        """Linear part ``wn^2 / (s^2 + 2 zeta wn s + wn^2)`` (the rate limit is dropped)."""
        import control

        return control.tf([self.wn**2], [1.0, 2.0 * self.zeta * self.wn, self.wn**2])


@dataclass(frozen=True, eq=False)
class ServoResponse:
    """A measured servo response.

    Parameters
    ----------
    time_s : ndarray, shape (N,)
        Uniform sample times (s).
    command : ndarray, shape (N,)
        Commanded angle (deg).
    position : ndarray, shape (N,)
        Measured angle (deg).
    """

    time_s: NDArray[np.float64]
    command: NDArray[np.float64]
    position: NDArray[np.float64]


@dataclass(frozen=True)
class ServoFit:
    """Result of :func:`fit_servo_model`.

    Attributes
    ----------
    model : ServoModel
        Fitted model.
    rmse_deg : float
        RMS residual over all responses (deg).
    success : bool
        Optimiser status.
    message : str
        Optimiser message.
    """

    model: ServoModel
    rmse_deg: float
    success: bool
    message: str


def _peak_speed(responses: Sequence[ServoResponse]) -> float:
    """Robust peak speed of the measured responses (98th percentile of a smoothed slope)."""
    speeds = []
    for r in responses:
        smooth = np.convolve(r.position, np.ones(5) / 5.0, mode="valid")
        speeds.append(np.abs(np.diff(smooth)) / float(r.time_s[1] - r.time_s[0]))
    return float(np.percentile(np.concatenate(speeds), 98.0)) or 1.0


def fit_servo_model(
    responses: Sequence[ServoResponse],
    initial: ServoModel | None = None,
    *,
    fit_rate_limit: bool = True,
) -> ServoFit:
    """Fit ``wn``, ``zeta`` (and the rate limit) to step/sine responses by least squares.

    Parameters
    ----------
    responses : sequence of ServoResponse
        Measured responses (each simulated from rest at its first command).
    initial : ServoModel, optional
        Starting guess.
    fit_rate_limit : bool
        Fit the rate limit too; otherwise keep ``initial.rate_limit``.

    Returns
    -------
    ServoFit
        The fitted model and its residual.
    """
    if not responses:
        raise FitError("fit_servo_model needs at least one response")
    initial = initial or ServoModel()
    substeps = [  # fixed per response so the cost is smooth in the parameters
        max(1, int(np.ceil(8 * initial.wn * float(r.time_s[1] - r.time_s[0]) / 0.02)))
        for r in responses
    ]

    def model_of(theta: NDArray) -> ServoModel:
        rate = float(np.exp(theta[2])) if fit_rate_limit else initial.rate_limit
        return ServoModel(float(np.exp(theta[0])), float(np.exp(theta[1])), rate)

    def residual(theta: NDArray) -> NDArray:
        model = model_of(theta)
        parts = [
            model.simulate(r.time_s, r.command, substeps=n) - r.position
            for r, n in zip(responses, substeps, strict=True)
        ]
        return np.concatenate(parts)

    rate = initial.rate_limit
    if fit_rate_limit:
        # a limit above the fastest observed speed has zero gradient: start just below it
        rate = min(rate, 0.95 * _peak_speed(responses))
    best = None
    for wn in (initial.wn, 2.0 * initial.wn, 0.5 * initial.wn):  # a few starts in wn
        start = np.log([wn, initial.zeta, rate])[: 3 if fit_rate_limit else 2]
        trial = optimize.least_squares(residual, start, diff_step=1e-4)
        if best is None or trial.cost < best.cost:
            best = trial
    result = best
    model = model_of(result.x)
    rmse = float(np.sqrt(np.mean(result.fun**2)))
    return ServoFit(model, rmse, bool(result.success), str(result.message))
