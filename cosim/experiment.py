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

import loco_io

from .adapters import RobotPlant
from .controllers import CONTROLLERS, INITIAL_PHASES, ControllerContext, initial_phases
from .errors import RegistryError, ScenarioError
from .gait import Gait, default_gait
from .links import LinkSettings
from .master import Master
from .metrics import Distance, Falls, Heading, Track

__all__ = [
    "CONTROLLERS",
    "INITIAL_PHASES",
    "Outputs",
    "RunConfig",
    "Timing",
    "build_master",
    "initial_phases",
    "preflight",
    "run_experiment",
]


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
        A name of :data:`cosim.controllers.CONTROLLERS`: ``"cpg"`` (distributed, one
        oscillator per module, coupled over links) or the ``kind`` of a centralised controller
        of :mod:`oscillators.controllers` (``sinusoidal``, ``ffc``, ``tfc``, ``invsin``,
        ``neural``); the old names ``inverse`` and ``fourier`` are deprecated aliases.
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
        ``"random"`` (default): the CPG's oscillators start from phases drawn uniformly in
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
        try:  # a deprecated alias ("inverse") becomes its name ("invsin")
            object.__setattr__(self, "controller", CONTROLLERS.canonical(self.controller))
        except RegistryError as e:
            raise ScenarioError(str(e)) from None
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


def build_master(cfg: RunConfig):
    """Master with the controller(s), links, the Exudyn plant and the run's metrics.

    The controller comes from :data:`cosim.controllers.CONTROLLERS`; the metrics
    ``distance``, ``heading`` and ``falls`` (and what the controller adds, e.g. the CPG's
    ``phase_lag``) are observed by the master. Returns ``(master, info)``.
    """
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
    ctx = ControllerContext(
        master=m,
        names=tuple(names),
        nodes=tuple(nodes),
        edges=tuple(tuple(e) for e in edges),
        gait=gait,
        link=cfg.link,
        control_step=t.control_step,
        seed=cfg.seed,
        initial_phases=cfg.initial_phases,
    )
    info.update(CONTROLLERS.make(cfg.controller, ctx) or {})
    m.record("plant.q", "plant.position", "plant.heading", "plant.upright")
    m.add_metric("distance", Distance("plant.position"))
    m.add_metric("heading", Heading("plant.heading"))
    m.add_metric("falls", Falls("plant.upright"))
    m.add_metric("path", Track("plant.position", "plant.heading"))
    info["gait"] = gait.as_dict()
    return m, info


def _link_totals(links: dict) -> dict:
    """Totals over the links between module controllers (``*.pr`` sources) only."""
    sel = [v for k, v in links.items() if k.split("->")[0].endswith(".pr")]
    tot = {k: int(sum(v[k] for v in sel)) for k in ("sent", "delivered", "lost", "stale")}
    tot["loss_ratio"] = tot["lost"] / tot["sent"] if tot["sent"] else 0.0
    tot["n_links"] = len(sel)
    return tot


def summarise(master: Master, res, info: dict, cfg: RunConfig, wall: float) -> dict:
    """Distance (m), speed (cm/s), phase-lag errors (rad), link statistics, timing.

    The figures are the values of the master's metrics (:mod:`cosim.metrics`).
    """
    values = master.metric_values()
    dist = values["distance"]
    falls = master.metric("falls")
    out = {
        "distance_m": dist,
        "speed_cm_s": 100 * dist / cfg.duration,
        "path": values["path"],
        "final_position_m": master.metric("distance").p1.tolist(),
        "final_heading_rad": values["heading"],
        "upright_at_end": falls.upright,
        "falls": values["falls"],
        "wall_time_s": wall,
        "real_time_factor": cfg.duration / wall if wall > 0 else math.inf,
        "links": _link_totals(res.links),
        "links_per_edge": {k: v for k, v in res.links.items() if k.split("->")[0].endswith(".pr")},
    }
    if "phase_lag" in values:
        names = info["modules"]
        pairs = {"pairs": [[names[i], names[j]] for i, j in info["pairs"]]}
        out["phase_lag"] = pairs | values["phase_lag"]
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
    if cfg.link.delay >= cfg.duration:
        raise ScenarioError(
            f"link delay {cfg.link.delay:g} s is not shorter than the run ({cfg.duration:g} s): "
            f"no message would arrive; shorten the delay or lengthen --duration"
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
        if created and not any(folder.iterdir()):
            folder.rmdir()  # nothing was written: leave no empty folder behind
        m.close()
        raise
    wall = time.perf_counter() - w0
    summary = {
        "settings": cfg.as_dict(),
        "info": info,
        "results": summarise(m, res, info, cfg, wall),
        "files": {},
    }
    plant_sim = getattr(m.components.get("plant"), "sim", None)
    if plant_sim is not None:  # the Exudyn solver's work, incl. recovered failures
        summary["results"]["plant_solver"] = plant_sim.solver_statistics()
    if folder is not None:
        summary["files"] = write_outputs(folder, res, info, summary, cfg)
    m.close()
    return summary
