"""Online optimisation of CPG parameters while the robot moves (paper 4.2 and 5.2, SPEC 4).

The robot (:class:`OnlineRobot`: a distributed CPG over links and the Exudyn body, stepped by
the :class:`cosim.Master`) never stops and is never reset: every evaluation first "uploads"
the new parameters (the old gait keeps running for ``upload_s``, as the paper's 8 s of
transmission to the modules), then lets the CPG and the body settle on the new gait
(``settle_s``, 7 s), then measures the speed over ``window_s`` (8 s): the distance between
the marker's positions at the end and the start of the window, in any direction, divided by
the window (the master's :class:`cosim.metrics.Speed`). The CPG's amplitude and phase
dynamics make every parameter change smooth, which is what lets the search run online.

:func:`powell_online` maximises that speed with Powell's method (Brent line searches; the
paper's tol_Brent 0.05 and tol_Powell 0.02 become scipy's ``xtol`` on the parameters scaled to
[0, 1] and ``ftol``, (R)). Every evaluation is appended to a JSON log written atomically; a
stopped run given the same log replays the logged evaluations (Powell's path is deterministic)
and continues where it stopped, with the robot starting from rest at the first new evaluation
(its first upload and settle time cover that start), or, with ``resume="exact"``, after
driving the robot through the logged evaluations again (each checked against the log), so
that the resumed run equals the uninterrupted one. The paper's experiments as tasks of the
evaluation engine (repeated runs, the grid, the frequency sweep) are in
:mod:`cosim.learning.online_tasks`; reference ``docs/online.md``.

Any CPG robot: the robot's CPG is the morphology's connection graph (loops closed by the
space) and the searched vector is the space's. A *space* is any object with ``names``,
``bounds`` ((k, 2) array, units of the parameters), ``scale(z)`` / ``unscale(x)`` between the
parameters and [0, 1]^k, ``coupling_graph(nodes, edges)`` (the :class:`oscillators.CouplingGraph`
on the morphology's modules) and ``network_parameters(network, x)`` (the
:class:`oscillators.CpgNetwork` parameter vector of ``x``), plus ``meta()`` (a JSON-ready
description for the logs): :class:`SnakeParameters` (the paper's snake) and
:class:`LayoutSpace` (any ``SPACES`` entry of
:mod:`cosim.learning.evaluation`: ``paper_tripod``, ``paper_quadruped``, ...).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import loco_io
from oscillators import CouplingGraph, CpgNetwork, from_connection_graph

from ..adapters import RobotPlant, distributed_cpg
from ..errors import EvolutionError
from ..links import LinkSettings
from ..master import Master
from ..metrics import Speed
from ..result import dump_json

__all__ = [
    "BoxSpace",
    "LayoutSpace",
    "OnlineResult",
    "OnlineRobot",
    "RESUME_MODES",
    "SnakeParameters",
    "grid_search",
    "powell_online",
]


class BoxSpace:
    """Mixin of the online spaces: ``bounds`` ((k, 2)) and the scaling to [0, 1]^k."""

    names: tuple[str, ...] = ()

    @property
    def bounds(self) -> np.ndarray:  # pragma: no cover - provided by the subclasses
        """(k, 2) lower and upper bounds (units of the parameters)."""
        raise NotImplementedError

    @property
    def size(self) -> int:
        """Number of searched parameters."""
        return len(self.names)

    def scale(self, z: np.ndarray) -> np.ndarray:
        """Parameters from coordinates in [0, 1]^k (clipped)."""
        b = self.bounds
        return b[:, 0] + np.clip(np.asarray(z, dtype=float), 0.0, 1.0) * (b[:, 1] - b[:, 0])

    def unscale(self, x: np.ndarray) -> np.ndarray:
        """Coordinates in [0, 1]^k of parameters ``x``."""
        b = self.bounds
        return (np.asarray(x, dtype=float) - b[:, 0]) / (b[:, 1] - b[:, 0])

    def check(self, x: Sequence[float], where: str) -> np.ndarray:
        """``x`` as an array of the space's size within its bounds, else :class:`EvolutionError`."""
        arr = np.asarray(x, dtype=float).reshape(-1)
        b = self.bounds
        if arr.size != len(b):
            raise EvolutionError(
                f"{where}: expected {len(b)} values ({', '.join(self.names)}), got {arr.size}"
            )
        bad = [
            f"{n} = {v:g} not in [{lo:g}, {hi:g}]"
            for n, v, (lo, hi) in zip(self.names, arr, b, strict=True)
            if not (np.isfinite(v) and lo - 1e-12 <= v <= hi + 1e-12)
        ]
        if bad:
            raise EvolutionError(f"{where}: {'; '.join(bad)}")
        return arr


