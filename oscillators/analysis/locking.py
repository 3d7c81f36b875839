"""Phase locking: phase differences with circular statistics, Kuramoto order, convergence time."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError
from .phase import PhaseData, circular_mean, circular_sd, wrap

__all__ = [
    "Convergence",
    "PhaseLocking",
    "cycles_to_converge",
    "kuramoto_order",
    "phase_differences",
]


@dataclass(frozen=True)
class PhaseLocking:
    """Phase differences ``phi_j - phi_i`` for pairs ``(i, j)`` of oscillators.

    Attributes
    ----------
    pairs
        Index pairs ``(i, j)``.
    t
        Times (s).
    differences
        Wrapped ``phi_j - phi_i`` (rad), shape ``(n_t, n_pairs)``.
    mean, circular_sd
        Circular mean and SD (rad) over the analysis window.
    desired
        Desired differences (rad) or ``None``.
    error
        ``wrap(mean - desired)`` (rad) or ``None``.
    window
        ``(t_start, t_end)`` (s) of the statistics.
    method
        How the phases were obtained (``PhaseData.method``).
    """

    pairs: tuple[tuple[int, int], ...]
    t: np.ndarray
    differences: np.ndarray
    mean: np.ndarray
    circular_sd: np.ndarray
    desired: np.ndarray | None
    error: np.ndarray | None
    window: tuple[float, float]
    method: str

    def plot(self, ax=None):
        """Plot the differences over time (and the desired values dashed)."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(8, 3))
        for k, (i, j) in enumerate(self.pairs):
            (line,) = ax.plot(self.t, self.differences[:, k], label=f"phi{j} - phi{i}")
            if self.desired is not None:
                ax.axhline(self.desired[k], color=line.get_color(), ls="--", lw=0.8)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("phase difference (rad)")
        ax.set_ylim(-np.pi, np.pi)
        ax.legend(fontsize="small", ncol=2)
        return ax.figure


def _pairs(n: int, pairs: Sequence[tuple[int, int]] | None) -> tuple[tuple[int, int], ...]:
    if pairs is None:
        pairs = [(k, k + 1) for k in range(n - 1)]
    out = tuple((int(i), int(j)) for i, j in pairs)
    for i, j in out:
        if not (0 <= i < n and 0 <= j < n):
            raise AnalysisError(f"pair ({i}, {j}) is out of range for {n} oscillators")
    return out


def phase_differences(
    phases: PhaseData,
    pairs: Sequence[tuple[int, int]] | None = None,
    desired: Sequence[float] | None = None,
    window: tuple[float, float] | None = None,
) -> PhaseLocking:
    """Phase differences of oscillator pairs with circular mean and SD.

    Parameters
    ----------
    phases
        Phases from :mod:`oscillators.analysis.phase`.
    pairs
        ``(i, j)`` index pairs; default neighbours ``(0, 1), (1, 2), ...``.
    desired
        Desired ``phi_j - phi_i`` per pair (rad), for the error.
    window
        ``(t_start, t_end)`` (s) of the statistics; default the last half of the record.
    """
    pr = _pairs(phases.n, pairs)
    d = wrap(np.stack([phases.phase[:, j] - phases.phase[:, i] for i, j in pr], axis=1))
    t = phases.t
    if window is None:
        window = (float(t[0] + 0.5 * (t[-1] - t[0])), float(t[-1]))
    sel = (t >= window[0]) & (t <= window[1])
    if not np.any(sel & np.all(np.isfinite(d), axis=1)):
        raise AnalysisError(f"no defined phase differences in the window {window} s")
    mean, sd = circular_mean(d[sel], axis=0), circular_sd(d[sel], axis=0)
    des = err = None
    if desired is not None:
        des = np.asarray(desired, dtype=float)
        if des.shape != (len(pr),):
            raise AnalysisError(f"desired needs one value per pair ({len(pr)}), got {des.shape}")
        err = wrap(mean - des)
    return PhaseLocking(pr, t, d, mean, sd, des, err, window, phases.method)


def kuramoto_order(phases: PhaseData, offsets: Sequence[float] | None = None) -> np.ndarray:
    """Kuramoto order parameter ``|mean_k exp(i (phi_k - psi_k))|`` over time (0..1).

    ``offsets`` ``psi_k`` (rad) remove the desired pattern, so a locked travelling wave
    scores 1; without offsets only in-phase synchrony scores 1.
    """
    ph = phases.phase
    if offsets is not None:
        off = np.asarray(offsets, dtype=float)
        if off.shape != (phases.n,):
            raise AnalysisError(f"offsets need shape ({phases.n},), got {off.shape}")
        ph = ph - off
    return np.abs(np.mean(np.exp(1j * ph), axis=1))


@dataclass(frozen=True)
class Convergence:
    """When all phase differences came (and stayed) within ``tol`` of the desired lags.

    Attributes
    ----------
    converged
        ``False`` if the record ends before convergence (then time and cycles are inf).
    time
        Time (s) from the start of the record.
    cycles
        ``time * frequency`` (the paper's Fig. 8 measure).
    tol
        Tolerance (rad); the paper uses 0.1.
    t, max_deviation
        Times (s) and the largest ``|wrap(phase difference - desired)|`` (rad) at each.
    """

    converged: bool
    time: float
    cycles: float
    tol: float
    t: np.ndarray
    max_deviation: np.ndarray

    def plot(self, ax=None):
        """Largest phase-lag deviation over time, log scale, with the tolerance."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 3))
        ax.semilogy(self.t, np.maximum(self.max_deviation, 1e-16))
        ax.axhline(self.tol, color="k", ls="--", lw=0.8, label=f"tol {self.tol:g} rad")
        if self.converged:
            ax.axvline(
                self.t[0] + self.time, color="r", ls=":", lw=0.8, label=f"{self.cycles:.2f} cycles"
            )
        ax.set_xlabel("time (s)")
        ax.set_ylabel("max |lag error| (rad)")
        ax.legend(fontsize="small")
        return ax.figure


def cycles_to_converge(
    phases: PhaseData,
    pairs: Sequence[tuple[int, int]],
    desired: Sequence[float],
    frequency: float,
    tol: float = 0.1,
) -> Convergence:
    """Cycles until every pair is within ``tol`` (rad) of its desired lag for good.

    Parameters
    ----------
    phases
        Phases of the run, starting at the initial condition.
    pairs, desired
        Coupled pairs ``(i, j)`` and the desired ``phi_j - phi_i`` (rad).
    frequency
        Oscillation frequency (Hz), to express the time in cycles.
    tol
        Tolerance (rad).
    """
    if frequency <= 0 or not np.isfinite(frequency):
        raise AnalysisError(f"frequency must be > 0 (Hz), got {frequency}")
    lock = phase_differences(phases, pairs, desired, window=(phases.t[0], phases.t[-1]))
    dev = np.abs(wrap(lock.differences - np.asarray(desired, dtype=float)))
    worst = np.max(dev, axis=1)
    ok = worst < tol
    if not ok[-1]:
        return Convergence(False, np.inf, np.inf, tol, phases.t, worst)
    bad = np.flatnonzero(~ok)
    k = bad[-1] + 1 if bad.size else 0
    time = float(phases.t[k] - phases.t[0])
    return Convergence(True, time, time * frequency, tol, phases.t, worst)
