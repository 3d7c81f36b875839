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

__all__ = [
    "Distance",
    "Falls",
    "Heading",
    "Metric",
    "Track",
    "PhaseLagError",
    "Speed",
    "joint_phases",
]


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
    """First and last planar position of a marker (m) and their times (s).

    The last position is the observed output itself (a live view: every step of its
    component is observed), copied only when asked for.
    """

    def __init__(self, address: str) -> None:
        self.addresses = (address,)
        self.reset()

    def reset(self) -> None:
        """Forget every observation."""
        self.t0 = self.t1 = math.nan
        self.p0: np.ndarray | None = None
        self._last: np.ndarray | None = None

    def observe(self, t: float, outputs: Mapping[str, np.ndarray]) -> None:
        """Take the outputs valid at ``t`` (s)."""
        if self.p0 is None:
            self.p0 = outputs[self.addresses[0]].copy()
            self.t0 = t
            self._last = outputs[self.addresses[0]]
        self.t1 = t

    @property
    def p1(self) -> np.ndarray | None:
        """Last observed position (m)."""
        return None if self._last is None else self._last.copy()

    @property
    def displacement(self) -> np.ndarray:
        """Last minus first position (m, as many values as the output has)."""
        if self.p0 is None:
            return np.zeros(2)
        return self._last - self.p0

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
        up = float(outputs[self.addresses[0]][0]) > 0.5
        if self.upright and not up:
            self.count += 1
        self.upright = up

    def value(self) -> int:
        """Number of falls since the reset (0: never flipped)."""
        return self.count


class Track:
    """Track of the marker: net displacement, path length, lateral and heading drift.

    Keeps every observed position and heading; :meth:`value` is
    :func:`cosim.trajectory.path_metrics` of them (see there for the definitions).

    Parameters
    ----------
    position, heading
        Position output (m, at least x and y) and heading output (rad), e.g.
        ``"plant.position"`` and ``"plant.heading"``.
    """

    def __init__(self, position: str, heading: str) -> None:
        self.addresses = (position, heading)
        self.reset()

    def reset(self) -> None:
        """Forget every observation."""
        self._t: list[float] = []
        self._xy: list[tuple[float, float]] = []
        self._psi: list[float] = []

    def observe(self, t: float, outputs: Mapping[str, np.ndarray]) -> None:
        """Take the outputs valid at ``t`` (s)."""
        p = outputs[self.addresses[0]]
        self._t.append(t)
        self._xy.append((p.item(0), p.item(1)))
        self._psi.append(outputs[self.addresses[1]].item(0))

    def value(self) -> dict:
        """:class:`cosim.trajectory.PathMetrics` as a dict (m, rad, cm/s)."""
        from .trajectory import path_metrics

        if len(self._t) < 2:
            return {}
        t, xy, psi = (np.asarray(v) for v in (self._t, self._xy, self._psi))
        return path_metrics(t, xy, psi).as_dict()


def joint_phases(t: np.ndarray, q: np.ndarray):
    """Phases of measured joint angles from their peaks, trimmed to where all are defined.

    Parameters
    ----------
    t
        Times (s), shape ``(n,)``.
    q
        Joint angles (rad), shape ``(n, joints)``.

    Returns
    -------
    oscillators.analysis.PhaseData
    """
    from oscillators.analysis import PhaseData, phases_from_events

    ph = phases_from_events(t, q)
    ok = np.all(np.isfinite(ph.phase), axis=1)
    return PhaseData(t[ok], ph.phase[ok], "events")


class PhaseLagError:
    """Phase-lag errors (rad) of coupled oscillators against their desired lags.

    With ``phases="states"`` it observes every module's ``(phi, r)`` output and takes the
    phases from the states (:func:`oscillators.analysis.phases_from_states`); with
    ``phases="events"`` the outputs are joint angles (every column of every address) and the
    phases come from their peaks (:func:`joint_phases`). On :meth:`value` the pair
    differences over the window (:func:`oscillators.analysis.phase_differences`) are compared
    with the desired lags.

    Parameters
    ----------
    addresses
        ``"<module>.pr"`` outputs, one per oscillator in node order (``"states"``), or
        joint-angle outputs such as ``"plant.q"`` (``"events"``).
    pairs
        Coupled ``(i, j)`` index pairs into the oscillators.
    desired
        Desired ``phi_j - phi_i`` per pair (rad).
    window_s
        Statistics over the last ``window_s`` s of the record; ``None``: its last half.
    phases
        ``"states"`` or ``"events"``.
    """

    def __init__(
        self,
        addresses: Sequence[str],
        pairs: Sequence[tuple[int, int]],
        desired: Sequence[float],
        window_s: float | None = None,
        phases: str = "states",
    ) -> None:
        if phases not in ("states", "events"):
            raise ValueError(f"PhaseLagError.phases must be 'states' or 'events', got {phases!r}")
        self.addresses = tuple(addresses)
        self.pairs = [tuple(p) for p in pairs]
        self.desired = np.asarray(desired, dtype=float)
        self.window_s = window_s
        self.phases = phases
        self.reset()

    def reset(self) -> None:
        """Forget every observation."""
        self._t: list[float] = []
        self._phi: list = []
        self._outputs: Mapping[str, np.ndarray] | None = None
        self._views: list[np.ndarray] = []

    def observe(self, t: float, outputs: Mapping[str, np.ndarray]) -> None:
        """Take the outputs valid at ``t`` (s)."""
        if outputs is not self._outputs:  # the master passes the same live views each time
            self._outputs, self._views = outputs, [outputs[a] for a in self.addresses]
        self._t.append(t)
        if self.phases == "states":
            self._phi.append([v.item(0) for v in self._views])
        else:
            self._phi.append(np.concatenate(self._views))

    def value(self) -> dict:
        """Phase-lag errors over the window (rad).

        Returns
        -------
        dict
            ``window_s``; ``mean_abs_error_rad``, ``max_abs_error_rad`` over the window's
            samples and pairs; ``per_pair_mean_error_rad`` (|circular-mean error|),
            ``per_pair_sd_rad`` (circular SD of each lag) and ``per_pair_lag_rad`` (circular
            mean of each lag).
        """
        from oscillators.analysis import locked_pattern, phase_differences, phases_from_states

        t = np.asarray(self._t)
        phi = np.asarray(self._phi)
        ph = phases_from_states(t, phi) if self.phases == "states" else joint_phases(t, phi)
        window = None if self.window_s is None else (ph.t[-1] - self.window_s, ph.t[-1])
        lock = phase_differences(ph, self.pairs, self.desired, window)
        sel = (ph.t >= lock.window[0]) & (ph.t <= lock.window[1])
        dev = np.abs(np.angle(np.exp(1j * (lock.differences[sel] - self.desired))))
        return {
            "window_s": [float(w) for w in lock.window],
            "mean_abs_error_rad": float(dev.mean()),
            "max_abs_error_rad": float(dev.max()),
            "per_pair_mean_error_rad": np.abs(lock.error).tolist(),
            "per_pair_sd_rad": lock.circular_sd.tolist(),
            "per_pair_lag_rad": lock.mean.tolist(),
            "pattern": {**(pattern := locked_pattern(lock)).as_dict(),
                        "description": pattern.describe()},
        }