@dataclass(frozen=True)
class SnakeParameters(BoxSpace):
    """The paper's snake search space: a shared amplitude and a shared phase lag.

    Parameters
    ----------
    omega : float
        Angular frequency (rad/s); 0.6 pi in the paper.
    weight : float
        Coupling weight (1/s).
    offset : float
        Shared offset X (rad); 0 in the paper.
    amplitude_bounds, lag_bounds : tuple of float
        Search bounds of R (rad) and varphi (rad): [0, 0.6] and [0, pi] in the paper.
    """

    omega: float = 0.6 * math.pi
    weight: float = 5.0
    offset: float = 0.0
    amplitude_bounds: tuple[float, float] = (0.0, 0.6)
    lag_bounds: tuple[float, float] = (0.0, math.pi)

    names = ("amplitude", "lag")

    @property
    def bounds(self) -> np.ndarray:
        """(2, 2) bounds of (R, varphi)."""
        return np.array([self.amplitude_bounds, self.lag_bounds], dtype=float)

    def coupling_graph(self, nodes: Sequence[str], edges: Sequence[tuple[str, str]]):
        """The modules' chain of couplings (weight ``weight``); a loop is refused."""
        if len(edges) != len(nodes) - 1:
            raise EvolutionError(
                f"SnakeParameters shares one phase lag over every coupling, which needs a tree "
                f"of modules; this morphology's {len(nodes)} modules have {len(edges)} "
                "couplings (a loop): use a search space of cosim.learning.evaluation.SPACES"
            )
        return from_connection_graph(nodes, edges, self.weight, 0.0)

    def network_parameters(self, network: CpgNetwork, x: Sequence[float]) -> np.ndarray:
        """CPG parameter vector of ``x = (R, varphi)`` (rad): one R, one lag on every coupling."""
        amplitude, lag = float(x[0]), float(x[1])
        return network.parameters(
            omega=self.omega,
            amplitude=amplitude,
            offset=self.offset,
            biases=[lag] * len(network.graph.couplings),
        )

    def meta(self) -> dict:
        """JSON-ready description (for the logs)."""
        return {"space": "snake", "bounds": self.bounds.tolist(), "omega": self.omega}


class LayoutSpace(BoxSpace):
    """A search space of :data:`cosim.learning.evaluation.SPACES` as an online space.

    The CPG is a :class:`oscillators.controllers.CpgController` on the morphology's
    connection graph with its loops filled (:func:`oscillators.from_connection_graph`,
    ``fill=True``); the space (``paper_snake``, ``paper_tripod``, ``paper_quadruped``, ...)
    maps the searched vector onto the controller's full vector
    (:meth:`~cosim.learning.evaluation.SearchSpace.expand`, which closes the loops) and
    :func:`~cosim.learning.evaluation.cpg_network_parameters` onto the network vector the
    distributed CPG takes.

    Parameters
    ----------
    morphology : str
        Built-in morphology name or file (``"yamor_tripod"``).
    space : str
        Registered space name (``"paper_tripod"``).
    """

    def __init__(self, morphology: str, space: str) -> None:
        from multibody import load_morphology
        from oscillators.controllers import CpgController

        from .evaluation.spaces import make_space

        self.morphology, self.space_name = str(morphology), str(space)
        nodes, edges = load_morphology(self.morphology).connection_graph()
        self.controller = CpgController(from_connection_graph(nodes, edges, fill=True))
        self.search = make_space(self.space_name, self.controller, f"online space of {morphology}")
        self.names = tuple(self.search.names)

    @property
    def bounds(self) -> np.ndarray:
        """(k, 2) bounds of the searched parameters."""
        return np.column_stack(self.search.bounds())

    def coupling_graph(self, nodes: Sequence[str], edges: Sequence[tuple[str, str]]):
        """The controller's graph (the same modules as the robot's, loops filled)."""
        if tuple(nodes) != self.controller.graph.nodes:
            raise EvolutionError(
                f"online space {self.space_name!r} was built on {self.morphology} "
                f"({self.controller.graph.nodes}), not on a robot with modules {tuple(nodes)}"
            )
        return self.controller.graph

    def network_parameters(self, network: CpgNetwork, x: Sequence[float]) -> np.ndarray:
        """CPG network vector of the searched vector ``x``."""
        from .evaluation.spaces import cpg_network_parameters

        return cpg_network_parameters(self.controller, self.search.expand(np.asarray(x)))

    def meta(self) -> dict:
        """JSON-ready description (for the logs)."""
        return {
            "space": self.space_name,
            "morphology": self.morphology,
            "names": list(self.names),
            "bounds": self.bounds.tolist(),
        }


