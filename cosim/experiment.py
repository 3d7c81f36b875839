"""One robot experiment: a controller, links and an Exudyn plant in the master, summarised.

:func:`run_experiment` is the library function behind ``python -m cosim.run`` and scenario
files: build (robot, controller components, links, plant) -> simulate -> summarise -> write
(time series CSV + NPZ, JSON summary with every setting, PNG plots).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field, replace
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


@dataclass(frozen=True)
class Outputs:
    """What to write. ``folder=None`` means ``runs/<timestamp>``; ``write=False`` nothing."""

    folder: str | None = None
    plot: bool = True
    video: bool = False
    write: bool = True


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
    timing: Timing = field(default_factory=Timing)
    outputs: Outputs = field(default_factory=Outputs)

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLERS:
            raise ScenarioError(f"controller must be one of {CONTROLLERS}, got {self.controller!r}")
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ScenarioError(f"duration must be > 0 s, got {self.duration!r}")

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
        x0 = net.initial_state(phi=0.0, r=0.0, x=0.0)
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
    from oscillators.analysis import phase_differences, phases_from_states

    names = info["modules"]
    t = res[f"{names[0]}.pr"][0]
    phi = np.column_stack([res[f"{n}.pr"][1][:, 0] for n in names])
    lock = phase_differences(phases_from_states(t, phi), info["pairs"], info["desired_lags"])
    sel = (t >= lock.window[0]) & (t <= lock.window[1])
    dev = np.abs(np.angle(np.exp(1j * (lock.differences[sel] - np.asarray(info["desired_lags"])))))
    return {
        "pairs": [[names[i], names[j]] for i, j in info["pairs"]],
        "window_s": list(lock.window),
        "mean_abs_error_rad": float(dev.mean()),
        "max_abs_error_rad": float(dev.max()),
        "per_pair_mean_error_rad": np.abs(lock.error).tolist(),
        "per_pair_sd_rad": lock.circular_sd.tolist(),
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
    t, pos = res["plant.position"]
    d = pos[-1, :2] - pos[0, :2]
    dist = float(np.hypot(*d))
    out = {
        "distance_m": dist,
        "speed_cm_s": 100 * dist / cfg.duration,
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
    folder.mkdir(parents=True, exist_ok=True)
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

    if cfg.outputs.video:
        cfg = replace(cfg, outputs=replace(cfg.outputs, video=True))
    m, info = build_master(cfg)
    w0 = time.perf_counter()
    res = m.run(cfg.duration, progress=cfg.duration > 5 if progress is None else progress)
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
    if cfg.outputs.write:
        folder = _out_folder(cfg)
        summary["files"] = write_outputs(folder, res, info, summary, cfg)
    m.close()
    return summary
