"""The thesis's controller tables (chapter 3) evolved and evaluated on the evaluation engine.

Four studies, one per controller family (``STUDIES``), each a list of :class:`Entry` (a
controller on a configuration, the thesis table it reproduces):

* ``"sine"`` -- the sinusoidal controller (eq. 3.1) on the five configurations: the best
  parameters (Tables 3.3-3.7, 3.9; the Lizard twice, two independent epochs as the thesis),
  their phase differences (3.8, 3.10) and the mean / SD speed of the best over ``trials``
  evaluations (Table 3.11).
* ``"fourier"`` -- ffc Minibot (3.14), tfc Minibot (3.15), ffc Y-bot (3.16), tfc Y-bot (3.17)
  and tfc Lizard (3.18), the last two with the first generation seeded above a speed
  threshold, and their speeds.
* ``"neural"`` -- the neural oscillator (homogeneous, 5 parameters) on the five
  configurations; the phase differences of the Tripod, Quadropod and Y-bot (3.23-3.25) and the
  5 x 5 cross-evaluation (Table 3.26) with the N/A (tipped over) and U/P (unstable phase)
  rules.
* ``"invsin"`` -- the inverse sinusoid (4 parameters): the Quadropod's phase differences (3.27)
  and the speeds of the five configurations (3.28).

Every evolution is the GA/ES hybrid (:func:`cosim.learning.evolution.evolve`) on an engine of
:mod:`cosim.learning.evaluation`, checkpointed per (study, entry) so a stopped run resumes
where it was, on any engine; the trials of a best controller are cached per cell. The
(R) choices (the thesis's text lost them) are the defaults of :class:`StudySettings`; see
``docs/thesis-tables.md``.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

import loco_io

from ..errors import CosimError, EvolutionError
from ._thesis_report import markdown_report
from ._thesis_tables import (
    THESIS,
    CellVerdict,
    cell_verdict,
    cross_table,
    lizard_axis_deg,
    lizard_gait,
    ordering,
    parameter_table,
    phase_pairs,
    sine_phase_differences,
    speed_summary,
)

__all__ = [
    "CONFIGURATIONS",
    "FULL_GENERATIONS",
    "STUDIES",
    "THESIS",
    "CellVerdict",
    "Entry",
    "StudyError",
    "StudySettings",
    "cell_verdict",
    "cross_table",
    "evaluate_trials",
    "evolve_entry",
    "lizard_axis_deg",
    "lizard_gait",
    "main",
    "markdown_report",
    "ordering",
    "parameter_table",
    "phase_pairs",
    "phase_table",
    "reference_trajectories",
    "run_study",
    "sine_phase_differences",
    "speed_summary",
]

#: The thesis's five configurations, in its order.
CONFIGURATIONS = ("minibot", "tripod", "quadropod", "ybot", "lizard")
#: (R) Generations of a full run: the thesis's count is lost in the source text.
FULL_GENERATIONS = 10

_LABELS = {
    "minibot": "Minibot",
    "tripod": "Tripod",
    "quadropod": "Quadropod",
    "ybot": "Y-bot",
    "lizard": "Lizard",
}


class StudyError(CosimError, ValueError):
    """A study asked for something that does not exist or does not fit its checkpoint."""


@dataclass(frozen=True)
class Entry:
    """One evolution of a study: a controller family on a configuration.

    Parameters
    ----------
    key : str
        Unique name within the study (file stem of its checkpoint and results).
    controller : str
        :class:`~cosim.learning.evaluation.GaitSpec` controller kind.
    morphology : str
        Configuration (built-in morphology).
    table : str
        The thesis table of its best parameters (``""``: none).
    seeded : bool
        First generation only from random candidates faster than ``seed_speed``.

    Each entry's evolution seed is the run seed plus the entry's position in its study, so
    the evolutions are independent (the second Lizard sine entry is the thesis's second,
    otherwise identical epoch).
    """

    key: str
    controller: str
    morphology: str
    table: str = ""
    seeded: bool = False


STUDIES: dict[str, tuple[Entry, ...]] = {
    "sine": (
        Entry("minibot", "sinusoidal", "minibot", "3.3"),
        Entry("tripod", "sinusoidal", "tripod", "3.4"),
        Entry("quadropod", "sinusoidal", "quadropod", "3.5"),
        Entry("ybot", "sinusoidal", "ybot", "3.6"),
        Entry("lizard", "sinusoidal", "lizard", "3.7"),
        Entry("lizard_2", "sinusoidal", "lizard", "3.9"),
    ),
    "fourier": (
        Entry("ffc_minibot", "ffc", "minibot", "3.14"),
        Entry("tfc_minibot", "tfc", "minibot", "3.15"),
        Entry("ffc_ybot", "ffc", "ybot", "3.16"),
        Entry("tfc_ybot", "tfc", "ybot", "3.17", seeded=True),
        Entry("tfc_lizard", "tfc", "lizard", "3.18", seeded=True),
    ),
    "neural": tuple(Entry(c, "neural", c) for c in CONFIGURATIONS),
    "invsin": tuple(Entry(c, "invsin", c) for c in CONFIGURATIONS),
}


@dataclass(frozen=True)
class StudySettings:
    """Settings of a study run (defaults: the full mode; (R) = reconstructed).

    Parameters
    ----------
    population : int
        Candidates per generation (thesis: 50 in simulation).
    generations : int
        Generations (R: :data:`FULL_GENERATIONS`, the thesis's count is lost).
    elites : int
        Elites carried unchanged (and mutated once each).
    duration : float
        Simulated time of one evaluation during the evolution, s (thesis: 10 s).
    eval_duration : float
        Simulated time of one evaluation of the best, s (Tables 3.26, 3.28: 100 s; Table
        3.11's is lost, R: 10 s as the evolution's).
    trials : int
        Evaluations of the best (thesis: 10).
    start_spread : float
        The best's trials start from joint angles perturbed within +- this, rad (R: 0.05);
        the evolution starts unperturbed.
    seed : int
        Run seed (each entry's evolution adds its position in the study).
    seed_speed : float
        Threshold of a seeded first generation, cm/s (R: 0.5; the thesis's is lost).
    max_seed_tries : int
        Evaluations allowed for seeding the first generation.
    phase_sd_max : float
        A trial's phase is unstable when the SD of any module pair's phase difference is
        above this, rad (R: 0.5; the thesis's threshold is lost).
    phase_settle : float
        The phase analysis starts this long into a trial, s (R: 10 s; the thesis's
        morphology-dependent gaits settle within the first 5-10 s).
    min_amplitude : float
        A module oscillating less than this (rad) has no meaningful phase: its pairs are left
        out of the unstable-phase rule and marked in the phase tables (R: 0.05 rad).
    min_fraction : float
        N/A and U/P apply when at least this fraction of the trials tipped over / were
        unstable (thesis: 4 of 10).
    """

    population: int = 50
    generations: int = FULL_GENERATIONS
    elites: int = 2
    duration: float = 10.0
    eval_duration: float = 10.0
    trials: int = 10
    start_spread: float = 0.05
    seed: int = 0
    seed_speed: float = 0.5
    max_seed_tries: int = 1000
    phase_sd_max: float = 0.5
    phase_settle: float = 10.0
    min_amplitude: float = 0.05
    min_fraction: float = 0.4

    def __post_init__(self) -> None:
        for name in ("population", "generations", "trials", "max_seed_tries"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise StudyError(f"StudySettings.{name} must be an integer >= 1")
        for name in ("duration", "eval_duration", "phase_sd_max"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise StudyError(f"StudySettings.{name} must be > 0, got {v!r}")
        if not (self.phase_settle >= 0 and self.min_amplitude >= 0):
            raise StudyError(
                f"StudySettings needs phase_settle >= 0 ({self.phase_settle}) and "
                f"min_amplitude >= 0 ({self.min_amplitude})"
            )
        if not 0 < self.min_fraction <= 1:
            raise StudyError(f"StudySettings.min_fraction must be in (0, 1]: {self.min_fraction}")

    @classmethod
    def full(cls, study: str) -> StudySettings:
        """The documented full mode of ``study`` (100 s trials for neural and invsin)."""
        _entries(study)
        return cls(eval_duration=100.0 if study in ("neural", "invsin") else 10.0)

    @classmethod
    def short(cls, study: str) -> StudySettings:
        """The CI mode: population 4, 1 generation, 1 s evaluations, 2 trials."""
        _entries(study)
        return cls(
            population=4,
            generations=1,
            elites=1,
            duration=1.0,
            eval_duration=1.0,
            trials=2,
            seed_speed=0.01,
            max_seed_tries=40,
            phase_settle=0.25,
        )

    @property
    def min_count(self) -> int:
        """Trials that make a cell N/A or U/P: ``ceil(min_fraction * trials)`` (10 -> 4)."""
        return max(1, math.ceil(self.min_fraction * self.trials - 1e-9))


def _entries(study: str) -> tuple[Entry, ...]:
    if study not in STUDIES:
        raise StudyError(f"unknown study {study!r}; the studies are {', '.join(STUDIES)}")
    return STUDIES[study]


# ---------------------------------------------------------------------- tasks and runs
def _gait_spec(controller: str, morphology: str, duration: float, spread: float, settle=None):
    from cosim.learning.evaluation import GaitSpec

    phases = {} if settle is None else {"phase_metrics": True, "phase_settle": settle}
    return GaitSpec(
        morphology=morphology,
        controller=controller,
        duration=duration,
        start_spread=spread,
        **phases,
    )


def _task(controller: str, morphology: str, duration: float, spread=0.0, settle=None):
    from cosim.learning.evaluation import GaitTask

    return GaitTask.build(_gait_spec(controller, morphology, duration, spread, settle))


def evolve_entry(
    study: str,
    entry: Entry,
    settings: StudySettings,
    engine,
    folder: str | Path,
    progress: bool = False,
) -> dict:
    """Evolve (or resume, or reload) ``entry``; its best parameters and history.

    The checkpoint is ``folder/checkpoints/<study>_<key>.json``: a stopped run resumes from
    it (on any engine), a finished one returns at once.

    Returns
    -------
    dict
        ``names``, ``params`` (the best vector), ``best_distance_m``, ``best_speed_cm_s``
        (over ``settings.duration``), ``history``, ``evaluations``, ``wall_time_s`` (this
        process), ``seed``.
    """
    from cosim.learning.evolution import EvolutionSettings, GeneSpace, evolve

    task = _task(entry.controller, entry.morphology, settings.duration)
    threshold = settings.seed_speed / 100 * settings.duration if entry.seeded else None
    evo_settings = EvolutionSettings(
        population=settings.population,
        elites=settings.elites,
        generations=settings.generations,
        seed=settings.seed + STUDIES[study].index(entry),
        seed_threshold=threshold,
        max_seed_tries=max(settings.max_seed_tries, settings.population),
    )
    path = Path(folder) / "checkpoints" / f"{study}_{entry.key}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    res = evolve(
        task,
        GeneSpace(task.names, task.lower, task.upper),
        evo_settings,
        path,
        progress=progress,
        engine=engine,
    )
    return {
        "names": list(task.names),
        "modules": list(task.modules),
        "params": res.best_genome.tolist(),
        "best_distance_m": res.best_fitness,
        "best_speed_cm_s": 100 * res.best_fitness / settings.duration,
        "history": res.history,
        "evaluations": res.evaluations,
        "wall_time_s": time.perf_counter() - t0,
        "seed": evo_settings.seed,
        "seed_threshold_m": threshold,
    }


def evaluate_trials(
    controller: str,
    morphology: str,
    params: Sequence[float] | Sequence[Sequence[float]],
    settings: StudySettings,
    engine,
    cache: str | Path | Sequence[str | Path | None] | None = None,
    phases: bool = False,
    index: int | Sequence[int] = 0,
) -> list:
    """``settings.trials`` evaluations of ``params`` (perturbed starts), as records.

    Trial ``t`` is the candidate ``(settings.seed, generation 0, index, trial t)``: its start
    perturbation depends on that identity only, so the records are the same on any engine.
    With ``cache`` the records are kept in that JSON file and reused when the controller,
    morphology, parameters and settings are the same.

    Several cells of one robot and controller kind (the cross-evaluation's row) are one
    batch: ``params`` a list of vectors, ``cache`` and ``index`` one per vector; the result
    is then a list of record lists, the cached cells read back, the others evaluated
    together.
    """
    from cosim.learning.evaluation import Candidate, EvaluationRecord

    many = bool(len(params)) and isinstance(params[0], Sequence | np.ndarray)
    vectors = list(params) if many else [params]
    caches = list(cache) if many and cache is not None else [cache] * len(vectors)
    indices = [int(i) for i in index] if not isinstance(index, int) else [index] * len(vectors)
    if not (len(caches) == len(indices) == len(vectors)):
        raise StudyError("evaluate_trials: one cache and one index per parameter vector")
    out: list[list | None] = [None] * len(vectors)
    keys = []
    for k, (vec, path) in enumerate(zip(vectors, caches, strict=True)):
        key = {
            "controller": controller,
            "morphology": morphology,
            "params": [float(p) for p in vec],
            "index": indices[k],
            "duration": settings.eval_duration,
            "trials": settings.trials,
            "start_spread": settings.start_spread,
            "seed": settings.seed,
            "phases": phases,
        }
        keys.append(key)
        if path is not None and Path(path).exists():
            saved = loco_io.read_json(path, "trial cache", StudyError)
            if saved.get("key") == key:
                out[k] = [EvaluationRecord.from_dict(r) for r in saved["records"]]
    todo = [k for k in range(len(vectors)) if out[k] is None]
    if todo:
        settle = settings.phase_settle if phases else None
        if phases and not settle < settings.eval_duration:
            raise StudyError(
                f"StudySettings.phase_settle ({settle} s) must be shorter than the trials "
                f"(eval_duration {settings.eval_duration} s)"
            )
        task = _task(controller, morphology, settings.eval_duration, settings.start_spread, settle)
        cands = [
            Candidate(tuple(keys[k]["params"]), settings.seed, 0, indices[k], t)
            for k in todo
            for t in range(settings.trials)
        ]
        records = engine.evaluate(task, cands, desc=f"{controller} on {morphology}")
        for j, k in enumerate(todo):
            out[k] = records[j * settings.trials : (j + 1) * settings.trials]
            if caches[k] is not None:
                path = Path(caches[k])
                path.parent.mkdir(parents=True, exist_ok=True)
                loco_io.write_json(path, {"key": keys[k], "records": [r.to_dict() for r in out[k]]})
    return out if many else out[0]


# ---------------------------------------------------------------------- output files
def _csv(path: Path, header: Sequence[str], rows) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with loco_io.open_atomic(path) as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def _json(path: Path, data: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    return loco_io.write_json(path, data)


def _speed_rows(speeds: dict[str, dict], thesis: dict | None) -> list[list]:
    rows = []
    for key, s in speeds.items():
        t = (thesis or {}).get(key)
        rows.append(
            [
                key,
                f"{s['mean_cm_s']:.3f}",
                f"{s['sd_cm_s']:.3f}",
                "lost" if t is None else f"{t[0]:.2f}",
                "lost" if t is None else f"{t[1]:.2f}",
                ";".join(s["failures"]),
            ]
        )
    return rows


def _save_figure(fig, path: Path, dpi: int) -> None:
    """Lay out, write atomically as PNG (making the folder) and close a study figure."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    loco_io.save_figure(fig, path, dpi=dpi, format="png")
    plt.close(fig)


def _speed_figure(
    path: Path,
    speeds: dict[str, dict],
    thesis: dict | None,
    title: str,
    labels: dict[str, str] | None = None,
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(speeds)
    x = np.arange(len(keys))
    fig, ax = plt.subplots(figsize=(max(5.0, 1.2 * len(keys) + 2), 3.6))
    ax.bar(
        x - 0.2,
        [speeds[k]["mean_cm_s"] for k in keys],
        0.4,
        yerr=[speeds[k]["sd_cm_s"] for k in keys],
        capsize=3,
        label="ours",
    )
    if thesis:
        tv = [thesis.get(k) for k in keys]
        ax.bar(
            x + 0.2,
            [t[0] if t else 0 for t in tv],
            0.4,
            yerr=[t[1] if t else 0 for t in tv],
            capsize=3,
            label="thesis",
            color="grey",
        )
    ax.set_xticks(x, [(labels or {}).get(k, k) for k in keys], rotation=20, fontsize=8)
    ax.set(ylabel="speed (cm/s), mean +- SD", title=title)
    ax.legend(frameon=False)
    _save_figure(fig, path, dpi=120)


def _history_figure(path: Path, run: _Run) -> None:
    """Best and mean speed per generation of every evolution of a study (is it converged?)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    scale = 100.0 / run.settings.duration  # m per evaluation -> cm/s
    for e in run.entries():
        h = run.best[e.key]["history"]
        g = [x["generation"] for x in h]
        axes[0].plot(g, [scale * x["best_fitness"] for x in h], marker="o", ms=3, label=e.key)
        axes[1].plot(g, [scale * x["mean_fitness"] for x in h], marker="o", ms=3, label=e.key)
    for ax, what in zip(axes, ("best", "population mean"), strict=True):
        ax.set(xlabel="generation", ylabel="speed (cm/s)", title=f"{what} per generation")
        ax.set_ylim(bottom=0)
    axes[1].legend(fontsize=8, frameon=False, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.suptitle(f"{run.study}: the evolutions ({run.settings.duration:g} s evaluations)")
    _save_figure(fig, path, dpi=110)


def _write_parameter_tables(out: Path, stem: str, best: dict[str, dict], entries) -> dict:
    tables = {}
    rows = []
    for e in entries:
        if e.key not in best:
            continue
        b = best[e.key]
        t = parameter_table(b["names"], b["params"])
        tables[e.key] = {"thesis_table": e.table, "thesis_values": "lost", **t}
        for p, vals in zip(t["parameters"], t["values"], strict=True):
            for m, v in zip(t["modules"], vals, strict=True):
                if v is not None:
                    rows.append([e.key, e.table, p, m, f"{v:.6g}"])
    _csv(out / f"{stem}.csv", ["entry", "thesis_table", "parameter", "module", "value"], rows)
    return tables


def phase_table(metrics: dict, min_amplitude: float = 0.0) -> dict:
    """One trial's phase table: per module pair the mean and SD of the phase difference.

    Returns
    -------
    dict
        ``pairs``: ``{"a-b": {"mean_rad", "sd_rad", "moving"}}`` (``moving``: both modules
        oscillate at least ``min_amplitude`` rad; the others' phases mean little),
        ``frequency_hz`` of the gait, ``note`` (why there are no pairs, or ``None``).
    """
    phase = metrics.get("phase")
    if not phase:
        note = metrics.get("phase_note") or "no phase measurement in the record"
        return {"pairs": {}, "frequency_hz": None, "note": note}
    kept = phase_pairs(metrics, min_amplitude) or {}
    pairs = {
        k: {"mean_rad": v["mean_rad"], "sd_rad": v["sd_rad"], "moving": k in kept}
        for k, v in phase["pairs"].items()
    }
    return {"pairs": pairs, "frequency_hz": phase.get("frequency_hz"), "note": None}


def _phase_rows(key: str, table: dict) -> list[list]:
    return [
        [
            key,
            p,
            f"{math.degrees(v['mean_rad']):.2f}",
            f"{math.degrees(v['sd_rad']):.2f}",
            int(v["moving"]),
        ]
        for p, v in table["pairs"].items()
    ]


_PHASE_HEADER = ["robot", "pair", "mean_deg", "sd_deg", "both_moving"]


# ---------------------------------------------------------------------- the studies
@dataclass
class _Run:
    study: str
    out: Path
    settings: StudySettings
    engine: Any
    configs: tuple[str, ...]
    progress: bool = False
    log: Callable[[str], None] = print
    best: dict[str, dict] = field(default_factory=dict)

    def entries(self) -> list[Entry]:
        return [e for e in STUDIES[self.study] if e.morphology in self.configs]

    def evolve_all(self) -> None:
        for e in self.entries():
            self.log(f"[{self.study}] evolving {e.controller} on {e.morphology} ({e.key})")
            b = evolve_entry(self.study, e, self.settings, self.engine, self.out, self.progress)
            self.best[e.key] = b
            _json(self.out / "best" / f"{self.study}_{e.key}.json", {"entry": asdict(e), **b})
            self.log(
                f"[{self.study}] {e.key}: best {b['best_speed_cm_s']:.2f} cm/s after "
                f"{b['evaluations']} evaluations ({b['wall_time_s']:.0f} s here)"
            )

    def cache(self, e: Entry, robot: str) -> Path:
        return self.out / "trials" / f"{self.study}_{e.key}_on_{robot}.json"

    def trials(self, e: Entry, robot: str, phases: bool = False) -> list:
        params = self.best[e.key]["params"]
        return evaluate_trials(
            e.controller,
            robot,
            params,
            self.settings,
            self.engine,
            self.cache(e, robot),
            phases,
            STUDIES[self.study].index(e),
        )

    def row(self, robot: str, entries: Sequence[Entry], phases: bool = False) -> list[list]:
        """Every entry's best on ``robot`` as one batch (one controller kind)."""
        return evaluate_trials(
            entries[0].controller,
            robot,
            [self.best[e.key]["params"] for e in entries],
            self.settings,
            self.engine,
            [self.cache(e, robot) for e in entries],
            phases,
            [STUDIES[self.study].index(e) for e in entries],
        )

    def speeds(self, phases: bool = False) -> tuple[dict[str, dict], dict[str, list]]:
        speeds, records = {}, {}
        for e in self.entries():
            rec = self.trials(e, e.morphology, phases)
            records[e.key] = rec
            speeds[e.key] = speed_summary(rec, self.settings.eval_duration)
        return speeds, records


def _common_summary(run: _Run) -> dict:
    return {
        "study": run.study,
        "settings": asdict(run.settings),
        "configs": list(run.configs),
        "engine": run.engine.describe(),
        "best": {
            k: {x: b[x] for x in ("names", "params", "best_speed_cm_s", "evaluations", "seed")}
            for k, b in run.best.items()
        },
    }


def _sine(run: _Run) -> dict:
    out, entries = run.out, run.entries()
    params = _write_parameter_tables(out, "sine_parameters", run.best, entries)
    phases = {
        e.key: sine_phase_differences(run.best[e.key]["names"], run.best[e.key]["params"])
        for e in entries
    }
    _csv(
        out / "sine_phase_differences.csv",
        ["entry", "pair", "phase_difference_deg"],
        [[k, p, f"{math.degrees(v):.2f}"] for k, d in phases.items() for p, v in d.items()],
    )
    speeds, _ = run.speeds()
    thesis = THESIS["3.11"]
    _csv(
        out / "table_3_11.csv",
        ["entry", "mean_cm_s", "sd_cm_s", "thesis_mean_cm_s", "thesis_sd_cm_s", "failures"],
        _speed_rows(speeds, thesis),
    )
    ours = {k: s["mean_cm_s"] for k, s in speeds.items()}
    gaits = {
        e.key: lizard_gait(speeds[e.key]["direction_deg"])
        for e in entries
        if e.morphology == "lizard"
    }
    told = {"lizard": "forward", "lizard_2": "lateral"}
    labels = {k: f"{k}\nours {g}, thesis {told[k]}" for k, g in gaits.items()}
    _speed_figure(
        out / "table_3_11.png", speeds, thesis, "Table 3.11: sinusoidal controller", labels
    )
    summary = _common_summary(run) | {
        "parameter_tables": params,
        "phase_differences_rad": phases,
        "table_3_11": {k: speeds[k] | {"thesis": thesis.get(k)} for k in speeds},
        "ordering": ordering(ours, {k: v[0] for k, v in thesis.items()}),
        "lizard_gaits": gaits,
        "lizard_note": "thesis: two identical epochs gave a forward gait (4.57 cm/s, row "
        "'lizard') and a lateral one (5.28, row 'lizard_2'); ours: two evolutions with "
        "different seeds, each classified by its trial-0 displacement against the spine "
        "axis (lizard_gaits)",
    }
    _json(out / "sine_tables.json", summary)
    return summary


def reference_trajectories(
    controller: str, morphology: str, params: Sequence[float], duration: float, dt: float = 0.01
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Open-loop set-points of a periodic controller (thesis Figs. 3.11-3.14), rad.

    Returns ``(t, u, modules)`` with ``u`` of shape ``(steps, modules)``; the compiled
    controller's servo-safe step, no robot.
    """
    from oscillators.controllers import ServoLimits

    task = _task(controller, morphology, duration)
    ctrl = task.spec.make_controller(task.modules)
    inst = ctrl.make_instance(np.asarray(params, dtype=float), ServoLimits())
    n = int(round(duration / dt))
    u = np.array([inst.step(dt, None).copy() for _ in range(n)])  # step returns a view
    return dt * np.arange(n), u, task.modules  # the k-th step evaluates at t = k dt


def _trajectory_figure(path: Path, run: _Run, entries: Sequence[Entry], duration: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(entries), 1, figsize=(8, 2.2 * len(entries)), squeeze=False)
    for ax, e in zip(axes[:, 0], entries, strict=True):
        t, u, modules = reference_trajectories(
            e.controller, e.morphology, run.best[e.key]["params"], duration
        )
        for k, m in enumerate(modules):
            ax.plot(t, np.degrees(u[:, k]), label=m)
        ax.set(ylabel="set-point (deg)", title=f"{e.key} (thesis Table {e.table})")
        ax.legend(fontsize=7, frameon=False, loc="center left", bbox_to_anchor=(1.01, 0.5))
    axes[-1, 0].set_xlabel("time (s)")
    _save_figure(fig, path, dpi=110)


def _fourier(run: _Run) -> dict:
    out, entries = run.out, run.entries()
    params = _write_parameter_tables(out, "fourier_parameters", run.best, entries)
    _trajectory_figure(out / "fourier_trajectories.png", run, entries, 2.0)
    speeds, _ = run.speeds()
    _csv(
        out / "fourier_speeds.csv",
        ["entry", "mean_cm_s", "sd_cm_s", "thesis_mean_cm_s", "thesis_sd_cm_s", "failures"],
        _speed_rows(speeds, None),
    )
    sine = THESIS["3.11"]
    _speed_figure(
        out / "fourier_speeds.png",
        speeds,
        None,
        "Fourier controllers (thesis speeds lost in the extraction)",
    )
    summary = _common_summary(run) | {
        "parameter_tables": params,
        "speeds": {
            e.key: speeds[e.key]
            | {
                "thesis_table": e.table,
                "thesis": None,
                "seeded": e.seeded,
                "sine_thesis_same_robot": sine.get(e.morphology),
            }
            for e in entries
        },
    }
    _json(out / "fourier_tables.json", summary)
    return summary


def _neural(run: _Run) -> dict:
    out, s = run.out, run.settings
    entries = {e.key: e for e in run.entries()}
    verdicts: dict[tuple[str, str], CellVerdict] = {}
    records: dict[tuple[str, str], list] = {}
    for robot in run.configs:  # one batch per robot: its five controllers x the trials
        row = run.row(robot, [entries[c] for c in run.configs], phases=True)
        for ctrl, rec in zip(run.configs, row, strict=True):
            records[(robot, ctrl)] = rec
            verdicts[(robot, ctrl)] = cell_verdict(rec, s.eval_duration, s)
    table = cross_table(verdicts, run.configs)
    thesis = THESIS["3.26"]
    rows = []
    for robot in run.configs:
        for ctrl in run.configs:
            v, t = verdicts[(robot, ctrl)], thesis[robot][ctrl]
            rows.append(
                [
                    robot,
                    ctrl,
                    v.status,
                    f"{v.mean_cm_s:.3f}",
                    f"{v.sd_cm_s:.3f}",
                    v.tipped,
                    v.unstable,
                    t if isinstance(t, str) else f"{t[0]:.2f}",
                    "" if isinstance(t, str) else f"{t[1]:.2f}",
                ]
            )
    _csv(
        out / "table_3_26.csv",
        [
            "robot",
            "controller",
            "status",
            "mean_cm_s",
            "sd_cm_s",
            "tipped_trials",
            "unstable_trials",
            "thesis_mean_cm_s",
            "thesis_sd_cm_s",
        ],
        rows,
    )
    _cross_figure(out / "table_3_26.png", verdicts, run.configs)
    phase_tables, phase_rows = {}, []
    for robot, tab in (
        ("tripod", "3.23"),
        ("quadropod", "3.24"),
        ("ybot", "3.25"),
        ("minibot", ""),
        ("lizard", ""),
    ):
        if robot not in run.configs:
            continue
        t = phase_table(records[(robot, robot)][0].metrics, s.min_amplitude)
        phase_tables[robot] = {
            "thesis_table": tab,
            "thesis_values": "lost" if tab else "none (text only, values lost)",
            "trial": 0,
            **t,
        }
        phase_rows += _phase_rows(robot, t)
    _csv(out / "neural_phase_differences.csv", _PHASE_HEADER, phase_rows)
    summary = _common_summary(run) | {
        "table_3_26": table,
        "thesis_3_26": {
            "cells": thesis,
            "robot_average_cm_s": THESIS["3.26_robot_average"],
            "controller_average_cm_s": THESIS["3.26_controller_average"],
            "stable_off_diagonal": list(THESIS["3.26_stable_off_diagonal"]),
        },
        "phase_tables": phase_tables,
        "rules": {
            "na_min_trials": s.min_count,
            "unstable_min_trials": s.min_count,
            "phase_sd_max_rad": s.phase_sd_max,
        },
    }
    _json(out / "neural_tables.json", summary)
    return summary


def _cross_figure(path: Path, verdicts, configs) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(configs)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    thesis = THESIS["3.26"]
    for ax, which in zip(axes, ("ours", "thesis"), strict=True):
        grid = np.zeros((n, n))
        for i, r in enumerate(configs):
            for j, c in enumerate(configs):
                if which == "ours":
                    v = verdicts[(r, c)]
                    text = v.status if not v.stable else f"{v.mean_cm_s:.2f}\n±{v.sd_cm_s:.2f}"
                    grid[i, j] = v.mean_cm_s if v.stable else np.nan
                else:
                    t = thesis[r][c]
                    text = t if isinstance(t, str) else f"{t[0]:.2f}\n±{t[1]:.2f}"
                    grid[i, j] = np.nan if isinstance(t, str) else t[0]
                ax.text(j, i, text, ha="center", va="center", fontsize=8)
        ax.imshow(grid, cmap="Greens", vmin=0)
        labels = [_LABELS[c] for c in configs]
        ax.set_xticks(range(n), labels, rotation=30)
        ax.set_yticks(range(n), labels)
        ax.set(xlabel="controller evolved on", ylabel="robot", title=f"Table 3.26 ({which})")
    _save_figure(fig, path, dpi=120)


def _invsin(run: _Run) -> dict:
    out = run.out
    params = _write_parameter_tables(out, "invsin_parameters", run.best, run.entries())
    speeds, records = run.speeds(phases=True)
    thesis = THESIS["3.28"]
    _csv(
        out / "table_3_28.csv",
        ["entry", "mean_cm_s", "sd_cm_s", "thesis_mean_cm_s", "thesis_sd_cm_s", "failures"],
        _speed_rows(speeds, thesis),
    )
    _speed_figure(out / "table_3_28.png", speeds, thesis, "Table 3.28: inverse sinusoid")
    phases = {k: phase_table(r[0].metrics, run.settings.min_amplitude) for k, r in records.items()}
    _csv(
        out / "invsin_phase_differences.csv",
        _PHASE_HEADER,
        [row for k, t in phases.items() for row in _phase_rows(k, t)],
    )
    ours = {k: s["mean_cm_s"] for k, s in speeds.items()}
    summary = _common_summary(run) | {
        "parameter_tables": params,
        "table_3_28": {k: speeds[k] | {"thesis": thesis.get(k)} for k in speeds},
        "ordering": ordering(ours, {k: v[0] for k, v in thesis.items()}),
        "table_3_27": {"thesis_values": "lost", "trial": 0, **phases.get("quadropod", {})},
        "phase_tables": phases,
        "thesis_text_phases_deg": {
            "minibot head-tail": THESIS["invsin_minibot_phase_deg"],
            "tripod m2 vs m1, m3": THESIS["invsin_tripod_m2_phase_deg"],
        },
    }
    _json(out / "invsin_tables.json", summary)
    return summary


_BUILDERS = {"sine": _sine, "fourier": _fourier, "neural": _neural, "invsin": _invsin}


def _check_configs(study: str, configs: Sequence[str]) -> tuple[str, ...]:
    entries = _entries(study)
    bad = [c for c in configs if c not in CONFIGURATIONS]
    if bad or not configs:
        raise StudyError(
            f"configurations {bad or list(configs)} are not among {', '.join(CONFIGURATIONS)}"
        )
    if not any(e.morphology in configs for e in entries):
        raise StudyError(
            f"study {study!r} has no entry on {', '.join(configs)} (its configurations: "
            f"{', '.join(sorted({e.morphology for e in entries}))})"
        )
    return tuple(c for c in CONFIGURATIONS if c in configs)


def run_study(
    study: str,
    out_dir: str | Path,
    settings: StudySettings,
    engine,
    configs: Sequence[str] = CONFIGURATIONS,
    progress: bool = False,
    log: Callable[[str], None] = print,
) -> dict:
    """Evolve every entry of ``study`` on ``configs``, evaluate the bests, write the tables.

    Resumable: evolutions continue from their checkpoints, finished trials are read from
    their caches (``out_dir/checkpoints``, ``out_dir/trials``). Returns the JSON summary
    (also written to ``out_dir/<study>_tables.json``, and as a Markdown page to
    ``out_dir/<study>_tables.md``).
    """
    configs = _check_configs(study, configs)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    loco_io.clean_stale_temporaries(out)
    run = _Run(study, out, settings, engine, configs, progress, log)
    t0 = time.perf_counter()
    run.evolve_all()
    _history_figure(out / f"{study}_evolution.png", run)
    summary = _BUILDERS[study](run)
    summary["wall_time_s"] = time.perf_counter() - t0
    _json(out / f"{study}_tables.json", summary)
    loco_io.write_text(out / f"{study}_tables.md", markdown_report(summary))
    return summary


# ---------------------------------------------------------------------- command line
def _configs_argument(text: str) -> tuple[str, ...]:
    names = CONFIGURATIONS if text == "all" else tuple(t.strip() for t in text.split(",") if t)
    bad = [n for n in names if n not in CONFIGURATIONS]
    if bad or not names:
        raise argparse.ArgumentTypeError(
            f"{text!r}: configurations are 'all' or a comma list of {', '.join(CONFIGURATIONS)}"
        )
    return names


def parser(study: str, description: str) -> argparse.ArgumentParser:
    """The command line of a thesis-table example (engine flags included, Dask by default)."""
    from cosim.learning.evaluation import add_engine_arguments

    p = loco_io.ArgumentParser(description=description)
    p.add_argument(
        "--out", type=Path, default=None, help="output folder (default out/<study>/<mode>)"
    )
    p.add_argument("--short", action="store_true", help="CI mode: seconds (population 4, ...)")
    p.add_argument(
        "--configs",
        type=_configs_argument,
        default=CONFIGURATIONS,
        help="'all' (default) or a comma list of " + ", ".join(CONFIGURATIONS),
    )
    p.add_argument(
        "--generations",
        type=loco_io.integer_argument(1),
        default=None,
        help=f"generations (full mode: {FULL_GENERATIONS}, R)",
    )
    p.add_argument(
        "--population",
        type=loco_io.integer_argument(3),
        default=None,
        help="population (full mode: 50, thesis)",
    )
    p.add_argument(
        "--trials",
        type=loco_io.integer_argument(1),
        default=None,
        help="evaluations of each best (full mode: 10, thesis)",
    )
    p.add_argument("--seed", type=loco_io.integer_argument(0), default=0, help="run seed (0)")
    p.add_argument("--progress", action="store_true", help="progress bars")
    add_engine_arguments(p, default="dask")
    p.set_defaults(study=study)
    return p


def main(study: str, argv: Sequence[str] | None = None, description: str = "") -> int:
    """Run a study (or ``"all"`` of them, one after the other) from the command line.

    Returns the exit status (2: bad input, reported in one line before anything is written).
    With ``study="all"`` each study writes into ``<out>/<study>`` and a study without an
    entry on ``--configs`` (Fourier on the Tripod) is skipped.
    """
    from cosim.learning.evaluation import EvaluationError, engine_from_args

    p = parser(study, description or f"thesis tables: {study}")
    args = p.parse_args(argv)
    studies = list(STUDIES) if study == "all" else [study]
    mode = "short" if args.short else "full"
    out = args.out if args.out is not None else Path("out") / f"thesis_{study}" / mode
    over = {
        k: getattr(args, k)
        for k in ("generations", "population", "trials")
        if getattr(args, k) is not None
    }
    plan = []
    try:
        loco_io.check_output_folder(out)
        for name in studies:
            settings = StudySettings.short(name) if args.short else StudySettings.full(name)
            settings = replace(settings, seed=args.seed, **over)
            if 2 * settings.elites >= settings.population:
                settings = replace(settings, elites=(settings.population - 1) // 2)
            if study == "all" and not any(e.morphology in args.configs for e in STUDIES[name]):
                continue
            _check_configs(name, args.configs)
            plan.append((name, settings, out / name if study == "all" else out))
    except (loco_io.LocoIOError, StudyError) as exc:
        p.error(str(exc))
    engine = engine_from_args(p, args, progress=args.progress)
    try:
        with engine:
            for name, settings, folder in plan:
                summary = run_study(name, folder, settings, engine, args.configs, args.progress)
                print(
                    f"{name}: tables in {folder} ({summary['wall_time_s']:.0f} s on "
                    f"{summary['engine']})"
                )
    except (StudyError, EvolutionError, EvaluationError) as exc:
        print(f"{p.prog}: error: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":  # python -m cosim.studies.thesis {sine,fourier,neural,invsin,all} ...
    if len(sys.argv) < 2 or sys.argv[1] not in (*STUDIES, "all"):
        sys.exit(
            f"usage: python -m cosim.studies.thesis {{{','.join(STUDIES)},all}} [flags] "
            "(--help after the study lists them)"
        )
    sys.exit(main(sys.argv[1], sys.argv[2:]))