class OnlineRobot:
    """A robot driven by a distributed CPG whose parameters change while it moves.

    One oscillator component per module, coupled over links along the morphology's connection
    graph (loops closed by the space), feeding the Exudyn plant, all stepped by a
    :class:`cosim.Master` (so the links' period, delay and loss apply while the robot moves);
    the speed of a window is the master's :class:`cosim.metrics.Speed`. The robot starts at
    rest (every amplitude and offset 0), its oscillators at the phases of ``x0``.

    Parameters
    ----------
    morphology : str or multibody.Morphology
        The body (the paper: the YaMoR snake, tripod and quadruped).
    space : online space, optional
        The searched parameters (see the module docstring); default :class:`SnakeParameters`.
    dt : float
        Control step of the CPG and set-point interval of the body (s).
    upload_s, settle_s, window_s : float
        The paper's 8 s upload, 7 s settling and 8 s evaluation window.
    settings : multibody.SimSettings, optional
        Body settings; default the validated defaults with contact spheres on every block
        corner (``corners="all"``): the snake's modules tip far enough onto their sides for
        those corners to touch. The divergence limits are tightened to 2 m/s and 60 rad/s
        (a crawling module moves below 1 m/s and 15 rad/s), so a numerical glitch is caught
        and the interval solved again (see ``docs/notes/cosim-learning.md``). That is
        ``multibody.SimSettings.online()``, whose 5 ms step is validated on the YaMoR robots.
    link : cosim.LinkSettings, optional
        Settings of every link between the modules' oscillators (default: direct).
    seed : int
        Master seed (the links' random generators).
    x0 : array, optional
        Initial CPG state (``5 N``, see :meth:`oscillators.CpgNetwork.initial_state`);
        default all zero. Amplitudes and offsets should start at 0 (the robot at rest).
    omega : float, optional
        Override the space's frequency of every oscillator (rad/s), e.g. for a speed
        against frequency sweep.
    rng : numpy.random.Generator, optional
        Random initial phases, uniform in [0, 2 pi) (when ``x0`` is not given).
    """

    def __init__(
        self,
        morphology="yamor_snake",
        space=None,
        dt: float = 0.01,
        upload_s: float = 8.0,
        settle_s: float = 7.0,
        window_s: float = 8.0,
        settings=None,
        link: LinkSettings | None = None,
        seed: int = 0,
        x0: np.ndarray | None = None,
        omega: float | None = None,
        rng: np.random.Generator | None = None,
    ) -> None:
        from multibody import SimSettings

        if not (upload_s >= 0 and settle_s >= 0 and window_s > 0 and dt > 0):
            raise EvolutionError(
                f"OnlineRobot needs upload_s, settle_s >= 0 and window_s, dt > 0 (s); got "
                f"{upload_s}, {settle_s}, {window_s}, {dt}"
            )
        if omega is not None and not (math.isfinite(omega) and omega >= 0):
            raise EvolutionError(f"OnlineRobot: omega must be finite and >= 0 rad/s, got {omega}")
        self.space = space or SnakeParameters()
        self.omega = None if omega is None else float(omega)
        if settings is None:
            settings = SimSettings.online()
        plant = RobotPlant("plant", morphology, settings, dt)
        n = plant.sim.n_joints
        self.n_joints = n
        nodes, edges = plant.sim.morphology.connection_graph()
        self.graph: CouplingGraph = self.space.coupling_graph(nodes, edges)
        if self.graph.nodes != tuple(nodes):  # pragma: no cover - a space's contract
            raise EvolutionError(f"the space's graph has nodes {self.graph.nodes}, not {nodes}")
        self.net = CpgNetwork(self.graph)
        self.dt, self.upload_s, self.settle_s, self.window_s = dt, upload_s, settle_s, window_s
        self.p = self._at_rest(self.parameters(self.space.bounds[:, 0]))
        if x0 is None:
            phi = 0.0 if rng is None else rng.uniform(0.0, 2 * math.pi, n)
            x0 = self.net.initial_state(phi=phi, r=0.0)
        self._x0 = self.net.check_state(x0)
        self._morphology, self._settings, self._link, self._seed = morphology, settings, link, seed
        self._time_offset = 0.0
        self.last_failure: str | None = None
        self.divergences: list[dict] = []
        self._assemble(plant, self.p)

    def _assemble(self, plant, p: np.ndarray) -> None:
        # the oscillators (at the initial state) over their links, the body, the master
        self.cpg = distributed_cpg(self.net, p, self._x0, link=self._link, step=self.dt)
        m = Master(tick=0.001, seed=self._seed)
        self.cpg.add_to(m)
        m.add(plant)
        self.cpg.drive(m, "plant.q_ref")
        m.add_metric("window", Speed("plant.position"))
        m.initialize()
        self.master = m
        self.plant = plant

    def _restart(self, x: np.ndarray, at: float) -> None:
        """A fresh body at rest and the oscillators at their initial state, running ``x``.

        What an operator does when the robot got stuck: put it back and go on. Robot time
        goes on from ``at`` (s), where the failure stopped it.
        """
        self._time_offset = float(at)
        plant = RobotPlant("plant", self._morphology, self._settings, self.dt)
        self.p = self.parameters(x)
        self._assemble(plant, self.p)

    def _at_rest(self, p: np.ndarray) -> np.ndarray:
        out = p.copy()
        out[self.n_joints : 3 * self.n_joints] = 0.0  # amplitudes and offsets
        return out

    @property
    def sim(self):
        """The plant's :class:`multibody.RobotSim`."""
        return self.plant.sim

    @property
    def time(self) -> float:
        """Robot time (s) since the start; it never goes back (not even over a restart)."""
        return self._time_offset + self.master.now * self.master.tick

    def parameters(self, x: np.ndarray) -> np.ndarray:
        """CPG network parameter vector of the space's vector ``x`` (units of the space)."""
        p = np.asarray(self.space.network_parameters(self.net, x), dtype=float).copy()
        if self.omega is not None:
            p[: self.n_joints] = self.omega
        return p

    def run(self, duration: float) -> None:
        """Keep the robot moving for ``duration`` s with the current parameters."""
        self.master.run(round(duration / self.dt) * self.dt)

    def marker_xy(self) -> np.ndarray:
        """Marker position on the floor (m)."""
        return self.plant.y["position"][:2].copy()

    def evaluate(self, x: np.ndarray) -> float:
        """Upload ``x`` (the old gait runs on), settle, measure; return the speed (m/s).

        A simulation that fails beyond the body's recovery (:class:`multibody.SimulationDiverged`)
        scores 0 (as the thesis scores a fall) and is noted in :attr:`last_failure` and
        :attr:`divergences`; the robot is then restarted at rest with ``x`` running
        (:meth:`_restart`), so the search goes on.
        """
        from multibody import SimulationDiverged

        self.last_failure = None
        try:
            self.run(self.upload_s)  # the old gait runs while the new parameters travel
            self.p = self.parameters(x)
            self.cpg.set_parameters(self.net, self.p)
            self.run(self.settle_s)
            self.master.restart_metric("window")
            self.run(self.window_s)
            return float(self.master.metric("window").value())
        except SimulationDiverged as exc:
            self.last_failure = f"diverged: {str(exc).splitlines()[0]}"
            at = self._time_offset + float(exc.time)  # the body's clock started at the offset
            self.divergences.append({"time_s": at, "failure": self.last_failure})
            self._restart(np.asarray(x, dtype=float), at)
            return 0.0


