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
(its first upload and settle time cover that start).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import loco_io
from oscillators import CpgNetwork, chain

from ..adapters import RobotPlant, distributed_cpg
from ..errors import EvolutionError
from ..links import LinkSettings
from ..master import Master
from ..metrics import Speed
from ..result import dump_json

__all__ = ["OnlineResult", "OnlineRobot", "SnakeParameters", "grid_search", "powell_online"]


@dataclass(frozen=True)
class SnakeParameters:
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

    @property
    def bounds(self) -> np.ndarray:
        """(2, 2) bounds of (R, varphi)."""
        return np.array([self.amplitude_bounds, self.lag_bounds], dtype=float)

    def scale(self, z: np.ndarray) -> np.ndarray:
        """Parameters (R, varphi) from coordinates in [0, 1]^2 (clipped)."""
        b = self.bounds
        return b[:, 0] + np.clip(z, 0.0, 1.0) * (b[:, 1] - b[:, 0])

    def unscale(self, x: np.ndarray) -> np.ndarray:
        """Coordinates in [0, 1]^2 of parameters (R, varphi)."""
        b = self.bounds
        return (np.asarray(x, dtype=float) - b[:, 0]) / (b[:, 1] - b[:, 0])


class OnlineRobot:
    """A robot driven by a distributed CPG chain whose parameters change while it moves.

    One oscillator component per module, coupled over links, feeding the Exudyn plant, all
    stepped by a :class:`cosim.Master` (so the links' period, delay and loss apply while the
    robot moves); the speed of a window is the master's :class:`cosim.metrics.Speed`.

    Parameters
    ----------
    morphology : str or multibody.Morphology
        The body (the paper: the YaMoR snake).
    space : SnakeParameters
        Frequency, coupling, offset and bounds.
    dt : float
        Control step of the CPG and set-point interval of the body (s).
    upload_s, settle_s, window_s : float
        The paper's 8 s upload, 7 s settling and 8 s evaluation window.
    settings : multibody.SimSettings, optional
        Body settings; default the validated defaults with contact spheres on every block
        corner (``corners="all"``): the snake's modules tip far enough onto their sides for
        those corners to touch. The divergence limits are tightened to 2 m/s and 60 rad/s
        (a crawling module moves below 1 m/s and 15 rad/s), so a numerical glitch is caught
        and the interval solved again (see ``docs/notes/cosim-online.md``).
    link : cosim.LinkSettings, optional
        Settings of every link between the modules' oscillators (default: direct).
    seed : int
        Master seed (the links' random generators).
    """

    def __init__(
        self,
        morphology="yamor_snake",
        space: SnakeParameters | None = None,
        dt: float = 0.01,
        upload_s: float = 8.0,
        settle_s: float = 7.0,
        window_s: float = 8.0,
        settings=None,
        link: LinkSettings | None = None,
        seed: int = 0,
    ) -> None:
        from multibody import ContactSettings, SimSettings

        if not (upload_s >= 0 and settle_s >= 0 and window_s > 0 and dt > 0):
            raise EvolutionError(
                f"OnlineRobot needs upload_s, settle_s >= 0 and window_s, dt > 0 (s); got "
                f"{upload_s}, {settle_s}, {window_s}, {dt}"
            )
        self.space = space or SnakeParameters()
        if settings is None:
            settings = SimSettings(
                contact=ContactSettings(corners="all"), max_speed=2.0, max_angular_speed=60.0
            )
        plant = RobotPlant("plant", morphology, settings, dt)
        n = plant.sim.n_joints
        self.n_joints = n
        self.net = CpgNetwork(chain(n, self.space.weight, 0.0))
        self.dt, self.upload_s, self.settle_s, self.window_s = dt, upload_s, settle_s, window_s
        self.p = self.parameters(np.array([0.0, 0.0]))
        x0 = self.net.initial_state(phi=0.0, r=0.0)
        self.cpg = distributed_cpg(self.net, self.p, x0, link=link, step=dt)
        m = Master(tick=0.001, seed=seed)
        self.cpg.add_to(m)
        m.add(plant)
        self.cpg.drive(m, "plant.q_ref")
        m.add_metric("window", Speed("plant.position"))
        m.initialize()
        self.master = m
        self.plant = plant

    @property
    def sim(self):
        """The plant's :class:`multibody.RobotSim`."""
        return self.plant.sim

    @property
    def time(self) -> float:
        """Robot time (s) since the start; it never goes back."""
        return self.master.now * self.master.tick

    def parameters(self, x: np.ndarray) -> np.ndarray:
        """CPG parameter vector of (R, varphi) (rad)."""
        amplitude, lag = float(x[0]), float(x[1])
        return self.net.parameters(
            omega=self.space.omega,
            amplitude=amplitude,
            offset=self.space.offset,
            biases=[lag] * (self.n_joints - 1),
        )

    def run(self, duration: float) -> None:
        """Keep the robot moving for ``duration`` s with the current parameters."""
        self.master.run(round(duration / self.dt) * self.dt)

    def marker_xy(self) -> np.ndarray:
        """Marker position on the floor (m)."""
        return self.plant.y["position"][:2].copy()

    def evaluate(self, x: np.ndarray) -> float:
        """Upload ``x = (R, varphi)``, settle, measure; return the speed (m/s)."""
        self.run(self.upload_s)  # the old gait runs while the new parameters travel
        self.p = self.parameters(x)
        self.cpg.set_parameters(self.net, self.p)
        self.run(self.settle_s)
        self.master.restart_metric("window")
        self.run(self.window_s)
        return float(self.master.metric("window").value())


