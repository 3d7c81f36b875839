"""Phases of oscillations: from oscillator states, from event (peak) times, or by Hilbert transform.

Phase definitions (each result records which one was used in ``method``):

``"state"``
    The oscillator's own phase variable ``phi_i`` (rad), unwrapped. Exact for a CPG.
``"events"``
    From a measured trajectory: phase 0 (mod 2 pi) at each local maximum (peak times refined
    by parabolic interpolation), linear in time between consecutive peaks. For
    ``theta = X + R cos(phi)`` this equals ``phi`` at the peaks. Defined only between the
    first and last peak (NaN elsewhere).
``"hilbert"``
    Angle of the analytic signal of the de-meaned trajectory. Guarded: needs at least three
    cycles, a positive instantaneous frequency, and an envelope that never drops below a
    quarter of its median (otherwise the phase is meaningless and :class:`AnalysisError` is
    raised). The first and last 10 % are set to NaN (edge effects).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import find_peaks, hilbert

from ..errors import AnalysisError

__all__ = [
    "PhaseData",
    "circular_mean",
    "circular_sd",
    "peak_times",
    "phases_from_events",
    "phases_from_hilbert",
    "phases_from_states",
    "wrap",
]

PHASE_METHODS = ("state", "events", "hilbert")


def wrap(a: np.ndarray | float) -> np.ndarray:
    """Wrap angles to [-pi, pi) (rad)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def circular_mean(a: np.ndarray, axis: int = 0) -> np.ndarray:
    """Circular mean of angles (rad) along ``axis``, ignoring NaN."""
    z = np.nanmean(np.exp(1j * np.asarray(a)), axis=axis)
    return np.angle(z)


def circular_sd(a: np.ndarray, axis: int = 0) -> np.ndarray:
    """Circular standard deviation ``sqrt(-2 ln R)`` (rad), ``R`` the mean resultant length."""
    r = np.abs(np.nanmean(np.exp(1j * np.asarray(a)), axis=axis))
    return np.sqrt(-2.0 * np.log(np.clip(r, 1e-300, 1.0)))


@dataclass(frozen=True)
class PhaseData:
    """Unwrapped phases of several oscillators.

    Attributes
    ----------
    t
        Times (s), shape ``(n_t,)``.
    phase
        Unwrapped phases (rad), shape ``(n_t, n)``; NaN where undefined.
    method
        ``"state"``, ``"events"`` or ``"hilbert"`` (see the module docstring).
    """

    t: np.ndarray
    phase: np.ndarray
    method: str

    def __post_init__(self) -> None:
        if self.method not in PHASE_METHODS:
            raise AnalysisError(f"phase method must be one of {PHASE_METHODS}, got {self.method}")
        if self.phase.ndim != 2 or self.phase.shape[0] != self.t.shape[0]:
            raise AnalysisError(
                f"phase must have shape (n_t, n) with n_t = {self.t.shape[0]}, "
                f"got {self.phase.shape}"
            )

    @property
    def n(self) -> int:
        """Number of oscillators."""
        return self.phase.shape[1]

    def plot(self, ax=None):
        """Wrapped phases over time."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(8, 3))
        ax.plot(self.t, wrap(self.phase), ".", ms=1)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"phase (rad, {self.method})")
        return ax.figure


def _as_2d(t: np.ndarray, y: np.ndarray, where: str) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if y.ndim == 1:
        y = y[:, None]
    if t.ndim != 1 or y.shape[0] != t.shape[0]:
        raise AnalysisError(
            f"{where}: t must be 1-D and y of shape (len(t), n); got t {t.shape}, y {y.shape}"
        )
    if t.size < 3 or np.any(np.diff(t) <= 0):
        raise AnalysisError(f"{where}: t must hold at least 3 strictly increasing times")
    if not np.all(np.isfinite(y)):
        raise AnalysisError(f"{where}: y has non-finite values")
    return t, y


def phases_from_states(t: np.ndarray, phi: np.ndarray) -> PhaseData:
    """Phases straight from the oscillators' ``phi`` states (rad), unwrapped."""
    t, phi = _as_2d(t, phi, "phases_from_states")
    return PhaseData(t, np.unwrap(phi, axis=0), "state")


def peak_times(t: np.ndarray, y: np.ndarray, min_prominence: float = 0.1) -> np.ndarray:
    """Times (s) of the local maxima of a 1-D signal, refined by parabolic interpolation.

    Peaks must stand out by at least ``min_prominence`` times the signal's range and lie above
    its mean: a ripple near a trough (a joint whose servo is stopped by the ground for part of
    the cycle) is not a cycle's peak, and counting it would double the phase's rate there.
    """
    span = float(np.ptp(y))
    if span == 0:
        return np.empty(0)
    idx, _ = find_peaks(y, prominence=min_prominence * span, height=float(np.mean(y)))
    idx = idx[(idx > 0) & (idx < len(y) - 1)]
    a, b, c = y[idx - 1], y[idx], y[idx + 1]
    denom = a - 2 * b + c
    shift = np.where(denom != 0, 0.5 * (a - c) / np.where(denom != 0, denom, 1), 0.0)
    dt = np.interp(idx + shift, np.arange(len(t)), t) - t[idx]
    return t[idx] + dt


def phases_from_events(t: np.ndarray, y: np.ndarray, min_prominence: float = 0.1) -> PhaseData:
    """Phases from peak times: 0 mod 2 pi at every peak, linear in between (rad)."""
    t, y = _as_2d(t, y, "phases_from_events")
    out = np.full(y.shape, np.nan)
    for k in range(y.shape[1]):
        tp = peak_times(t, y[:, k], min_prominence)
        if tp.size < 2:
            raise AnalysisError(
                f"phases_from_events: signal {k} has {tp.size} peak(s); need at least 2 "
                "(is it oscillating? is the record longer than a period?)"
            )
        inside = (t >= tp[0]) & (t <= tp[-1])
        out[inside, k] = 2 * np.pi * np.interp(t[inside], tp, np.arange(tp.size))
    return PhaseData(t, out, "events")


def phases_from_hilbert(t: np.ndarray, y: np.ndarray, edge: float = 0.1) -> PhaseData:
    """Phases as the angle of the analytic signal, with guards (see module docstring)."""
    t, y = _as_2d(t, y, "phases_from_hilbert")
    if np.ptp(np.diff(t)) > 1e-9 * np.mean(np.diff(t)):
        raise AnalysisError("phases_from_hilbert: needs uniformly sampled times")
    z = hilbert(y - y.mean(axis=0), axis=0)
    env = np.abs(z)
    phase = np.unwrap(np.angle(z), axis=0)
    n_edge = int(edge * len(t))
    core = slice(n_edge, len(t) - n_edge)
    for k in range(y.shape[1]):
        cycles = (phase[core, k][-1] - phase[core, k][0]) / (2 * np.pi)
        if cycles < 3:
            raise AnalysisError(
                f"phases_from_hilbert: signal {k} spans {cycles:.1f} cycles; need >= 3"
            )
        med = np.median(env[core, k])
        if np.min(env[core, k]) < 0.25 * med:
            raise AnalysisError(
                f"phases_from_hilbert: the envelope of signal {k} drops below a quarter of its "
                "median (not a narrow-band oscillation); use method 'events' instead"
            )
        if np.any(np.diff(phase[core, k]) < 0):
            raise AnalysisError(
                f"phases_from_hilbert: signal {k} has a negative instantaneous frequency; "
                "use method 'events' instead"
            )
    phase[:n_edge] = np.nan
    phase[len(t) - n_edge :] = np.nan
    return PhaseData(t, phase, "hilbert")