@dataclass
class OnlineResult:
    """Outcome of :func:`powell_online` or :func:`grid_search`.

    Attributes
    ----------
    best : ndarray
        Best measured parameters (units of the space; the snake: (R, varphi) in rad).
    best_speed : float
        Its speed (m/s), the largest of every evaluation (the paper's v_maxval).
    evaluations : list of dict
        Every evaluation in order: ``x`` (the parameters), one key per parameter name (the
        snake: ``amplitude``, ``lag``, rad), ``speed`` (m/s), ``time_s`` (robot time at the
        end of it), ``replayed`` (from the log).
    converged : bool
        Powell stopped on its tolerances (False: evaluation budget exhausted).
    names : tuple of str
        The parameters' names.
    final : ndarray, optional
        Powell's final point (where it converged or stopped); the grid: the best point.
    final_speed : float
        Powell's value at ``final`` (the paper's v_final), m/s.
    iterations : list of int
        Number of evaluations at the end of each Powell iteration (the paper's dashed lines).
    """

    best: np.ndarray
    best_speed: float
    evaluations: list[dict] = field(default_factory=list)
    converged: bool = True
    names: tuple[str, ...] = ("amplitude", "lag")
    final: np.ndarray | None = None
    final_speed: float = float("nan")
    iterations: list[int] = field(default_factory=list)


