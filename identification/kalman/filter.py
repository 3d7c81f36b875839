"""Batch Kalman filtering and RTS smoothing of a recorded trace, built on filterpy.

The update is filterpy's ``KalmanFilter.update``, which uses the Joseph form
``P = (I - K H) P (I - K H)' + K R K'``. The measurement noise may depend on the position:
``R_k = r(H x_k^-)`` is evaluated at the predicted position.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from identification.errors import ModelError
from identification.kalman.process_models import ProcessModel

if TYPE_CHECKING:
    from filterpy.kalman import KalmanFilter

MeasurementVariance = float | Callable[[NDArray[np.float64]], NDArray[np.float64] | float]


@dataclass(frozen=True, eq=False)
class FilterResult:
    """Output of :func:`run_filter` (states in absolute coordinates, e.g. deg, deg/s).

    Attributes
    ----------
    model : ProcessModel
        The process model used.
    x_prior, x_post : ndarray, shape (N, n)
        Predicted and updated state means.
    P_prior, P_post : ndarray, shape (N, n, n)
        Predicted and updated covariances.
    innovation : ndarray, shape (N,)
        ``y_k = z_k - H x_k^-`` (deg); NaN where the measurement was missing.
    innovation_var : ndarray, shape (N,)
        ``S_k = H P_k^- H' + R_k`` (deg^2).
    measurement_var : ndarray, shape (N,)
        ``R_k`` used (deg^2).
    nis : ndarray, shape (N,)
        Normalised innovation squared ``y_k^2 / S_k``.
    log_likelihood : float
        Sum of the Gaussian innovation log-densities (NaN steps excluded).
    """

    model: ProcessModel
    x_prior: NDArray[np.float64]
    x_post: NDArray[np.float64]
    P_prior: NDArray[np.float64]
    P_post: NDArray[np.float64]
    innovation: NDArray[np.float64]
    innovation_var: NDArray[np.float64]
    measurement_var: NDArray[np.float64]
    nis: NDArray[np.float64]
    log_likelihood: float

    @property
    def position(self) -> NDArray[np.float64]:
        """Filtered position (first state)."""
        return self.x_post[:, 0]

    @property
    def position_sd(self) -> NDArray[np.float64]:
        """SD of the filtered position."""
        return np.sqrt(self.P_post[:, 0, 0])


def _variance_fn(r: MeasurementVariance) -> Callable[[float], float]:
    if callable(r):
        return lambda p: float(np.asarray(r(np.asarray(p))))
    value = float(r)
    if not value > 0:
        raise ModelError(f"measurement variance must be > 0, got {value}")
    return lambda p: value


def make_filter(model: ProcessModel, x0: ArrayLike, p0: ArrayLike) -> KalmanFilter:
    """A filterpy :class:`KalmanFilter` on the deviation ``x - c`` of ``model``.

    Parameters
    ----------
    model : ProcessModel
        Process model.
    x0 : array_like, shape (n,)
        Initial state (absolute coordinates).
    p0 : array_like, shape (n, n)
        Initial covariance.

    Returns
    -------
    filterpy.kalman.KalmanFilter
        Ready to ``predict``/``update`` in deviation coordinates.
    """
    from filterpy.kalman import KalmanFilter  # imported on use: filterpy loads scipy.stats

    kf = KalmanFilter(dim_x=model.dim_x, dim_z=1)
    kf.F = model.F.copy()
    kf.Q = model.Q.copy()
    kf.H = model.H.copy()
    kf.x = (np.asarray(x0, dtype=float) - model.equilibrium).reshape(-1, 1)
    kf.P = np.asarray(p0, dtype=float).copy()
    return kf


def default_initial_state(
    model: ProcessModel, z: NDArray[np.float64], r0: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Diffuse start: position = first measurement (variance R), derivatives 0 (wide prior)."""
    span = float(np.nanmax(z) - np.nanmin(z)) if np.isfinite(z).any() else 1.0
    span = span or 1.0
    x0 = np.zeros(model.dim_x)
    first = z[np.isfinite(z)][0] if np.isfinite(z).any() else 0.0
    x0[0] = first
    scales = [np.sqrt(r0)] + [10.0 * span * (10.0**k) for k in range(model.dim_x - 1)]
    return x0, np.diag(np.square(scales))


