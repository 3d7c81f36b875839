"""Task metrics observed by the master: distance, speed, heading, falls, phase-lag error.

The physics (components, links) and the task (what a run is judged by) are apart, in the
spirit of dm_control's Physics/Task split: a metric names the outputs it reads, the
:class:`~cosim.master.Master` hands them to it at time 0 and after every master event in which
one of their components stepped, and :meth:`Metric.value` gives the figure. The same objects
serve the run summary (:mod:`cosim.experiment`), evolution and online search
(:mod:`cosim.learning`) and the studies, so every driver measures a crawl the same way::

    m.add_metric("distance", Distance("plant.position"))
    m.run(10.0)
    m.metric("distance").value()       # m, planar, from the start to the end

A window of a longer run (online search): :meth:`Master.restart_metric` resets a metric and
observes the current outputs as its new start.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np

__all__ = ["Distance", "Falls", "Heading", "Metric", "PhaseLagError", "Speed"]


@runtime_checkable
class Metric(Protocol):
    """What the master needs of a metric.

    Attributes
    ----------
    addresses
        Outputs (``"comp.port"``) the metric reads.
    """

    addresses: tuple[str, ...]

    def reset(self) -> None:
        """Forget every observation (the master calls it when it initialises)."""

    def observe(self, t: float, outputs: Mapping[str, np.ndarray]) -> None:
        """Take the outputs valid at time ``t`` (s); arrays are live views, copy to keep."""

    def value(self) -> Any:
        """The figure from the observations since the last reset."""


class _Planar:
    """First and last planar position of a marker (m) and their times (s)."""

    def __init__(self, address: str) -> None:
        self.addresses = (address,)
        self.reset()

    def reset(self) -> None:
        """Forget every observation."""
        self.t0 = self.t1 = math.nan
        self.p0: np.ndarray | None = None
        self.p1: np.ndarray | None = None

    def observe(self, t: float, outputs: Mapping[str, np.ndarray]) -> None:
        """Take the outputs valid at ``t`` (s)."""
        p = outputs[self.addresses[0]]
        if self.p0 is None:
            self.t0, self.p0 = t, p.copy()
        self.t1, self.p1 = t, p.copy()

    @property
    def displacement(self) -> np.ndarray:
        """Last minus first position (m, as many values as the output has)."""
        if self.p0 is None:
            return np.zeros(2)
        return self.p1 - self.p0

    def _distance(self) -> float:
        d = self.displacement
        return float(np.hypot(d[0], d[1]))


class Distance(_Planar):
    """Planar distance (m) between the first and the last observed marker position.

    Parameters
    ----------
    address
        Position output (m, at least x and y), e.g. ``"plant.position"``.
    """

    def value(self) -> float:
        """Distance (m), in any direction on the floor."""
        return self._distance()


class Speed(_Planar):
    """Mean planar speed (m/s): :class:`Distance` over the time between its observations."""

    def value(self) -> float:
        """Speed (m/s); 0 before two observations."""
        dt = self.t1 - self.t0
        return self._distance() / dt if dt > 0 else 0.0


class Heading:
    """Heading (rad) at the last observation.

    Parameters
    ----------
    address
        Heading output (rad, yaw relative to the start), e.g. ``"plant.heading"``.
    """

    def __init__(self, address: str) -> None:
        self.addresses = (address,)
        self.reset()

    def reset(self) -> None:
        """Forget every observation."""
        self._last = math.nan

    def observe(self, t: float, outputs: Mapping[str, np.ndarray]) -> None:
        """Take the outputs valid at ``t`` (s)."""
        self._last = float(outputs[self.addresses[0]][0])

    def value(self) -> float:
        """Last heading (rad); NaN before any observation."""
        return self._last


class Falls:
    """Falls: how often the body went from upright to flipped.

    Parameters
    ----------
    address
        Upright output (1 upright, 0 flipped), e.g. ``"plant.upright"``.
    """

    def __init__(self, address: str) -> None:
        self.addresses = (address,)
        self.reset()

    def reset(self) -> None:
        """Forget every observation."""
        self.count = 0
        self.upright = True

    def observe(self, t: float, outputs: Mapping[str, np.ndarray]) -> None:
        """Take the outputs valid at ``t`` (s)."""
        up = bool(outputs[self.addresses[0]][0] > 0.5)
        if self.upright and not up:
            self.count += 1
        self.upright = up

    def value(self) -> int:
        """Number of falls since the reset (0: never flipped)."""
        return self.count


class PhaseLagError:
    """Phase-lag errors (rad) of coupled oscillators against their desired lags.

    Observes every module's ``(phi, r)`` output and, on :meth:`value`, takes the phases from
    the states (:func:`oscillators.analysis.phases_from_states`), the pair differences over
    the last half of the record (:func:`oscillators.analysis.phase_differences`) and their
    deviation from the desired lags.

    Parameters
    ----------
    addresses
        One ``"<module>.pr"`` output per oscillator, in node order.
    pairs
        Coupled ``(i, j)`` index pairs into ``addresses``.
    desired
        Desired ``phi_j - phi_i`` per pair (rad).
    """

    def __init__(
        self,
        addresses: Sequence[str],
        pairs: Sequence[tuple[int, int]],
        desired: Sequence[float],
    ) -> None:
        self.addresses = tuple(addresses)
        self.pairs = [tuple(p) for p in pairs]
        self.desired = np.asarray(desired, dtype=float)
        self.reset()

    def reset(self) -> None:
        """Forget every observation."""
        self._t: list[float] = []
        self._phi: list[list[float]] = []

    def observe(self, t: float, outputs: Mapping[str, np.ndarray]) -> None:
        """Take the outputs valid at ``t`` (s)."""
        self._t.append(t)
        self._phi.append([float(outputs[a][0]) for a in self.addresses])

    def value(self) -> dict:
        """Phase-lag errors over the last half of the record (rad).

        Returns
        -------
        dict
            ``window_s``; ``mean_abs_error_rad``, ``max_abs_error_rad`` over the window's
            samples and pairs; ``per_pair_mean_error_rad`` (|circular-mean error|) and
            ``per_pair_sd_rad`` (circular SD of each lag).
        """
        from oscillators.analysis import phase_differences, phases_from_states

        t = np.asarray(self._t)
        phi = np.asarray(self._phi)
        lock = phase_differences(phases_from_states(t, phi), self.pairs, self.desired)
        sel = (t >= lock.window[0]) & (t <= lock.window[1])
        dev = np.abs(np.angle(np.exp(1j * (lock.differences[sel] - self.desired))))
        return {
            "window_s": list(lock.window),
            "mean_abs_error_rad": float(dev.mean()),
            "max_abs_error_rad": float(dev.max()),
            "per_pair_mean_error_rad": np.abs(lock.error).tolist(),
            "per_pair_sd_rad": lock.circular_sd.tolist(),
        }
