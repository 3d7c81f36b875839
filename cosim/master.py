"""The co-simulation master: integer-tick clock, graph validation, Jacobi/Gauss-Seidel stepping.

Time is an integer number of base ticks (e.g. 1 ms); component steps, link periods, delays
and jitters must be whole numbers of ticks, and float time is always ``tick * base``, never
accumulated. The master jumps from event to event (a component step or a link's
communication instant). At an event tick ``t``:

1. links whose source is not feedthrough (or not due) sample the source output valid at ``t``;
2. due components, in an order where every zero-delay link out of a feedthrough component
   comes before its receiver, read their inputs from their links and step ``t -> t + h``;
   after a feedthrough component steps, its outgoing links sample it;
3. metrics (:mod:`cosim.metrics`) reading a component that stepped observe its outputs.

So with zero delay a receiver sees the sender's state at ``t`` (the explicit, Jacobi coupling
of a monolithic Euler step), and zero-delay cycles through feedthrough components only are
algebraic loops, rejected by :meth:`Master.validate` together with every other problem.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .component import Component
from .durations import parse_duration, to_ticks
from .errors import DurationError, GraphValidationError
from .links import Link, LinkSettings
from .ports import split_address
from .result import CosimResult

if TYPE_CHECKING:
    from .metrics import Metric

__all__ = ["Connection", "Master"]


@dataclass(frozen=True)
class Connection:
    """A requested link from ``src`` (``"comp.port"`` output) to ``dst`` (input)."""

    src: str
    dst: str
    settings: LinkSettings = field(default_factory=LinkSettings)


class Master:
    """Steps components with their own periods and moves values over links.

    Parameters
    ----------
    tick
        Base tick (s, or a duration string such as ``"1ms"``).
    seed
        Master seed; link ``k`` draws from ``SeedSequence(seed, spawn_key=(k,))`` unless its
        settings give a seed.
    trace
        Keep a list of every exchange event (``step``, ``send``, ``recv``, ``lost``).
    allow_unconnected
        Accept inputs without a link (they stay 0); by default they are reported.
    """

    def __init__(
        self,
        tick: float | str = 0.001,
        seed: int = 0,
        trace: bool = False,
        allow_unconnected: bool = False,
    ) -> None:
        self.tick = parse_duration(tick, "tick")
        if self.tick <= 0:
            raise DurationError(f"tick must be > 0 s, got {tick!r}")
        self.seed = int(seed)
        self.trace_enabled = bool(trace)
        self.allow_unconnected = bool(allow_unconnected)
        self.components: dict[str, Component] = {}
        self._duplicates: list[str] = []
        self.connections: list[Connection] = []
        self.recorded: list[str] = []
        self.metrics: dict[str, Metric] = {}
        self._ready = False

    # ------------------------------------------------------------------ building
    def add(self, *components: Component) -> Master:
        """Add components (names must be unique; duplicates are reported by validate)."""
        for c in components:
            if c.name in self.components:
                self._duplicates.append(c.name)
            else:
                self.components[c.name] = c
        self._ready = False
        return self

    def connect(self, src: str, dst: str, settings: LinkSettings | None = None) -> Master:
        """Link output ``src`` (``"comp.port"``) to input ``dst`` with ``settings``."""
        self.connections.append(Connection(src, dst, settings or LinkSettings()))
        self._ready = False
        return self

    def record(self, *addresses: str) -> Master:
        """Record outputs (``"comp.port"``) after every step of their component."""
        self.recorded.extend(addresses)
        self._ready = False
        return self

    def recording_bytes(self, duration: float) -> int:
        """Memory (bytes) the recorded signals of a run of ``duration`` (s) will take.

        Each sample is kept as a small array in a list while running and copied into one array
        at the end: about ``2 x (8 x size + 160)`` bytes per sample.
        """
        total = 0
        for address in self.recorded:
            problems: list[str] = []
            port = self._port(address, "output", "record", problems)
            if port is None:
                continue
            comp = self.components[split_address(address)[0]]
            samples = duration / comp.step + 1
            total += int(2 * samples * (8 * int(np.prod(port.shape)) + 160))
        return total

    def add_metric(self, name: str, metric: Metric) -> Master:
        """Observe ``metric`` at time 0 and after every event in which its components step.

        Parameters
        ----------
        name
            Key of the metric (:meth:`metric`, :meth:`metric_values`).
        metric
            A :class:`cosim.metrics.Metric`; its ``addresses`` are checked by :meth:`validate`.
        """
        if name in self.metrics:
            raise GraphValidationError([f"metric name {name!r} used more than once"])
        self.metrics[name] = metric
        self._ready = False
        return self

    def metric(self, name: str) -> Metric:
        """The metric added as ``name``."""
        try:
            return self.metrics[name]
        except KeyError:
            raise KeyError(f"no metric {name!r} (metrics: {sorted(self.metrics)})") from None

    def metric_values(self) -> dict[str, Any]:
        """``{name: metric.value()}`` of every metric."""
        return {k: m.value() for k, m in self.metrics.items()}

    def restart_metric(self, name: str) -> None:
        """Reset metric ``name`` and observe the current outputs as its new start."""
        if not self._ready:
            self.initialize()
        metric = self.metric(name)
        metric.reset()
        self._observe(self.now * self.tick, metric)

    # ------------------------------------------------------------------ validation
    def validate(self) -> None:
        """Check the whole graph; raise :class:`GraphValidationError` listing every problem."""
        problems = [f"component name {n!r} used more than once" for n in self._duplicates]
        for c in self.components.values():
            try:
                to_ticks(c.step, self.tick, f"step of component {c.name!r}")
            except DurationError as e:
                problems.append(str(e))
        fed: dict[str, str] = {}
        for k, con in enumerate(self.connections):
            where = f"link {k} ({con.src} -> {con.dst})"
            sp = self._port(con.src, "output", where, problems)
            dp = self._port(con.dst, "input", where, problems)
            if con.dst in fed:
                problems.append(f"{where}: input {con.dst!r} is already fed by {fed[con.dst]!r}")
            fed.setdefault(con.dst, con.src)
            if sp is not None and dp is not None:
                if sp.unit != dp.unit:
                    problems.append(
                        f"{where}: unit mismatch, output is {sp.unit!r} but input expects "
                        f"{dp.unit!r}"
                    )
                if sp.shape != dp.shape:
                    problems.append(
                        f"{where}: shape mismatch, output has {sp.shape} values but input "
                        f"expects {dp.shape}"
                    )
            try:
                Link(con.src, con.dst, con.settings, self.tick, 1, np.random.default_rng(0))
            except Exception as e:  # noqa: BLE001 - every link problem is collected
                problems.append(f"{where}: {e}")
        if not self.allow_unconnected:
            for c in self.components.values():
                for name in c.input_ports:
                    if f"{c.name}.{name}" not in fed:
                        problems.append(
                            f"input {c.name}.{name} is not connected (connect it, or create "
                            f"the master with allow_unconnected=True to leave it at 0)"
                        )
        for addr in self.recorded:
            self._port(addr, "output", f"record({addr!r})", problems)
        for name, metric in self.metrics.items():
            for addr in metric.addresses:
                self._port(addr, "output", f"metric {name!r}", problems)
        loop = self._order()[1]
        if loop:
            problems.append(
                "zero-delay algebraic loop through feedthrough components "
                f"{sorted(loop)}: give one of these links a delay >= 1 tick"
            )
        if problems:
            raise GraphValidationError(problems)

    def _port(self, address: str, kind: str, where: str, problems: list[str]):
        try:
            cname, pname = split_address(address)
        except ValueError as e:
            problems.append(f"{where}: {e}")
            return None
        c = self.components.get(cname)
        if c is None:
            problems.append(
                f"{where}: unknown component {cname!r} (known: {sorted(self.components)})"
            )
            return None
        ports = c.output_ports if kind == "output" else c.input_ports
        if pname not in ports:
            problems.append(
                f"{where}: component {cname!r} has no {kind} {pname!r} (its {kind}s: "
                f"{sorted(ports)})"
            )
            return None
        return ports[pname]

    def _order(self) -> tuple[list[str], set[str]]:
        """Topological order over zero-delay links out of feedthrough components."""
        names = list(self.components)
        succ: dict[str, set[str]] = {n: set() for n in names}
        indeg = dict.fromkeys(names, 0)
        for con in self.connections:
            try:
                s, d = split_address(con.src)[0], split_address(con.dst)[0]
                delay = con.settings.delay
            except ValueError:
                continue
            if s not in succ or d not in succ:
                continue
            if self.components[s].feedthrough and delay == 0 and d not in succ[s]:
                succ[s].add(d)
                indeg[d] += 1
        ready = [n for n in names if indeg[n] == 0]
        order: list[str] = []
        while ready:
            n = ready.pop(0)
            order.append(n)
            for m in sorted(succ[n], key=names.index):
                indeg[m] -= 1
                if indeg[m] == 0:
                    ready.append(m)
        rest = set(names) - set(order)
        changed = True
        while changed:  # drop nodes only downstream of a loop: keep the loop members
            sinks = {n for n in rest if not (succ[n] & rest)}
            changed = bool(sinks)
            rest -= sinks
        return order, rest

    # ------------------------------------------------------------------ running
    def initialize(self) -> None:
        """Validate, build links (fresh generators), reset every component; time 0."""
        self.validate()
        self.trace: list[tuple] = []
        rec = self.trace.append if self.trace_enabled else None
        self._links: list[Link] = []
        for k, con in enumerate(self.connections):
            seed = con.settings.seed
            ss = np.random.SeedSequence(self.seed, spawn_key=(k,)) if seed is None else seed
            size = (
                self.components[split_address(con.src)[0]]
                .output_ports[split_address(con.src)[1]]
                .shape
            )
            self._links.append(
                Link(
                    con.src, con.dst, con.settings, self.tick, size, np.random.default_rng(ss), rec
                )
            )
        order = self._order()[0]
        self._comps = [self.components[n] for n in order]
        self._period = {c.name: to_ticks(c.step, self.tick) for c in self._comps}
        self._in: dict[str, list[tuple[Link, np.ndarray]]] = {c.name: [] for c in self._comps}
        self._src: list[tuple[Link, Component, np.ndarray]] = []
        for link in self._links:
            sc, sp = split_address(link.src)
            dc, dp = split_address(link.dst)
            self._in[dc].append((link, self.components[dc].u[dp]))
            self._src.append((link, self.components[sc], self.components[sc].y[sp]))
        for c in self._comps:
            c.reset()
        self._rec: dict[str, list] = {a: [] for a in self.recorded}
        self._rec_by_comp: dict[str, list[tuple[str, np.ndarray]]] = {}
        for a in self.recorded:
            cn, pn = split_address(a)
            self._rec_by_comp.setdefault(cn, []).append((a, self.components[cn].y[pn]))
            self._rec[a].append((0.0, self.components[cn].y[pn].copy()))
        # per metric (by id): the components it reads and live views of its outputs
        self._metric_src: dict[int, tuple[list[Component], dict[str, np.ndarray]]] = {}
        for metric in self.metrics.values():
            metric.reset()
            self._observe(0.0, metric)
        periods = {self._period[c.name] for c in self._comps}
        periods |= {link.period for link in self._links if link.period is not None}
        self._periods = sorted(periods)
        self._plans: dict[tuple[bool, ...], tuple] = {}
        self.now = 0
        self.wall_time = 0.0
        self._ready = True

    def _plan(self, t: int) -> tuple:
        key = tuple(t % p == 0 for p in self._periods)
        plan = self._plans.get(key)
        if plan is None:
            due = [c for c in self._comps if t % self._period[c.name] == 0]
            order = self._comps
            due_names = {c.name for c in due}
            pre, post = [], {c.name: [] for c in due if c.feedthrough}
            for link, comp, arr in self._src:
                if link.period is not None and t % link.period:
                    continue
                if comp.feedthrough and comp.name in due_names:
                    post[comp.name].append((link, arr))
                else:
                    pre.append((link, arr))
            steps = [
                (
                    c,
                    self._period[c.name],
                    self._in[c.name],
                    post.get(c.name, ()),
                    self._rec_by_comp.get(c.name, ()),
                )
                for c in due
            ]
            observed = []
            for metric in self.metrics.values():
                comps, views = self._metric_src[id(metric)]
                due_here = [c for c in comps if c.name in due_names]
                if due_here:  # its time: that of the component stepping last here
                    observed.append((metric, max(due_here, key=order.index), views))
            plan = self._plans[key] = (pre, steps, observed)
        return plan

    def _observe(self, t: float, metric: Metric) -> None:
        src = self._metric_src.get(id(metric))
        if src is None:
            comps: dict[str, Component] = {}
            views = {}
            for a in metric.addresses:
                cn, pn = split_address(a)
                comps[cn] = self.components[cn]
                views[a] = self.components[cn].y[pn]
            src = self._metric_src[id(metric)] = (list(comps.values()), views)
        metric.observe(t, src[1])

    def _next_event(self, t: int) -> int:
        return min(-(-t // p) * p for p in self._periods)

    def run(self, duration: float | str, progress: bool = False) -> CosimResult:
        """Run for ``duration`` (s or a string), continuing from the current time.

        The first call (or the first after a change of the graph) initialises. Returns the
        result of everything since initialisation.
        """
        if not self._ready:
            self.initialize()
        end = self.now + to_ticks(parse_duration(duration, "duration"), self.tick, "duration")
        bar = _progress(progress, end - self.now, self.tick)
        tick = self.tick
        trace = self.trace.append if self.trace_enabled else None
        w0 = _time.perf_counter()
        t = self._next_event(self.now)
        last = self.now
        while t < end:
            pre, steps, observed = self._plan(t)
            for link, arr in pre:
                link.sample(t, arr)
            for comp, period, ins, post, rec in steps:
                for link, arr in ins:
                    link.read(t, arr)
                if trace is not None:
                    trace(("step", t, comp.name))
                comp.do_step(t * tick, period * tick)
                for link, arr in post:
                    link.sample(t, arr)
                if rec:
                    tt = comp.time
                    for a, arr in rec:
                        self._rec[a].append((tt, arr.copy()))
            for metric, clock, views in observed:
                metric.observe(clock.time, views)
            if bar is not None and t - last >= 1000:
                bar.update(t - last)
                last = t
            t = self._next_event(t + 1)
        self.wall_time += _time.perf_counter() - w0
        if bar is not None:
            bar.update(end - last)
            bar.close()
        self.now = end
        return self.result()

    def result(self) -> CosimResult:
        """Everything recorded so far, link and component statistics."""
        signals = {}
        for a, rows in self._rec.items():
            ts = np.array([r[0] for r in rows])
            vs = np.array([r[1] for r in rows]).reshape(len(rows), -1)
            signals[a] = (ts, vs)
        links = {f"{lk.src}->{lk.dst}": lk.stats.as_dict(self.tick) for lk in self._links}
        comps = {
            c.name: {"n_steps": c.n_steps, "wall_time_s": c.wall_time, "step_s": c.step}
            for c in self._comps
        }
        return CosimResult(
            time=self.now * self.tick,
            signals=signals,
            links=links,
            components=comps,
            trace=list(self.trace),
            wall_time=self.wall_time,
        )

    def close(self) -> None:
        """Close every component."""
        for c in self.components.values():
            c.close()


def _progress(enabled: bool, n_ticks: int, tick: float):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=n_ticks, unit="tick", desc=f"co-simulating {n_ticks * tick:.1f} s")
