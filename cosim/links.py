"""Communication links between component ports: period, delay, jitter, loss, outages, policies.

A link samples its source port at its communication instants (every ``period``; ``None``
samples at every event of the master), decides from its own seeded random generator
whether the message is lost (i.i.d. loss, Gilbert-Elliott bursts, scheduled outages) and
otherwise delivers it ``delay`` (+ jitter) later. Messages overtaken by a newer one (possible
with jitter) are dropped as stale. Between messages the receiver sees, by ``policy``
(paper section 5.1.1):

* ``"zero"`` -- each message is presented to exactly one receiver step, zeros otherwise (for
  the CPG's ``(phi_j, r_j)`` this sets ``r_j = 0``: coupling only at message instants);
* ``"hold"`` -- the last delivered message;
* ``"extrapolate"`` -- linear extrapolation from the last two delivered messages to the
  current time (for a phase this advances ``phi_j`` at its measured frequency, about
  ``omega``); with a single message it holds.

Before the first message arrives the receiver sees zeros.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .durations import parse_duration, to_ticks
from .errors import LinkSettingsError, RegistryError
from .registry import Registry

__all__ = ["POLICIES", "GilbertElliott", "Link", "LinkSettings", "LinkStats"]

#: Between-message policies by name: ``policy(link, tick, out)`` writes what the receiver
#: sees at ``tick`` into ``out`` once a message has arrived (``link.last``, ``link.prev`` and
#: their send ticks ``link.last_send``, ``link.prev_send``; ``link.fresh``: the last message
#: has not been presented yet). Before the first message the receiver sees zeros.
POLICIES: Registry[None] = Registry("link policy")


def _zero(link: Link, tick: int, out: np.ndarray) -> None:
    if link.fresh:
        out[:] = link.last
    else:
        out[:] = 0.0


def _hold(link: Link, tick: int, out: np.ndarray) -> None:
    out[:] = link.last


def _extrapolate(link: Link, tick: int, out: np.ndarray) -> None:
    if link.prev_send < 0:
        out[:] = link.last
    else:
        # v(t) = v_last + (v_last - v_prev) (t - t_last) / (t_last - t_prev)
        frac = (tick - link.last_send) / (link.last_send - link.prev_send)
        out[:] = link.last + (link.last - link.prev) * frac


POLICIES.register("zero", _zero)
POLICIES.register("hold", _hold)
POLICIES.register("extrapolate", _extrapolate)


@dataclass(frozen=True)
class GilbertElliott:
    """Two-state bursty loss model, advanced once per message.

    Parameters
    ----------
    p_good_bad
        Probability of going from the good to the bad state per message.
    p_bad_good
        Probability of going back to good per message (mean burst = 1 / p_bad_good messages).
    loss_good, loss_bad
        Loss probability in each state.
    """

    p_good_bad: float
    p_bad_good: float
    loss_good: float = 0.0
    loss_bad: float = 1.0

    def __post_init__(self) -> None:
        for k in ("p_good_bad", "p_bad_good", "loss_good", "loss_bad"):
            v = getattr(self, k)
            if not 0.0 <= v <= 1.0:
                raise LinkSettingsError(f"GilbertElliott.{k} must be in [0, 1], got {v!r}")


@dataclass(frozen=True)
class LinkSettings:
    """How one link communicates (times in seconds).

    Durations are stored as seconds (float): a duration string such as ``"50ms"`` is parsed
    once, here, where the settings are made (the CLI and scenario files parse before).

    Parameters
    ----------
    period
        Communication period (s); ``None`` sends at every master event (a direct link).
    delay
        Fixed transport delay (s).
    jitter
        Extra random delay, uniform over whole ticks in ``[0, jitter]`` (s).
    loss
        I.i.d. probability that a message is lost.
    burst
        Optional Gilbert-Elliott bursty loss (combined with ``loss``: lost if either says so).
    outages
        Scheduled connection losses ``((start, end), ...)`` (s): messages sent in
        ``[start, end)`` are lost.
    policy
        A name of :data:`POLICIES`: ``"zero"``, ``"hold"`` or ``"extrapolate"`` (see the
        module docstring).
    seed
        Seed of this link's generator; ``None`` derives one from the master seed and the
        link's index, so runs are reproducible bit for bit.
    """

    period: float | None = None
    delay: float = 0.0
    jitter: float = 0.0
    loss: float = 0.0
    burst: GilbertElliott | None = None
    outages: tuple[tuple[float, float], ...] = ()
    policy: str = "hold"
    seed: int | None = None

    def __post_init__(self) -> None:
        if self.policy not in POLICIES:
            raise LinkSettingsError(
                f"link policy must be one of {POLICIES.names()}, got {self.policy!r}"
            )
        if not 0.0 <= float(self.loss) <= 1.0:
            raise LinkSettingsError(f"link loss must be a probability in [0, 1], got {self.loss!r}")
        put = object.__setattr__  # frozen: store the parsed seconds once
        if self.period is not None:
            put(self, "period", parse_duration(self.period, "link period"))
            if self.period <= 0:
                raise LinkSettingsError(f"link period must be > 0 s or None, got {self.period!r}")
        put(self, "delay", parse_duration(self.delay, "link delay"))
        put(self, "jitter", parse_duration(self.jitter, "link jitter"))
        outages = []
        for o in self.outages:
            if len(o) != 2:
                raise LinkSettingsError(f"an outage must be (start, end) with end >= start: {o!r}")
            a, b = parse_duration(o[0], "outage start"), parse_duration(o[1], "outage end")
            if b < a:
                raise LinkSettingsError(f"an outage must be (start, end) with end >= start: {o!r}")
            outages.append((a, b))
        put(self, "outages", tuple(outages))

    @property
    def is_direct(self) -> bool:
        """No period, delay, jitter, loss or outage, policy hold: a plain connection."""
        return (
            self.period is None
            and self.delay == 0
            and self.jitter == 0
            and self.loss == 0
            and self.burst is None
            and not self.outages
            and self.policy == "hold"
        )


@dataclass
class LinkStats:
    """Counters of one link (messages)."""

    sent: int = 0
    delivered: int = 0
    lost_random: int = 0
    lost_burst: int = 0
    lost_outage: int = 0
    stale: int = 0
    latency_ticks: int = 0

    @property
    def lost(self) -> int:
        """All lost messages."""
        return self.lost_random + self.lost_burst + self.lost_outage

    def as_dict(self, tick: float) -> dict[str, float]:
        """Counters plus loss ratio and mean latency (s)."""
        d = {k: getattr(self, k) for k in ("sent", "delivered", "stale")}
        d.update(
            lost=self.lost,
            lost_random=self.lost_random,
            lost_burst=self.lost_burst,
            lost_outage=self.lost_outage,
            loss_ratio=self.lost / self.sent if self.sent else 0.0,
            mean_latency_s=self.latency_ticks * tick / self.delivered if self.delivered else 0.0,
        )
        return d


@dataclass
class Link:
    """Run-time link in integer ticks (built by the master from :class:`LinkSettings`)."""

    src: str
    dst: str
    settings: LinkSettings
    tick: float
    size: int
    rng: np.random.Generator
    trace: Callable[[tuple], None] | None = None
    stats: LinkStats = field(default_factory=LinkStats)

    def __post_init__(self) -> None:
        s = self.settings
        t = self.tick
        self.period = None if s.period is None else to_ticks(s.period, t, "period")
        if self.period == 0:
            raise LinkSettingsError(f"link {self.src} -> {self.dst}: period rounds to 0 ticks")
        self.delay = to_ticks(s.delay, t, f"link {self.src}->{self.dst} delay")
        self.jitter = to_ticks(s.jitter, t, f"link {self.src}->{self.dst} jitter")
        self.outages = [(to_ticks(a, t, "outage"), to_ticks(b, t, "outage")) for a, b in s.outages]
        self.direct = s.is_direct
        self.lossless = not self.outages and not s.loss and s.burst is None
        self.policy = s.policy
        try:
            self._present = POLICIES.entry(s.policy)
        except RegistryError as e:
            raise LinkSettingsError(f"link {self.src} -> {self.dst}: {e}") from None
        self.reset()

    def reset(self) -> None:
        """Empty the queue and the received values; counters to 0 (generator untouched)."""
        self.stats = LinkStats()
        self._queue: list[tuple[int, int, int, np.ndarray]] = []
        self._seq = 0
        self._bad = False
        self.last = np.zeros(self.size)
        self.prev = np.zeros(self.size)
        self.last_send = -1
        self.prev_send = -1
        self.fresh = False

    def next_sample(self, tick: int) -> int | None:
        """First communication instant >= ``tick`` (``None``: at every master event)."""
        if self.period is None:
            return None
        return -(-tick // self.period) * self.period

    def sample(self, tick: int, value: np.ndarray) -> None:
        """Send ``value`` (the source output valid at ``tick``) if ``tick`` is an instant."""
        if self.period is not None and tick % self.period:
            return
        st = self.stats
        st.sent += 1
        if self.direct:
            self.last[:] = value
            self.last_send = tick
            st.delivered += 1
            return
        if not self.lossless:
            reason = self._loss(tick)
            if reason:
                if self.trace is not None:
                    self.trace(("lost", tick, self.src, self.dst, reason))
                return
        extra = int(self.rng.integers(0, self.jitter + 1)) if self.jitter else 0
        arrival = tick + self.delay + extra
        heapq.heappush(self._queue, (arrival, tick, self._seq, value.astype(float)))
        self._seq += 1
        if self.trace is not None:
            self.trace(("send", tick, self.src, self.dst, arrival))

    def _loss(self, tick: int) -> str:
        st, s = self.stats, self.settings
        if any(a <= tick < b for a, b in self.outages):
            st.lost_outage += 1
            return "outage"
        lost = ""
        if s.loss and self.rng.random() < s.loss:
            lost = "random"
        if s.burst is not None:
            b = s.burst
            flip = self.rng.random()
            self._bad = (flip >= b.p_bad_good) if self._bad else (flip < b.p_good_bad)
            p = b.loss_bad if self._bad else b.loss_good
            if self.rng.random() < p and not lost:
                lost = "burst"
        if lost == "random":
            st.lost_random += 1
        elif lost == "burst":
            st.lost_burst += 1
        return lost

    def read(self, tick: int, out: np.ndarray) -> None:
        """Write the value the receiver sees at ``tick`` into ``out`` (by the policy)."""
        if self.direct:
            out[:] = self.last
            return
        q = self._queue
        while q and q[0][0] <= tick:
            arrival, send, _, value = heapq.heappop(q)
            if send <= self.last_send:
                self.stats.stale += 1
                continue
            self.prev, self.prev_send = self.last, self.last_send
            self.last, self.last_send = value, send
            self.fresh = True
            self.stats.delivered += 1
            self.stats.latency_ticks += arrival - send
            if self.trace is not None:
                self.trace(("recv", tick, self.src, self.dst, send))
        if self.last_send < 0:  # nothing arrived yet: zeros
            out[:] = self.last
        else:
            self._present(self, tick, out)
        self.fresh = False
