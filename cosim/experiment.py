"""One robot experiment: a controller, links and an Exudyn plant in the master, summarised.

:func:`run_experiment` is the library function behind ``python -m cosim.run`` and scenario
files: build (robot, controller components, links, plant) -> simulate -> summarise -> write
(time series CSV + NPZ, JSON summary with every setting, PNG plots).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from datetime import datetime
from pathlib import Path

import numpy as np

import loco_io

from .adapters import RobotPlant, distributed_cpg
from .adapters.controller import ControllerComponent
from .errors import ScenarioError
from .gait import Gait, default_gait
from .links import LinkSettings
from .master import Master

__all__ = ["CONTROLLERS", "Outputs", "RunConfig", "Timing", "build_master", "run_experiment"]

CONTROLLERS = ("cpg", "sinusoidal", "fourier", "inverse", "neural")
INITIAL_PHASES = ("random", "zero")


def initial_phases(kind: str, seed: int, n: int) -> np.ndarray:
    """Initial CPG phases (rad): seeded uniform draws in [0, 2 pi) or all zero.

    The generator is ``numpy.random.default_rng([seed, 7919])``, a stream of its own so that
    the links' random draws (seeded by ``seed`` alone) do not change with the robot's size.
    """
    if kind == "zero":
        return np.zeros(n)
    return np.random.default_rng([seed, 7919]).uniform(0.0, 2 * np.pi, n)


@dataclass(frozen=True)
class Timing:
    """Clock settings (s).

    Parameters
    ----------
    tick
        Base tick of the master.
    control_step
        Step of every module controller (10 ms in the paper).
    plant_step
        Macro step of the Exudyn plant (its solver takes its own steps inside).
    """

    tick: float = 0.001
    control_step: float = 0.01
    plant_step: float = 0.01

    def __post_init__(self) -> None:
        for name in ("tick", "control_step", "plant_step"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not (
                math.isfinite(v) and v > 0
            ):
                raise ScenarioError(f"timing {name} must be a finite duration > 0 s, got {v!r}")


@dataclass(frozen=True)
class Outputs:
    """What to write. ``folder=None`` means ``runs/<timestamp>``; ``write=False`` nothing.

    ``plot_window``: ``(start, end)`` (s) of the time-series plots (default the whole run).
    """

    folder: str | None = None
    plot: bool = True
    video: bool = False
    write: bool = True
    plot_window: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        w = self.plot_window
        if w is not None and not (
            len(w) == 2 and all(math.isfinite(v) for v in w) and 0 <= w[0] < w[1]
        ):
            raise ScenarioError(
                f"plot window must be (start, end) s with 0 <= start < end, got {w}"
            )


@dataclass(frozen=True)
class RunConfig:
    """A whole experiment.

    Parameters
    ----------
    morphology
        Built-in name (``"ybot"``, ``"yamor_snake"``, ...) or a morphology file path.
    duration
        Simulated time (s).
    link
        Settings of every link between module controllers.
    controller
        ``"cpg"`` (distributed, one oscillator per module, coupled over links) or one of the
        uncoupled/centralised controllers of :mod:`oscillators.controllers`.
    gait
        CPG gait (``None``: the morphology's default); also maps onto the sinusoidal
        controller (A = R, O = X, phi = psi).
    cof
        Coefficient of friction with the ground.
    contact
        Contact preset of :class:`multibody.SimSettings` (``"default"`` or ``"sweep"``).
    seed
        Master seed (links' random generators, random initial phases).
    initial_phases
        ``"random"`` (default): the oscillators start from phases drawn uniformly in
        [0, 2 pi) from a generator seeded by ``seed`` (its own stream, independent of the
        links'), at zero amplitude and offset, so that symmetric bodies do not stay
        synchronised; ``"zero"``: every phase 0 (the behaviour before 0.3).
    timing, outputs
        See :class:`Timing` and :class:`Outputs`.
    """

    morphology: str = "ybot"
    duration: float = 20.0
    link: LinkSettings = field(default_factory=LinkSettings)
    controller: str = "cpg"
    gait: Gait | None = None
    cof: float = 0.8
    contact: str = "default"
    seed: int = 0
    initial_phases: str = "random"
    timing: Timing = field(default_factory=Timing)
    outputs: Outputs = field(default_factory=Outputs)

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLERS:
            raise ScenarioError(f"controller must be one of {CONTROLLERS}, got {self.controller!r}")
        if self.initial_phases not in INITIAL_PHASES:
            raise ScenarioError(
                f"initial_phases must be one of {INITIAL_PHASES}, got {self.initial_phases!r}"
            )
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ScenarioError(f"duration must be > 0 s, got {self.duration!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ScenarioError(f"seed must be an integer >= 0, got {self.seed!r}")
        if not (isinstance(self.cof, int | float) and math.isfinite(self.cof) and self.cof >= 0):
            raise ScenarioError(f"cof must be a finite number >= 0, got {self.cof!r}")

    def as_dict(self) -> dict:
        """Every setting as plain data (for the JSON summary)."""
        d = asdict(self)
        d["link"]["burst"] = None if self.link.burst is None else asdict(self.link.burst)
        return d


def _controller(cfg: RunConfig, names: tuple[str, ...], gait: Gait):
    from oscillators import controllers as oc

    if cfg.controller == "sinusoidal":
        c = oc.SinusoidalController(names)
        params = {"f": gait.frequency}
        for k, m in enumerate(names):
            params[f"A[{m}]"] = min(gait.amplitude[k], math.pi / 2)
            params[f"O[{m}]"] = gait.offset[k]
            # cos(w t + psi) = sin(w t + psi + pi/2)
            params[f"phi[{m}]"] = (gait.phase[k] + math.pi / 2) % (2 * math.pi)
        return c, params
    cls = {
        "fourier": oc.FourierController,
        "inverse": oc.InverseSinusoidalController,
        "neural": oc.NeuralOscillatorController,
    }[cfg.controller]
    return cls(names), None


def build_master(cfg: RunConfig):
    """Master with the controller(s), links and the Exudyn plant; returns ``(master, info)``."""
    from multibody import SimSettings, load_morphology

    morph = load_morphology(cfg.morphology)
    nodes, edges = morph.connection_graph()
    names = morph.module_names
    gait = cfg.gait or default_gait(morph.name, len(names))
    t = cfg.timing
    m = Master(tick=t.tick, seed=cfg.seed)
    plant = RobotPlant("plant", morph, SimSettings(cof=cfg.cof, contact=cfg.contact), t.plant_step)
    m.add(plant)
    info: dict = {
        "morphology": morph.name,
        "modules": list(names),
        "edges": [list(e) for e in edges],
    }
    if cfg.controller == "cpg":
        net, p = gait.network(nodes, edges)
        x0 = net.initial_state(
            phi=initial_phases(cfg.initial_phases, cfg.seed, net.n), r=0.0, x=0.0
        )
        cpg = distributed_cpg(net, p, x0, link=cfg.link, step=t.control_step)
        cpg.add_to(m)
        cpg.drive(m, "plant.q_ref")
        m.record(*[f"{n}.pr" for n in names], *[f"{n}.theta" for n in names])
        psi = dict(zip(nodes, gait.phase, strict=True))
        info["pairs"] = [(nodes.index(i), nodes.index(j)) for i, j in edges]
        info["desired_lags"] = [psi[j] - psi[i] for i, j in edges]
    else:
        c, params = _controller(cfg, names, gait)
        m.add(ControllerComponent("controller", c, params, t.control_step))
        m.connect("controller.u", "plant.q_ref")
        m.connect("plant.q", "controller.measured")
        m.record("controller.u")
    m.record("plant.q", "plant.position", "plant.heading", "plant.upright")
    info["gait"] = gait.as_dict()
    return m, info


def _phase_errors(res, info: dict) -> dict:
    from oscillators.analysis import locked_pattern, phase_differences, phases_from_states

    names = info["modules"]
    t = res[f"{names[0]}.pr"][0]
    phi = np.column_stack([res[f"{n}.pr"][1][:, 0] for n in names])
    lock = phase_differences(phases_from_states(t, phi), info["pairs"], info["desired_lags"])
    sel = (t >= lock.window[0]) & (t <= lock.window[1])
    dev = np.abs(np.angle(np.exp(1j * (lock.differences[sel] - np.asarray(info["desired_lags"])))))
    pattern = locked_pattern(lock)
    return {
        "pairs": [[names[i], names[j]] for i, j in info["pairs"]],
        "window_s": list(lock.window),
        "mean_abs_error_rad": float(dev.mean()),
        "max_abs_error_rad": float(dev.max()),
        "per_pair_mean_error_rad": np.abs(lock.error).tolist(),
        "per_pair_sd_rad": lock.circular_sd.tolist(),
        "pattern": {**pattern.as_dict(), "description": pattern.describe()},
    }


def _link_totals(links: dict) -> dict:
    """Totals over the links between module controllers (``*.pr`` sources) only."""
    sel = [v for k, v in links.items() if k.split("->")[0].endswith(".pr")]
    tot = {k: int(sum(v[k] for v in sel)) for k in ("sent", "delivered", "lost", "stale")}
    tot["loss_ratio"] = tot["lost"] / tot["sent"] if tot["sent"] else 0.0
    tot["n_links"] = len(sel)
    return tot


def summarise(res, info: dict, cfg: RunConfig, wall: float) -> dict:
    """Distance (m), speed (cm/s), phase-lag errors (rad), link statistics, timing."""
    from .trajectory import path_metrics

    t, pos = res["plant.position"]
    d = pos[-1, :2] - pos[0, :2]
    dist = float(np.hypot(*d))
    path = path_metrics(t, pos, res["plant.heading"][1][:, 0])
    out = {
        "distance_m": dist,
        "speed_cm_s": 100 * dist / cfg.duration,
        "path": path.as_dict(),
        "final_position_m": pos[-1].tolist(),
        "upright_at_end": bool(res["plant.upright"][1][-1, 0] > 0.5),
        "wall_time_s": wall,
        "real_time_factor": cfg.duration / wall if wall > 0 else math.inf,
        "links": _link_totals(res.links),
        "links_per_edge": {k: v for k, v in res.links.items() if k.split("->")[0].endswith(".pr")},
    }
    if cfg.controller == "cpg":
        out["phase_lag"] = _phase_errors(res, info)
    return out


def preflight(cfg: RunConfig) -> None:
    """Checks that need the whole configuration, made before anything is built or written.

    Raises
    ------
    ScenarioError
        A link delay that is not shorter than the run (no message would arrive); an output
        folder that cannot be created or written (a path through a file, an existing file, a
        read-only place).
    """
    from .durations import parse_duration

    delay = parse_duration(cfg.link.delay, "link delay")
    if delay >= cfg.duration:
        raise ScenarioError(
            f"link delay {delay:g} s is not shorter than the run ({cfg.duration:g} s): no "
            f"message would arrive; shorten the delay or lengthen --duration"
        )
    if cfg.outputs.write and cfg.outputs.folder is not None:
        try:
            loco_io.check_output_folder(cfg.outputs.folder, "--out")
        except loco_io.OutputPathError as e:
            raise ScenarioError(str(e)) from e


def check_memory(cfg: RunConfig, m: Master) -> None:
    """Refuse a run whose recorded signals would not fit in memory, with the figure."""
    try:
        loco_io.check_memory(m.recording_bytes(cfg.duration), f"duration {cfg.duration:g} s")
    except loco_io.ResourceLimitError as e:
        m.close()
        raise ScenarioError(str(e)) from e


def _out_folder(cfg: RunConfig) -> Path:
    if cfg.outputs.folder is not None:
        folder = Path(cfg.outputs.folder)
    else:
        runs = Path("runs")
        runs.mkdir(exist_ok=True)
        ignore = runs / ".gitignore"
        if not ignore.exists():  # keep default run folders out of version control
            loco_io.write_text(ignore, "# written by cosim.run: run outputs are not versioned\n*\n")
        folder = runs / datetime.now().strftime("%Y%m%d-%H%M%S-%f")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ScenarioError(
            f"--out {str(folder)!r}: cannot create the folder ({e.strerror or e})"
        ) from e
    loco_io.clean_stale_temporaries(folder)
    return folder


def run_experiment(cfg: RunConfig, progress: bool | None = None) -> dict:
    """Build, run, summarise and (optionally) write one experiment.

    Parameters
    ----------
    cfg
        The experiment.
    progress
        Show a progress bar; ``None`` shows one for runs longer than 5 s of simulated time.

    Returns
    -------
    dict
        ``{"settings", "info", "results", "files"}`` (also written to ``summary.json``).
    """
    from .outputs import write_outputs

    preflight(cfg)
    m, info = build_master(cfg)
    check_memory(cfg, m)
    existed = cfg.outputs.folder is not None and Path(cfg.outputs.folder).exists()
    folder = _out_folder(cfg) if cfg.outputs.write else None
    created = folder is not None and not existed
    w0 = time.perf_counter()
    try:
        res = m.run(cfg.duration, progress=cfg.duration > 5 if progress is None else progress)
    except BaseException:
        if created and folder is not None and not any(folder.iterdir()):
            folder.rmdir()  # nothing was written: leave no empty folder behind
        m.close()
        raise
    wall = time.perf_counter() - w0
    summary = {
        "settings": cfg.as_dict(),
        "info": info,
        "results": summarise(res, info, cfg, wall),
        "files": {},
    }
    plant_sim = getattr(m.components.get("plant"), "sim", None)
    if plant_sim is not None:  # the Exudyn solver's work, incl. recovered failures
        summary["results"]["plant_solver"] = plant_sim.solver_statistics()
    if folder is not None:
        summary["files"] = write_outputs(folder, res, info, summary, cfg)
    m.close()
    return summary
