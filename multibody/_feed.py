"""How a servo set-point reaches the servo law between two :meth:`RobotSim.set_targets` calls.

A master writes a new set-point every control period (10 ms). Held constant (zero-order hold),
each new value is a step in servo torque that breaks modified Newton's contraction and costs
Jacobians and rejected steps. The other feeds make the commanded angle ``q_c(t)`` continuous
(or nearly so); all of them are evaluated inside the servo's symbolic function (C++) from a few
named ``exu.symbolic.Real`` variables per servo, updated by ``SetValue`` (no rebuild):

* ``"zero_hold"``    ``q_c = q_k`` (version 0.2)
* ``"extrapolate"``  ``q_c = q_k + s_k min(t - t_k, h_k)``, ``s_k`` the slope of the last two
  set-points, ``h_k`` the last set-point period: one period ahead at most, then held; set-points
  further apart than ``hold_after`` are held, not extrapolated
* ``"interpolate"``  ``q_c`` ramps from its value at ``t_k`` to ``q_k`` over one set-point period
  (one period of latency)
* ``"filter"``       ``q_c = q_k + (q_c(t_k) - q_k) exp(-(t - t_k) / tau)``: a first-order lag
  standing for the servo's own electronics

The commanded angle is clipped to the servo's range in every feed (extrapolation included).

A feed built with ``capacity`` > 1 also holds a *block* of up to ``capacity`` set-points
written ahead (:meth:`SetpointFeed.set_block`): one segment of the formula above per
set-point, chosen by time inside the servo function (a balanced tree of comparisons), so one
solver call can cover several set-point periods. The commanded angle is the same, segment
for segment, as that of the same set-points written one period at a time with
:meth:`SetpointFeed.set`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from multibody._exudyn import exu
from multibody.errors import SettingsError

esym = exu.symbolic

#: Feed kinds, in the order the benchmark and the notes list them.
FEED_KINDS = ("zero_hold", "extrapolate", "interpolate", "filter")
#: The default feed (``docs/multibody.md``: why it is a fair model of a hobby servo).
DEFAULT_FEED = "interpolate"


@dataclass(frozen=True)
class FeedSettings:
    """How set-points are fed to the servos between :meth:`RobotSim.set_targets` calls.

    Parameters
    ----------
    kind : str
        One of ``FEED_KINDS`` (see the module text); default ``"interpolate"``.
    hold_after : float
        Set-points further apart than this are held, not extrapolated or ramped over longer,
        s (a quiet master does not drive the servo along a stale slope).
    time_constant : float
        Time constant of the ``"filter"`` feed, s.
    """

    kind: str = DEFAULT_FEED
    hold_after: float = 0.05
    time_constant: float = 0.01

    def check(self) -> None:
        """Raise :class:`SettingsError` naming the offending field."""
        if self.kind not in FEED_KINDS:
            raise SettingsError(
                f"FeedSettings.kind: unknown feed {self.kind!r}; use one of {FEED_KINDS}"
            )
        for name in ("hold_after", "time_constant"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise SettingsError(f"FeedSettings.{name} must be a finite number > 0 s, got {v}")


#: start time of a block segment that is not in use (never reached)
_UNUSED = 1.0e300


class SetpointFeed:
    """The set-point feed of one robot: symbolic variables for the servo law, updated per call.

    Parameters
    ----------
    fs : FeedSettings
        The feed.
    q_lo, q_hi : ndarray
        Servo ranges, rad.
    capacity : int
        Most set-points one :meth:`set_block` may hold (1: one at a time, :meth:`set` only).
    """

    def __init__(
        self, fs: FeedSettings, q_lo: np.ndarray, q_hi: np.ndarray, capacity: int = 1
    ) -> None:
        if not (isinstance(capacity, int) and capacity >= 1):
            raise SettingsError(
                f"set-point block capacity must be an integer >= 1, got {capacity!r}"
            )
        self.fs = fs
        self.q_lo = np.asarray(q_lo, float)
        self.q_hi = np.asarray(q_hi, float)
        self.capacity = capacity
        n = len(self.q_lo)
        # per servo and segment: a (value), b (slope, 1/s, or the filter's initial
        # deviation); per segment, shared by the servos: t0 (s), h (s) and, for j >= 1, its
        # start time (s) for the segment choice (a Python call per variable written: fewer
        # variables make a block's writes cheaper)
        self._vars = [
            [(esym.Real(f"a{i}_{j}", 0.0), esym.Real(f"b{i}_{j}", 0.0)) for j in range(capacity)]
            for i in range(n)
        ]
        self._times = [
            (esym.Real(f"t_{j}", 0.0), esym.Real(f"h_{j}", 0.0)) for j in range(capacity)
        ]
        self._starts = [esym.Real(f"start{j}", _UNUSED) for j in range(capacity)]
        self._block = 1  # segments in use
        self.a = np.zeros(n)
        self.b = np.zeros(n)
        self.t0 = 0.0
        self.h = 0.0
        self._last_q = np.zeros(n)
        self._last_t: float | None = None

    # ------------------------------------------------------------------ symbolic side
    def expression(self, i: int, t):
        """Commanded angle of servo ``i`` at symbolic time ``t`` (rad), clipped to its range."""
        q = self._segments(i, t, 0, self.capacity)
        return esym.min(esym.max(q, float(self.q_lo[i])), float(self.q_hi[i]))

    def _segments(self, i: int, t, lo: int, hi: int):
        """The segment of ``lo..hi-1`` whose start is the last one at or before ``t``."""
        if hi - lo == 1:
            a, b = self._vars[i][lo]
            t0, h = self._times[lo]
            if self.fs.kind == "filter":
                return a + b * esym.exp(-(t - t0) * (1.0 / self.fs.time_constant))
            return a + b * esym.min(esym.max(t - t0, 0.0), h)
        mid = (lo + hi) // 2
        left, right = self._segments(i, t, lo, mid), self._segments(i, t, mid, hi)
        return esym.IfThenElse(t < self._starts[mid], left, right)

    # ------------------------------------------------------------------ numeric side
    def commanded(self, t: float) -> np.ndarray:
        """Commanded angles at time ``t`` (s), rad: what the servo law sees.

        After a block, the last segment's (``t`` at or after its start).
        """
        if self.fs.kind == "filter":
            q = self.a + self.b * math.exp(-(t - self.t0) / self.fs.time_constant)
        else:
            q = self.a + self.b * min(max(t - self.t0, 0.0), self.h)
        return np.clip(q, self.q_lo, self.q_hi)

    def reset(self, q: np.ndarray) -> None:
        """Hold ``q`` (rad) from time 0; no history."""
        self._last_t = None
        self._last_q = np.asarray(q, float).copy()
        self._use(1)
        self._write(0, self._last_q, np.zeros_like(self._last_q), 0.0, 0.0)

    def set(self, q: np.ndarray, t: float) -> None:
        """A new set-point ``q`` (rad, already clipped) written at time ``t`` (s)."""
        self._use(1)
        self._segment(0, q, t)

    def set_block(self, qs: np.ndarray, times) -> None:
        """Set-points ``qs[k]`` (rad, already clipped) taking effect at ``times[k]`` (s).

        ``times`` increase; at most :attr:`capacity` of them. The servos see, segment for
        segment, what :meth:`set` at each time would have given them.
        """
        n = len(times)
        if not 1 <= n <= self.capacity:
            raise SettingsError(f"a set-point block holds 1 to {self.capacity} set-points, got {n}")
        self._use(n)
        for j, (q, t) in enumerate(zip(qs, times, strict=True)):
            if j:
                self._starts[j].SetValue(float(t))
            self._segment(j, np.asarray(q, float), float(t))

    def _use(self, n: int) -> None:
        """Mark segments ``n..`` unused (only those a previous block used)."""
        for j in range(n, self._block):
            self._starts[j].SetValue(_UNUSED)
        self._block = n

    def _segment(self, j: int, q: np.ndarray, t: float) -> None:
        """Segment ``j``: the feed of set-point ``q`` written at ``t`` after the last one."""
        kind = self.fs.kind
        gap = None if self._last_t is None else t - self._last_t
        fresh = gap is not None and 0.0 < gap <= self.fs.hold_after
        if kind == "zero_hold":
            self._write(j, q, np.zeros_like(q), t, 0.0)
        elif kind == "extrapolate":
            slope = (q - self._last_q) / gap if fresh else np.zeros_like(q)
            self._write(j, q, slope, t, gap if fresh else 0.0)
        elif kind == "interpolate":
            start = self.commanded(t)
            period = gap if fresh else self.fs.hold_after
            self._write(j, start, (q - start) / period, t, period)
        else:  # filter
            self._write(j, q, self.commanded(t) - q, t, 0.0)
        self._last_t, self._last_q = t, np.asarray(q, float).copy()

    def _write(self, j: int, a: np.ndarray, b: np.ndarray, t0: float, h: float) -> None:
        self.a, self.b, self.t0, self.h = np.asarray(a, float).copy(), np.asarray(b, float), t0, h
        pairs = zip(self._vars, self.a.tolist(), self.b.tolist(), strict=True)
        for servo, ai, bi in pairs:
            va, vb = servo[j]
            va.SetValue(ai)
            vb.SetValue(bi)
        vt, vh = self._times[j]
        vt.SetValue(t0)
        vh.SetValue(h)