def run_filter(
    model: ProcessModel,
    z: ArrayLike,
    r: MeasurementVariance,
    *,
    x0: ArrayLike | None = None,
    p0: ArrayLike | None = None,
) -> FilterResult:
    """Filter a measured position sequence (batch over a recorded trace).

    Parameters
    ----------
    model : ProcessModel
        Process model at the trace's sample period.
    z : array_like, shape (N,)
        Measured positions (deg); NaN marks a missing sample (prediction only).
    r : float or callable
        Measurement variance (deg^2), or ``r(position_deg) -> variance`` evaluated at the
        predicted position (e.g. :meth:`Calibration.measurement_variance_deg2`).
    x0, p0 : array_like, optional
        Prior of the first state; default :func:`default_initial_state`.

    Returns
    -------
    FilterResult
        Priors, posteriors, innovations, NIS and log-likelihood.
    """
    z = np.asarray(z, dtype=float).ravel()
    if z.size == 0:
        raise ModelError("cannot filter an empty measurement sequence")
    var = _variance_fn(r)
    first = z[np.isfinite(z)][0] if np.isfinite(z).any() else 0.0
    if x0 is None or p0 is None:
        dx0, dp0 = default_initial_state(model, z, var(first))
        x0 = dx0 if x0 is None else x0
        p0 = dp0 if p0 is None else p0
    kf = make_filter(model, x0, p0)
    n, c = model.dim_x, model.equilibrium
    out = {k: np.empty((z.size, n)) for k in ("xp", "xu")}
    cov = {k: np.empty((z.size, n, n)) for k in ("pp", "pu")}
    y, s, rr = (np.full(z.size, np.nan) for _ in range(3))
    loglik = 0.0
    for k in range(z.size):
        if k > 0:
            # x = F x ;  P = F P F' + Q
            kf.predict()
        out["xp"][k], cov["pp"][k] = kf.x[:, 0] + c, kf.P
        rk = var(kf.x[0, 0] + c[0])
        rr[k] = rk
        if np.isfinite(z[k]):
            kf.update(np.array([[z[k] - c[0]]]), R=np.array([[rk]]))
            y[k], s[k] = kf.y[0, 0], kf.S[0, 0]
            loglik += -0.5 * (np.log(2.0 * np.pi * s[k]) + y[k] ** 2 / s[k])
        out["xu"][k], cov["pu"][k] = kf.x[:, 0] + c, kf.P
    return FilterResult(
        model=model,
        x_prior=out["xp"],
        x_post=out["xu"],
        P_prior=cov["pp"],
        P_post=cov["pu"],
        innovation=y,
        innovation_var=s,
        measurement_var=rr,
        nis=y**2 / s,
        log_likelihood=float(loglik),
    )


@dataclass(frozen=True, eq=False)
class SmootherResult:
    """Output of :func:`rts_smooth`.

    Attributes
    ----------
    x : ndarray, shape (N, n)
        Smoothed state means (absolute coordinates).
    P : ndarray, shape (N, n, n)
        Smoothed covariances.
    """

    x: NDArray[np.float64]
    P: NDArray[np.float64]

    @property
    def position(self) -> NDArray[np.float64]:
        """Smoothed position (first state)."""
        return self.x[:, 0]


def rts_smooth(result: FilterResult) -> SmootherResult:
    """Rauch-Tung-Striebel smoothing of a filtered trace (filterpy's ``rts_smoother``).

    Parameters
    ----------
    result : FilterResult
        Output of :func:`run_filter`.

    Returns
    -------
    SmootherResult
        Smoothed means and covariances.
    """
    model = result.model
    from filterpy.kalman import KalmanFilter

    kf = KalmanFilter(dim_x=model.dim_x, dim_z=1)
    kf.F, kf.Q, kf.H = model.F, model.Q, model.H
    xs, ps, _, _ = kf.rts_smoother(result.x_post - model.equilibrium, result.P_post.copy())
    return SmootherResult(np.asarray(xs) + model.equilibrium, np.asarray(ps))
