"""Noise tuning by maximum innovation likelihood, and frequency estimation of a trace."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from identification.errors import FitError
from identification.kalman.filter import default_initial_state
from identification.kalman.process_models import ProcessModel


def _log_likelihoods(
    model: ProcessModel,
    z: NDArray[np.float64],
    q: NDArray[np.float64],
    r_scale: NDArray[np.float64],
    r_base: Callable[[NDArray[np.float64]], NDArray[np.float64]],
) -> NDArray[np.float64]:
    """Innovation log-likelihoods of ``B`` filters run side by side on the same data.

    Candidate ``b`` has process noise covariance ``q[b]`` (n, n) and measurement variance
    ``r_scale[b] * r_base(position)``; ``r_base`` maps an array of ``B`` positions (deg) to their
    variances (deg^2). One pass over the data serves all candidates, so a grid of noise levels
    costs about as much as a single filter run. Same recursion, prior and Joseph-form update as
    :func:`run_filter`. Non-finite or non-positive ``S`` gives ``-inf`` for that candidate.
    """
    batch, n = r_scale.size, model.dim_x
    f, c0 = model.F, float(model.equilibrium[0])
    finite = z[np.isfinite(z)]
    first = np.full(batch, finite[0] if finite.size else 0.0)
    r0 = r_scale * r_base(first)
    x1, p1 = default_initial_state(model, z, 1.0)
    x = np.tile(x1 - model.equilibrium, (batch, 1))
    p = np.tile(p1, (batch, 1, 1))
    p[:, 0, 0] = r0  # default_initial_state: position variance = R at the first measurement
    total = np.zeros(batch)
    measured = np.isfinite(z).tolist()
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for k in range(z.size):
            if k:
                # x = F x ;  P = F P F' + Q  (as two plain matrix products over the stacked rows:
                # P F', then F (P F') = ((P F')' F')' -- P F' transposed is F P by symmetry)
                x = x @ f.T
                pf = (p.reshape(-1, n) @ f.T).reshape(batch, n, n)
                p = (pf.transpose(0, 2, 1).reshape(-1, n) @ f.T).reshape(batch, n, n) + q
            if not measured[k]:
                continue
            rk = r_scale * r_base(x[:, 0] + c0)
            s = p[:, 0, 0] + rk
            y = z[k] - c0 - x[:, 0]
            gain = p[:, :, 0] / s[:, None]
            x = x + gain * y[:, None]
            # Joseph form with H = e0: M = (I - K H) P, P = M (I - K H)' + K R K'
            m = p - gain[:, :, None] * p[:, None, 0, :]
            kr = gain * rk[:, None]
            p = m - m[:, :, :1] * gain[:, None, :] + kr[:, :, None] * gain[:, None, :]
            total -= 0.5 * (np.log(2.0 * np.pi * s) + y * y / s)
    return np.where(np.isfinite(total), total, -np.inf)


def innovation_log_likelihood(
    model: ProcessModel,
    z: ArrayLike,
    r: float | Callable[[float], float],
) -> float:
    """Innovation log-likelihood of a filter run (the tuning loop, one candidate).

    Same recursion, prior and Joseph-form update as :func:`run_filter` (tested to agree with
    its filterpy-based ``log_likelihood``), without storing the history.

    Parameters
    ----------
    model : ProcessModel
        Process model.
    z : array_like, shape (N,)
        Measured positions (deg); NaN = missing.
    r : float or callable
        Measurement variance (deg^2) or ``r(position_deg)`` (called with a float).

    Returns
    -------
    float
        ``sum_k -0.5 (log(2 pi S_k) + y_k^2 / S_k)``.
    """
    z = np.asarray(z, dtype=float).ravel()
    if callable(r):

        def r_base(pos: NDArray) -> NDArray:
            return np.array([float(np.asarray(r(float(pos[0]))))])
    else:
        value = float(r)

        def r_base(pos: NDArray) -> NDArray:
            return np.full(pos.shape, value)

    return float(_log_likelihoods(model, z, model.Q[None], np.ones(1), r_base)[0])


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
        The best likelihood is finite.
    message : str
        Search summary.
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
        Model whose ``qc`` is tuned (its own value is not used).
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
    z = np.asarray(z, dtype=float).ravel()
    if np.isfinite(z).sum() < 10:
        raise FitError("need at least 10 finite measurements to tune the noise")
    lo, hi = (float(b) for b in bounds_log10)
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
        raise FitError(f"bounds_log10 must be finite and increasing, got {bounds_log10}")
    if callable(r_base):

        def r_vec(pos: NDArray) -> NDArray:
            return np.broadcast_to(np.asarray(r_base(pos), dtype=float), pos.shape)
    else:
        value = float(r_base)
        if not value > 0:
            raise FitError(f"measurement variance r_base must be > 0, got {value}")

        def r_vec(pos: NDArray) -> NDArray:
            return np.full(pos.shape, value)

    # Q is linear in qc (Van Loan integrates G Qc G'): Q(qc) = Q(0) + qc (Q(1) - Q(0))
    q_zero = model.with_noise(0.0).Q
    q_unit = model.with_noise(1.0).Q - q_zero

    def evaluate(theta: NDArray) -> NDArray:
        q = q_zero + (10.0 ** theta[:, 0])[:, None, None] * q_unit
        return _log_likelihoods(model, z, q, 10.0 ** theta[:, 1], r_vec)

    def grid(centre: NDArray, step: float, half: int) -> NDArray:
        axes = [np.unique(np.clip(c + step * np.arange(-half, half + 1), lo, hi)) for c in centre]
        if not tune_r:
            axes[1] = np.zeros(1)
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)

    # Coarse 1-decade grid over the whole box, then zoom in 4x around the best point until the
    # step is ~0.001 decade (0.25 % on the factors). All points of a grid share one filter pass.
    step = 1.0
    decades = np.unique(np.append(np.arange(lo, hi, step), hi))
    axes = (decades, decades if tune_r else np.zeros(1))
    thetas = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 2)
    values = evaluate(thetas)
    best, best_value = thetas[int(np.argmax(values))], float(np.max(values))
    while step > 2e-3 and np.isfinite(best_value):
        step /= 4.0
        thetas = grid(best, step, 4)
        values = evaluate(thetas)
        if float(np.max(values)) >= best_value:
            best, best_value = thetas[int(np.argmax(values))], float(np.max(values))
    qc = float(10.0 ** best[0])
    scale = float(10.0 ** best[1])
    searched = best if tune_r else best[:1]
    at_bound = bool(np.any(np.isclose(searched, lo) | np.isclose(searched, hi)))
    success = bool(np.isfinite(best_value))
    message = (
        f"grid search converged to {step:.1e} decade"
        if success
        else "no noise level gave a finite likelihood"
    )
    return TuningResult(model.with_noise(qc), qc, scale, best_value, success, message, at_bound)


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
    from scipy import signal  # imported on use: scipy.signal is slow to import

    dt = float(np.median(np.diff(t)))
    nfft = int(2 ** np.ceil(np.log2(8 * t.size)))
    f, pxx = signal.periodogram(x - np.mean(x), fs=1.0 / dt, nfft=nfft, window="hann")
    k = int(np.argmax(pxx[1:])) + 1
    if 1 <= k < f.size - 1 and np.all(pxx[k - 1 : k + 2] > 0):
        a, b, c = np.log(pxx[k - 1 : k + 2])
        k_off = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
        return float(f[k] + k_off * (f[1] - f[0]))
    return float(f[k])
