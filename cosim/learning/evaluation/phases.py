"""Phase differences between the modules of a recorded gait (thesis 3.3.2's stability rule).

Method (a short-time Fourier phase at the gait's frequency): the joint angles after a
settling time are detrended (a straight line removed per joint,
:func:`scipy.signal.detrend`); the gait's frequency ``f0`` is the peak of the joints' summed
power spectrum (zero-padded FFT, DC left out, the peak refined by a parabola through the
log power); a window of one period ``P = round(1 / (f0
dt))`` samples slides over the record in steps of ``P / 8``, and in each window every joint's
phase is the angle of its projection ``sum x(t) exp(-i 2 pi f0 t)``. For every module pair
``(i, j)`` the phase difference ``phi_j - phi_i`` over the windows is summarised by its
circular mean and circular standard deviation ``sqrt(-2 ln R)`` (``R`` the mean resultant
length; 0 for a perfectly locked pair, large when the pair drifts apart). For
``theta_i = X_i + A_i cos(2 pi f0 t + psi_i)`` the mean is ``psi_j - psi_i`` (the CPG's bias
convention ``varphi_ij = phi_j - phi_i``), exact up to the rounding of ``P`` to whole
samples. A joint that hardly moves has no meaningful phase: its amplitude (twice the mean
projection magnitude over a period, rad) is reported so tables can leave it out.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .records import EvaluationError

__all__ = ["phase_statistics"]

#: Window step of the sliding period, as a fraction of the period.
STEP = 1 / 8


def phase_statistics(
    angles: np.ndarray,
    dt: float,
    settle: float,
    modules: Sequence[str],
) -> dict:
    """Circular mean and SD of the phase difference of every module pair.

    Parameters
    ----------
    angles : ndarray
        Joint angles, rad, shape ``(samples, modules)``, sampled every ``dt``; sample ``k``
        at ``t = (k + 1) dt``.
    dt : float
        Sample interval, s.
    settle : float
        Time before the analysis window, s.
    modules : sequence of str
        Module names (columns).

    Returns
    -------
    dict
        ``{"pairs": {"a-b": {"mean_rad", "sd_rad"}}, "amplitude_rad": {module: value},
        "frequency_hz": f0, "window_s": [start, end]}``; ``mean_rad`` in (-pi, pi].

    Raises
    ------
    EvaluationError
        Bad shape, or fewer than two periods of the gait after the settling time.
    """
    from scipy.signal import detrend

    q = np.asarray(angles, dtype=float)
    if q.ndim != 2 or q.shape[1] != len(modules):
        raise EvaluationError(
            f"phase_statistics: angles must be (samples, {len(modules)}), got {q.shape}"
        )
    k0 = max(0, math.ceil(settle / dt - 1e-9) - 1)
    x = q[k0:]
    n = len(x)
    if n < 8:
        raise EvaluationError(
            f"phase_statistics: {n} samples after the settling time {settle} s are too few; "
            "run longer or settle sooner"
        )
    x = detrend(x, axis=0, type="linear")
    pad = 8 * n
    power = (np.abs(np.fft.rfft(x, n=pad, axis=0)) ** 2).sum(axis=1)
    power[: max(1, math.ceil(pad / n))] = 0.0  # DC and anything slower than the window
    k = int(np.argmax(power))
    if 0 < k < len(power) - 1 and np.all(power[k - 1 : k + 2] > 0):  # parabolic peak refinement
        a, b, c = np.log(power[k - 1 : k + 2])
        k += 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c < 0 else 0.0
    f0 = float(k) / (pad * dt)
    period = round(1.0 / (f0 * dt)) if f0 > 0 else n + 1
    if 2 * period > n:
        raise EvaluationError(
            f"phase_statistics: the gait's period ({period * dt:.3g} s) needs at least two "
            f"periods after the settling time; there are {n * dt:.3g} s"
        )
    t = (k0 + 1 + np.arange(n)) * dt
    proj = x * np.exp(-2j * math.pi * f0 * t)[:, None]
    cs = np.vstack([np.zeros((1, len(modules))), np.cumsum(proj, axis=0)])
    starts = np.arange(0, n - period + 1, max(1, int(period * STEP)))
    win = cs[starts + period] - cs[starts]  # (windows, modules)
    phase = np.angle(win)
    pairs = {}
    for i in range(len(modules)):
        for j in range(i + 1, len(modules)):
            z = np.mean(np.exp(1j * (phase[:, j] - phase[:, i])))
            r = min(1.0, max(float(abs(z)), 1e-300))
            pairs[f"{modules[i]}-{modules[j]}"] = {
                "mean_rad": float(np.angle(z)),
                "sd_rad": math.sqrt(-2.0 * math.log(r)),
            }
    amp = 2.0 * np.abs(win).mean(axis=0) / period
    return {
        "pairs": pairs,
        "amplitude_rad": {m: float(a) for m, a in zip(modules, amp, strict=True)},
        "frequency_hz": f0,
        "window_s": [float(t[0]), float(t[-1])],
    }