@dataclass
class OnlineResult:
    """Outcome of :func:`powell_online` or :func:`grid_search`.

    Attributes
    ----------
    best : ndarray
        Best (R, varphi) (rad).
    best_speed : float
        Its speed (m/s).
    evaluations : list of dict
        Every evaluation in order: ``amplitude``, ``lag`` (rad), ``speed`` (m/s),
        ``time_s`` (robot time at the end of it), ``replayed`` (from the log).
    converged : bool
        Powell stopped on its tolerances (False: evaluation budget exhausted).
    """

    best: np.ndarray
    best_speed: float
    evaluations: list[dict] = field(default_factory=list)
    converged: bool = True


class _Log:
    """Evaluation log with replay: the logged evaluations are returned without simulating."""

    def __init__(self, path: Path | None, kind: str, meta: dict) -> None:
        self.path, self.kind, self.meta = path, kind, meta
        self.entries: list[dict] = []
        self.replay: list[dict] = []
        if path is not None:
            loco_io.clean_stale_temporaries(path.parent)
        if path is not None and path.exists():
            data = json.loads(path.read_text())
            if data.get("kind") != kind or data.get("meta") != meta:
                raise EvolutionError(
                    f"{path}: this log was written by a {data.get('kind')!r} run with "
                    f"{data.get('meta')}, not by this {kind!r} run with {meta}; use another file"
                )
            self.replay = list(data["evaluations"])

    def __call__(self, robot: OnlineRobot, x: np.ndarray) -> float:
        if self.replay:
            e = self.replay.pop(0)
            if not np.allclose([e["amplitude"], e["lag"]], x, rtol=0, atol=1e-12):
                raise EvolutionError(
                    f"{self.path}: the run asks for {x.tolist()} where the log has "
                    f"({e['amplitude']}, {e['lag']}); it was written by other settings"
                )
            self.entries.append({**e, "replayed": True})
            return float(e["speed"])
        speed = robot.evaluate(x)
        self.entries.append(
            {
                "amplitude": float(x[0]),
                "lag": float(x[1]),
                "speed": speed,
                "time_s": robot.time,
                "replayed": False,
            }
        )
        if self.path is not None:
            rows = [{k: v for k, v in e.items() if k != "replayed"} for e in self.entries]
            dump_json(self.path, {"kind": self.kind, "meta": self.meta, "evaluations": rows})
        return speed


def powell_online(
    robot: OnlineRobot,
    start: Sequence[float] = (0.3, math.pi / 2),
    tol_brent: float = 0.05,
    tol_powell: float = 0.02,
    max_evaluations: int = 200,
    log: str | Path | None = None,
    progress: Callable[[dict], None] | None = None,
) -> OnlineResult:
    """Maximise the robot's speed over (R, varphi) with Powell's method, online.

    Parameters
    ----------
    robot : OnlineRobot
        The moving robot (never reset between evaluations).
    start : (float, float)
        Initial (R, varphi) (rad) (R: the paper's start is not given).
    tol_brent, tol_powell : float
        Line-search tolerance on the [0, 1]-scaled parameters and relative tolerance on the
        speed (the paper: 0.05 and 0.02).
    max_evaluations : int
        Budget of 23 s evaluations.
    log : path, optional
        JSON evaluation log, written after every evaluation and replayed on a restart.
    progress : callable, optional
        Called with each evaluation's entry.
    """
    from scipy.optimize import minimize

    space = robot.space
    meta = {
        "start": [float(v) for v in start],
        "tol_brent": tol_brent,
        "tol_powell": tol_powell,
        "bounds": space.bounds.tolist(),
        "omega": space.omega,
        "phases_s": [robot.upload_s, robot.settle_s, robot.window_s],
    }
    rec = _Log(None if log is None else Path(log), "powell", meta)

    def objective(z: np.ndarray) -> float:
        speed = rec(robot, space.scale(z))
        if progress is not None:
            progress(rec.entries[-1])
        return -speed

    z0 = space.unscale(np.asarray(start, dtype=float))
    res = minimize(
        objective,
        z0,
        method="Powell",
        bounds=[(0.0, 1.0), (0.0, 1.0)],
        options={"xtol": tol_brent, "ftol": tol_powell, "maxfev": max_evaluations},
    )
    return _result(rec.entries, bool(res.success))


def grid_search(
    robot: OnlineRobot,
    n: int = 9,
    log: str | Path | None = None,
    progress: Callable[[dict], None] | None = None,
) -> OnlineResult:
    """The paper's systematic search: ``n x n`` (R, varphi) over the bounds, online, in order."""
    if n < 2:
        raise EvolutionError(f"grid_search needs n >= 2 points per axis, got {n}")
    space = robot.space
    meta = {"n": n, "bounds": space.bounds.tolist(), "omega": space.omega}
    rec = _Log(None if log is None else Path(log), "grid", meta)
    for zr in np.linspace(0.0, 1.0, n):
        for zl in np.linspace(0.0, 1.0, n):
            rec(robot, space.scale(np.array([zr, zl])))
            if progress is not None:
                progress(rec.entries[-1])
    return _result(rec.entries, True)


def _result(entries: list[dict], converged: bool) -> OnlineResult:
    best = max(entries, key=lambda e: e["speed"])
    return OnlineResult(
        np.array([best["amplitude"], best["lag"]]), float(best["speed"]), entries, converged
    )
