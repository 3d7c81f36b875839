"""Steady-state detection, period and frequency, amplitude and offset of oscillations."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError
from .phase import _as_2d, peak_times

__all__ = ["SteadyState", "estimate_period", "steady_state"]


def estimate_period(t: np.ndarray, y: np.ndarray, min_prominence: float = 0.1) -> float:
    """Period (s) of a 1-D oscillation: mean spacing of the later half of its peaks."""
    t, y2 = _as_2d(t, y, "estimate_period")
    tp = peak_times(t, y2[:, 0], min_prominence)
    if tp.size < 2:
        raise AnalysisError(
            f"estimate_period: found {tp.size} peak(s); need at least 2 "
            "(record too short or not oscillating)"
        )
    gaps = np.diff(tp)
    return float(np.mean(gaps[len(gaps) // 2 :]))


@dataclass(frozen=True)
class SteadyState:
    """Steady oscillation of several signals.

    Attributes
    ----------
    converged
        Whether the signals became periodic within ``tol`` before the record's last period.
    t_steady
        First time (s) from which ``|y(t) - y(t - T)| <= tol * range`` holds to the end.
    period, frequency
        Common period (s) and frequency (Hz).
    amplitude, offset
        Half the peak-to-peak and the mid-range over the last period, per signal (units of y).
    tol
        Relative tolerance used.
    """

    converged: bool
    t_steady: float
    period: float
    frequency: float
    amplitude: np.ndarray
    offset: np.ndarray
    tol: float
    t: np.ndarray
    y: np.ndarray

    def plot(self, ax=None):
        """Signals with the steady-state onset marked."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(8, 3))
        ax.plot(self.t, self.y, lw=0.9)
        if self.converged:
            ax.axvline(self.t_steady, color="k", ls="--", lw=0.8, label="steady")
            ax.legend(fontsize="small")
        ax.set_xlabel("time (s)")
        ax.set_title(f"period {self.period:.4g} s, frequency {self.frequency:.4g} Hz")
        return ax.figure


def steady_state(
    t: np.ndarray, y: np.ndarray, period: float | None = None, tol: float = 1e-3
) -> SteadyState:
    """Detect when signals become periodic and measure their period, amplitude and offset.

    Parameters
    ----------
    t
        Uniformly sampled times (s).
    y
        Signals, shape ``(n_t,)`` or ``(n_t, n)``.
    period
        Known period (s); estimated from the most oscillating signal when ``None``.
    tol
        Relative tolerance on ``|y(t) - y(t - T)|`` (fraction of each signal's range).
    """
    t, y = _as_2d(t, y, "steady_state")
    dt = float(np.mean(np.diff(t)))
    if period is None:
        k = int(np.argmax(np.ptp(y, axis=0)))
        period = estimate_period(t, y[:, k])
    lag = int(round(period / dt))
    if lag < 2 or lag >= len(t) - 1:
        raise AnalysisError(
            f"steady_state: period {period} s is not resolvable in a record of "
            f"{t[-1] - t[0]:.3g} s sampled every {dt:.3g} s"
        )
    span = np.maximum(np.ptp(y[-lag:], axis=0), 1e-12)
    dev = np.max(np.abs(y[lag:] - y[:-lag]) / span, axis=1)
    bad = np.flatnonzero(dev > tol)
    last = y[-lag - 1 :]
    amp = (last.max(axis=0) - last.min(axis=0)) / 2
    off = (last.max(axis=0) + last.min(axis=0)) / 2
    converged = bool(bad.size == 0 or bad[-1] + lag + 1 < len(t) - lag)
    t_steady = float(t[bad[-1] + lag + 1]) if bad.size else float(t[0])
    if not converged:
        t_steady = float("inf")
    return SteadyState(converged, t_steady, float(period), 1.0 / period, amp, off, tol, t, y)
