"""Noise tuning by maximum innovation likelihood, and frequency estimation of a trace."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import optimize, signal

from identification._kalman import default_initial_state
from identification._process_models import ProcessModel
from identification.errors import FitError


def innovation_log_likelihood(
    model: ProcessModel,
    z: ArrayLike,
    r: float | Callable[[float], float],
) -> float:
    """Innovation log-likelihood of a filter run, lean loop for tuning.

    Same recursion, prior and Joseph-form update as :func:`run_filter` (tested to agree with
    its filterpy-based ``log_likelihood``), without storing the history.

    Parameters
    ----------
    model : ProcessModel
        Process model.
    z : array_like, shape (N,)
        Measured positions (deg); NaN = missing.
    r : float or callable
        Measurement variance (deg^2) or ``r(position_deg)``.

    Returns
    -------
    float
        ``sum_k -0.5 (log(2 pi S_k) + y_k^2 / S_k)``.
    """
    z = np.asarray(z, dtype=float).ravel()
    var = r if callable(r) else (lambda p: float(r))
    f, q, c0 = model.F, model.Q, float(model.equilibrium[0])
    finite = z[np.isfinite(z)]
    x, p = default_initial_state(model, z, float(var(finite[0] if finite.size else 0.0)))
    x = x - model.equilibrium
    eye = np.eye(model.dim_x)
    total = 0.0
    for k in range(z.size):
        if k:
            # x = F x ;  P = F P F' + Q
            x = f @ x
            p = f @ p @ f.T + q
        if not np.isfinite(z[k]):
            continue
        rk = float(var(x[0] + c0))
        s = p[0, 0] + rk
        y = z[k] - c0 - x[0]
        gain = p[:, 0] / s
        x = x + gain * y
        # P = (I - K H) P (I - K H)' + K R K'
        ikh = eye.copy()
        ikh[:, 0] -= gain
        p = ikh @ p @ ikh.T + np.outer(gain, gain) * rk
        total += -0.5 * (np.log(2.0 * np.pi * s) + y * y / s)
    return float(total)


@dataclass(frozen=True, eq=False)
class TuningResult:
    """Result of :func:`tune_noise`.

    Attributes
    ----------
    model : ProcessModel
        The model with the tuned process noise density.
    qc : float
        Tuned process noise density.
    r_scale : float
        Tuned factor on the measurement variance (1 = the noise model as given).
    log_likelihood : float
        Innovation log-likelihood at the optimum.
    success : bool
        Optimiser status.
    message : str
        Optimiser message.
    at_bound : bool
        A factor ended on a search bound (e.g. ``qc`` at the lower bound: the data are
        consistent with no process noise, a pure sinusoid).
    """

    model: ProcessModel
    qc: float
    r_scale: float
    log_likelihood: float
    success: bool
    message: str
    at_bound: bool = False

    def measurement_variance(self, base: float | Callable) -> float | Callable:
        """The tuned measurement variance: ``r_scale * base`` (constant or callable)."""
        if callable(base):
            return lambda p: self.r_scale * np.asarray(base(p))
        return self.r_scale * float(base)


def tune_noise(
    model: ProcessModel,
    z: ArrayLike,
    r_base: float | Callable[[NDArray[np.float64]], NDArray[np.float64] | float] = 1.0,
    *,
    tune_r: bool = True,
    bounds_log10: tuple[float, float] = (-8.0, 10.0),
) -> TuningResult:
    """Choose the process noise ``qc`` (and a scale on R) maximising the innovation likelihood.

    Parameters
    ----------
    model : ProcessModel
        Model whose ``qc`` is tuned (its value is the starting point).
    z : array_like, shape (N,)
        Measured positions (deg).
    r_base : float or callable
        Measurement variance (deg^2) or ``r(position)``; tuned as ``r_scale * r_base``.
    tune_r : bool
        Also tune ``r_scale``; otherwise it stays 1.
    bounds_log10 : tuple of float
        Search bounds of ``log10(qc)`` and ``log10(r_scale)``.

    Returns
    -------
    TuningResult
        Tuned model and factors.
    """
    z = np.asarray(z, dtype=float)
    if np.isfinite(z).sum() < 10:
        raise FitError("need at least 10 finite measurements to tune the noise")

    def r_of(scale: float) -> float | Callable[[float], float]:
        if callable(r_base):
            return lambda p: scale * float(np.asarray(r_base(p)))
        return scale * float(r_base)

    def cost(theta: NDArray) -> float:
        theta = np.clip(theta, *bounds_log10)
        qc = 10.0 ** theta[0]
        scale = 10.0 ** theta[1] if tune_r else 1.0
        return -innovation_log_likelihood(model.with_noise(qc), z, r_of(scale))

    q_start = np.log10(model.qc) if model.qc > 0 else 0.0
    start = np.array([q_start, 0.0]) if tune_r else np.array([q_start])
    # Nelder-Mead in log10 space: derivative-free, ~1 % precision on the factors
    best = optimize.minimize(
        cost,
        np.clip(start, *bounds_log10),
        method="Nelder-Mead",
        options={"xatol": 5e-3, "fatol": 1e-3, "initial_simplex": _simplex(start)},
    )
    best.x = np.clip(best.x, *bounds_log10)
    qc = float(10.0 ** best.x[0])
    scale = float(10.0 ** best.x[1]) if tune_r else 1.0
    at_bound = bool(
        np.any(np.isclose(best.x, bounds_log10[0]) | np.isclose(best.x, bounds_log10[1]))
    )
    return TuningResult(
        model.with_noise(qc),
        qc,
        scale,
        -float(best.fun),
        bool(best.success),
        str(best.message),
        at_bound,
    )


def _simplex(start: NDArray) -> NDArray:
    """Initial simplex with 1-decade steps, so a poor start still finds the right decade."""
    return np.vstack([start] + [start + np.eye(start.size)[i] for i in range(start.size)])


def dominant_frequency(time_s: ArrayLike, z: ArrayLike) -> float:
    """Frequency (Hz) of the largest periodogram peak of a uniformly sampled signal.

    Parameters
    ----------
    time_s : array_like, shape (N,)
        Sample times (s), nearly uniform.
    z : array_like, shape (N,)
        Signal (any unit).

    Returns
    -------
    float
        Peak frequency (Hz), refined by parabolic interpolation of the log spectrum.
    """
    t = np.asarray(time_s, dtype=float)
    x = np.asarray(z, dtype=float)
    if t.size < 8:
        raise FitError("need at least 8 samples to estimate a frequency")
    dt = float(np.median(np.diff(t)))
    nfft = int(2 ** np.ceil(np.log2(8 * t.size)))
    f, pxx = signal.periodogram(x - np.mean(x), fs=1.0 / dt, nfft=nfft, window="hann")
    k = int(np.argmax(pxx[1:])) + 1
    if 1 <= k < f.size - 1 and np.all(pxx[k - 1 : k + 2] > 0):
        a, b, c = np.log(pxx[k - 1 : k + 2])
        k_off = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
        return float(f[k] + k_off * (f[1] - f[0]))
    return float(f[k])