#: How a stopped run resumes from its log: ``"rest"`` (the logged speeds are taken as they
#: are, the robot starts from rest at the first new evaluation) or ``"exact"`` (the robot is
#: driven through the logged parameters again, each re-simulated speed checked against the
#: log, so the run continues exactly as the uninterrupted one; costs the logged robot time).
RESUME_MODES = ("rest", "exact")


class _Log:
    """Evaluation log with replay: the logged evaluations are returned without simulating.

    ``resume="rest"``: a resumed run's robot starts from rest at its first new evaluation;
    its robot times are continued from the last logged one. ``resume="exact"``: the logged
    evaluations are simulated again (and checked), the robot ends where it was.
    """

    def __init__(
        self,
        path: Path | None,
        kind: str,
        meta: dict,
        names: Sequence[str],
        resume: str = "rest",
    ) -> None:
        if resume not in RESUME_MODES:
            raise EvolutionError(f"resume must be one of {RESUME_MODES}, got {resume!r}")
        self.path, self.kind, self.meta, self.names = path, kind, meta, tuple(names)
        self.resume = resume
        self.entries: list[dict] = []
        self.replay: list[dict] = []
        self.offset: float | None = None
        if path is not None:
            loco_io.clean_stale_temporaries(path.parent)
        if path is not None and path.exists():
            data = loco_io.read_json(path, "online search log", EvolutionError)
            if data.get("kind") != kind or data.get("meta") != meta:
                raise EvolutionError(
                    f"{path}: this log was written by a {data.get('kind')!r} run with "
                    f"{data.get('meta')}, not by this {kind!r} run with {meta}; use another file"
                )
            self.replay = list(data["evaluations"])

    def _x(self, e: dict) -> list[float]:
        return e["x"] if "x" in e else [e[n] for n in self.names]

    def __call__(self, robot, x: np.ndarray) -> float:
        x = np.asarray(x, dtype=float)
        if self.replay:
            e = self.replay.pop(0)
            if not np.allclose(self._x(e), x, rtol=0, atol=1e-12):
                raise EvolutionError(
                    f"{self.path}: the run asks for {x.tolist()} where the log has "
                    f"{self._x(e)}; it was written by other settings"
                )
            if self.resume == "exact":  # drive the robot through the logged gait again
                speed = float(robot.evaluate(x))
                if speed != float(e["speed"]):
                    raise EvolutionError(
                        f"{self.path}: re-simulating logged evaluation {len(self.entries) + 1} "
                        f"gave {speed!r} m/s where the log has {e['speed']!r}; the log was "
                        "written by another robot or build (resume='rest' replays it as is)"
                    )
                self.offset = e["time_s"] - robot.time
            self.entries.append({**e, "replayed": True})
            return float(e["speed"])
        t0 = robot.time
        speed = float(robot.evaluate(x))
        if self.offset is None:  # robot time of a resumed run goes on from the log's
            self.offset = self.entries[-1]["time_s"] - t0 if self.entries else 0.0
        entry = {"x": [float(v) for v in x]}
        entry.update({n: float(v) for n, v in zip(self.names, x, strict=True)})
        entry.update({"speed": speed, "time_s": self.offset + robot.time, "replayed": False})
        if getattr(robot, "last_failure", None):
            entry["failure"] = robot.last_failure
        self.entries.append(entry)
        if self.path is not None:
            rows = [{k: v for k, v in e.items() if k != "replayed"} for e in self.entries]
            dump_json(self.path, {"kind": self.kind, "meta": self.meta, "evaluations": rows})
        return speed


def _meta(robot) -> dict:
    space = robot.space
    meta = space.meta() if hasattr(space, "meta") else {"bounds": space.bounds.tolist()}
    if getattr(robot, "omega", None) is not None:
        meta = {**meta, "omega": robot.omega}
    return {**meta, "phases_s": [robot.upload_s, robot.settle_s, robot.window_s]}


def powell_online(
    robot: OnlineRobot,
    start: Sequence[float] = (0.3, math.pi / 2),
    tol_brent: float = 0.05,
    tol_powell: float = 0.02,
    max_evaluations: int = 200,
    log: str | Path | None = None,
    progress: Callable[[dict], None] | None = None,
    meta: dict | None = None,
    resume: str = "rest",
) -> OnlineResult:
    """Maximise the robot's speed over its space with Powell's method, online.

    :func:`cosim.learning.powell.powell_minimize` on the [0, 1]-scaled parameters: scipy's
    bounded Powell, except that a line search keeps the current point unless it measured a
    faster one (scipy's may step to a slower point of the segment, which on the noisy
    speed landscape ended four of six quadruped runs on slow gaits) and that the line
    tolerance is in scaled-parameter units for every direction.

    Parameters
    ----------
    robot : OnlineRobot
        The moving robot (never reset between evaluations).
    start : sequence of float
        Initial parameters (units of the space; the snake's default (R, varphi) = (0.3,
        pi/2) rad: the paper's start is not given).
    tol_brent, tol_powell : float
        Line-search tolerance on the [0, 1]-scaled parameters and relative tolerance on the
        speed (the paper: 0.05 and 0.02).
    max_evaluations : int
        Budget of evaluations (23 s each with the paper's phases).
    log : path, optional
        JSON evaluation log, written after every evaluation and replayed on a restart.
    progress : callable, optional
        Called with each evaluation's entry.
    meta : dict, optional
        More JSON-ready settings for the log's header (a log of other settings is refused).
    resume : str
        :data:`RESUME_MODES`: ``"rest"`` (default; replay the log, the robot restarts from
        rest) or ``"exact"`` (simulate the logged evaluations again: the resumed run equals
        the uninterrupted one).
    """
    from .powell import powell_minimize

    space = robot.space
    x_start = space.check(start, "powell_online start") if hasattr(space, "check") else start
    if not (isinstance(max_evaluations, int) and max_evaluations >= 1):
        raise EvolutionError(f"powell_online: max_evaluations must be >= 1, got {max_evaluations}")
    names = tuple(getattr(space, "names", ("amplitude", "lag")))
    meta = {
        "start": [float(v) for v in x_start],
        "tol_brent": tol_brent,
        "tol_powell": tol_powell,
        **_meta(robot),
        **(meta or {}),
    }
    rec = _Log(None if log is None else Path(log), "powell", meta, names, resume)
    iterations: list[int] = []

    def objective(z: np.ndarray) -> float:
        speed = rec(robot, space.scale(z))
        if progress is not None:
            progress(rec.entries[-1])
        return -speed

    z0 = space.unscale(np.asarray(x_start, dtype=float))
    res = powell_minimize(
        objective,
        z0,
        xtol=tol_brent,
        ftol=tol_powell,
        maxfev=max_evaluations,
        callback=lambda *_: iterations.append(len(rec.entries)),
    )
    out = _result(rec.entries, bool(res.success), names)
    out.final = space.scale(res.x)
    out.final_speed = float(-res.fun)
    out.iterations = iterations
    return out


def grid_search(
    robot: OnlineRobot,
    n: int = 9,
    log: str | Path | None = None,
    progress: Callable[[dict], None] | None = None,
) -> OnlineResult:
    """The paper's systematic search: ``n x n`` (R, varphi) over the bounds, online, in order.

    Two-parameter spaces only (the snake). :func:`cosim.learning.online_tasks.grid_points`
    gives the same points for the engine's from-rest grid.
    """
    if n < 2:
        raise EvolutionError(f"grid_search needs n >= 2 points per axis, got {n}")
    space = robot.space
    names = tuple(getattr(space, "names", ("amplitude", "lag")))
    if len(names) != 2:
        raise EvolutionError(f"grid_search needs a 2-parameter space, got {names}")
    meta = {"n": n, **_meta(robot)}
    rec = _Log(None if log is None else Path(log), "grid", meta, names)
    for zr in np.linspace(0.0, 1.0, n):
        for zl in np.linspace(0.0, 1.0, n):
            rec(robot, space.scale(np.array([zr, zl])))
            if progress is not None:
                progress(rec.entries[-1])
    return _result(rec.entries, True, names)


def _result(entries: list[dict], converged: bool, names: tuple[str, ...]) -> OnlineResult:
    best = max(entries, key=lambda e: e["speed"])
    x = np.array(best["x"] if "x" in best else [best[k] for k in names], dtype=float)
    return OnlineResult(
        x, float(best["speed"]), entries, converged, names, x.copy(), float(best["speed"])
    )


if __name__ == "__main__":
    import sys

    from .._commands import library_module

    sys.exit(
        library_module(
            "cosim.learning.online", __doc__, "examples/52_online_powell_snake.py (paper 5.2)"
        )
    )
