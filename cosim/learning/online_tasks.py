"""The paper's online searches as tasks of the evaluation engine (paper 5.3-5.6).

Three kinds of work, each a picklable task for any engine of :mod:`cosim.learning.evaluation`
(serial, local processes, Dask) with results that do not depend on the engine:

* :class:`PowellRun`: one whole online Powell run (:func:`cosim.learning.online.powell_online`)
  on a moving robot is ONE candidate; its identity ``(run_seed, generation, index = repeat,
  trial)`` seeds the random initial CPG phases and the random start, so the paper's six
  repeats are six candidates of one batch running in parallel on the workers. The record's
  fitness is the final speed (m/s); its metrics hold the paper's Table 1/3/4 columns
  (``v_max_cm_s``, ``t_max_min``, ``v_final_cm_s``, ``t_final_min``, robot time), the
  evaluations, the best and final parameters and the whole evaluation log. With ``log_dir``
  every run writes its JSON evaluation log after each evaluation: a killed run replays it and
  goes on (see :mod:`cosim.learning.online`).
* :class:`RestEvaluation`: one parameter vector evaluated on a robot started from rest (the
  oscillators at seeded random phases, every amplitude 0): the parameters are applied at
  t = 0, the robot settles ``settle_s`` (7 s) and the speed is measured over ``window_s``
  (8 s). The upload phase is left out: from rest there is no old gait to keep running, the
  robot would only stand still for 8 s. Independent candidates, so the 9 x 9 systematic
  search of the snake (:func:`grid_candidates`) is one batch of 81; with ``frequency=True``
  the first parameter is the frequency nu = omega / 2 pi (Hz) for the speed-against-frequency
  sweep (:func:`frequency_candidates`, paper 5.6, Fig. 21).

:func:`evaluate_checkpointed` runs a batch on an engine and keeps every finished record in a
JSON file, so a stopped batch evaluates only its missing candidates when run again.
:func:`table_rows`, :func:`table_summary` and :func:`linear_fit` turn records into the
paper's tables and Fig. 21's fit. :data:`PAPER` holds the paper's published figures.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import loco_io

from ..errors import EvolutionError
from ..links import LinkSettings
from ..result import dump_json
from .evaluation.engines import Engine, evaluate_batch
from .evaluation.records import Candidate, EvaluationFailed, EvaluationRecord, TaskResult

__all__ = [
    "PAPER",
    "ROBOTS",
    "OnlineSpec",
    "PowellRun",
    "RestEvaluation",
    "evaluate_checkpointed",
    "frequency_candidates",
    "grid_candidates",
    "grid_points",
    "linear_fit",
    "repeat_candidates",
    "table_rows",
    "table_summary",
]

#: The paper's robots: name -> (morphology, search space).
ROBOTS: dict[str, tuple[str, str]] = {
    "snake": ("yamor_snake", "paper_snake"),
    "tripod": ("yamor_tripod", "paper_tripod"),
    "quadruped": ("yamor_quadruped", "paper_quadruped"),
}

#: The paper's published figures (Sproewitz et al. 2008, IJRR 27(3-4)): per robot the table
#: of six experiments ``(v_maxval cm/s, t_maxval min, v_final cm/s, t_final min)``; the
#: snake's 9 x 9 systematic search and Powell's mean final speed (Fig. 14); the snake's
#: optimum (5.3); Fig. 21's two quadruped gaits at about 3.5 cm/s at nu = 0.3.
PAPER: dict[str, Any] = {
    "snake": {
        "table": "Table 1",
        "rows": [
            (2.3, 19, 1.9, 36),
            (2.1, 11, 1.9, 23),
            (2.1, 27, 2.1, 27),
            (2.1, 19, 2.1, 19),
            (2.1, 11, 2.1, 31),
            (2.3, 8, 2.2, 19),
        ],
        "grid_speed_cm_s": 2.06,
        "powell_mean_final_cm_s": 2.05,
        "optimum": {"R": 0.59, "varphi": 0.81, "speed_cm_s": 2.1},
    },
    "tripod": {
        "table": "Table 3",
        "rows": [
            (5.5, 27, 5.1, 56),
            (6.0, 28, 4.0, 43),
            (5.1, 41, 5.1, 41),
            (4.5, 33, 2.8, 55),
            (4.1, 27, 5.6, 64),
            (5.3, 28, 4.0, 93),
        ],
    },
    "quadruped": {
        "table": "Table 4",
        "rows": [
            (2.7, 17, 2.6, 30),
            (3.3, 30, 3.2, 40),
            (3.6, 15, 3.5, 32),
            (4.5, 41, 3.5, 65),
            (3.7, 60, 3.7, 60),
            (4.0, 25, 2.0, 95),
        ],
        "frequency": {"nu_hz": (0.1, 0.5), "speed_at_0.3_cm_s": 3.5},
    },
}

_SPACES: dict[tuple[str, str], Any] = {}


@dataclass(frozen=True)
class OnlineSpec:
    """The robot of an online search task (built on the worker).

    Parameters
    ----------
    morphology : str
        Built-in morphology or file (``"yamor_snake"``, ``"yamor_tripod"``,
        ``"yamor_quadruped"``).
    space : str
        Search space of :data:`cosim.learning.evaluation.SPACES` (``"paper_snake"``, ...).
    upload_s, settle_s, window_s : float
        The paper's 8 s upload, 7 s settling and 8 s window (s).
    dt : float
        CPG step and set-point interval (s).
    link : cosim.LinkSettings, optional
        Every CPG link's settings (default direct).
    random_phases : bool
        Start the oscillators at random phases drawn from the candidate's stream (else 0).
    """

    morphology: str = "yamor_snake"
    space: str = "paper_snake"
    upload_s: float = 8.0
    settle_s: float = 7.0
    window_s: float = 8.0
    dt: float = 0.01
    link: LinkSettings | None = None
    random_phases: bool = True

    def __post_init__(self) -> None:
        for name in ("upload_s", "settle_s", "window_s", "dt"):
            v = getattr(self, name)
            ok = isinstance(v, int | float) and math.isfinite(v) and v >= 0
            if not ok or (name in ("window_s", "dt") and v <= 0):
                raise EvolutionError(f"OnlineSpec.{name} must be a finite number >= 0 s "
                                     f"(> 0 for window_s and dt), got {v!r}")

    @classmethod
    def paper(cls, robot: str, **kw) -> OnlineSpec:
        """The spec of one of the paper's robots (:data:`ROBOTS`)."""
        if robot not in ROBOTS:
            raise EvolutionError(f"unknown paper robot {robot!r}; known: {sorted(ROBOTS)}")
        morphology, space = ROBOTS[robot]
        return cls(morphology, space, **kw)

    def make_space(self):
        """The :class:`~cosim.learning.online.LayoutSpace` (cached per process)."""
        from .online import LayoutSpace

        key = (self.morphology, self.space)
        if key not in _SPACES:
            _SPACES[key] = LayoutSpace(*key)
        return _SPACES[key]

    def robot(
        self,
        rng: np.random.Generator | None = None,
        omega: float | None = None,
        from_rest: bool = False,
    ):
        """A fresh :class:`~cosim.learning.online.OnlineRobot` (``from_rest``: no upload phase)."""
        from .online import OnlineRobot

        return OnlineRobot(
            self.morphology,
            self.make_space(),
            dt=self.dt,
            upload_s=0.0 if from_rest else self.upload_s,
            settle_s=self.settle_s,
            window_s=self.window_s,
            link=self.link,
            rng=rng if self.random_phases else None,
            omega=omega,
        )

    @property
    def evaluation_s(self) -> float:
        """Robot time of one online evaluation (s)."""
        return self.upload_s + self.settle_s + self.window_s


def _diverged(exc: Exception, entries: list[dict]) -> EvaluationFailed:
    return EvaluationFailed(
        "diverged", f"{type(exc).__name__}: {exc}", {"evaluations": len(entries)}
    )


@dataclass(frozen=True)
class PowellRun:
    """One online Powell run as an engine task (``task(candidate) -> TaskResult``).

    The candidate's parameters are the start (units of the space) or empty for the ``start``
    rule; its random stream gives the random start and the initial CPG phases.

    Parameters
    ----------
    spec : OnlineSpec
        The robot.
    max_evaluations : int
        Powell's budget of evaluations.
    tol_brent, tol_powell : float
        The paper's tolerances (0.05, 0.02; see :func:`~cosim.learning.online.powell_online`).
    start : str
        ``"random"`` (uniform in the space's box, from the candidate's stream; the paper's
        starts are not given) or ``"space"`` (the space's start, the middle of the box).
    log_dir : str, optional
        Folder of the runs' evaluation logs ``powell_seed<S>_run<I>_trial<T>.json`` (shared
        by the workers: the same folder on every machine), replayed by a resumed run.
    resume : str
        How a run with a log resumes (:data:`cosim.learning.online.RESUME_MODES`):
        ``"rest"`` (replay, the robot restarts from rest) or ``"exact"`` (re-simulate the
        logged evaluations, then go on exactly as the uninterrupted run).
    progress : bool
        A tqdm bar per run (on the worker's terminal: this process for the serial engine)
        with the evaluations and the best speed; it does not change the record.
    """

    spec: OnlineSpec = OnlineSpec()
    max_evaluations: int = 200
    tol_brent: float = 0.05
    tol_powell: float = 0.02
    start: str = "random"
    log_dir: str | None = None
    resume: str = "rest"
    progress: bool = False

    def __post_init__(self) -> None:
        if self.start not in ("random", "space"):
            raise EvolutionError(f"PowellRun.start must be 'random' or 'space', got {self.start!r}")
        from .online import RESUME_MODES

        if self.resume not in RESUME_MODES:
            raise EvolutionError(f"PowellRun.resume must be one of {RESUME_MODES}, got "
                                 f"{self.resume!r}")
        if not (isinstance(self.max_evaluations, int) and self.max_evaluations >= 1):
            raise EvolutionError(
                f"PowellRun.max_evaluations must be an integer >= 1, got {self.max_evaluations!r}"
            )

    def log_path(self, candidate: Candidate) -> Path | None:
        """The run's evaluation log (None without ``log_dir``)."""
        if self.log_dir is None:
            return None
        g, i, t = candidate.key
        name = f"powell_seed{candidate.run_seed}_run{i}_trial{t}" + (f"_gen{g}" if g else "")
        return Path(self.log_dir) / f"{name}.json"

    def __call__(self, candidate: Candidate) -> TaskResult:
        """Run Powell on a fresh robot; the record's metrics are the paper's table columns."""
        from multibody import SimulationDiverged

        from .online import powell_online

        rng = candidate.rng()
        space = self.spec.make_space()
        if candidate.params:
            start = space.check(candidate.params, f"PowellRun candidate {candidate.key}")
        elif self.start == "random":
            start = space.scale(rng.uniform(0.0, 1.0, space.size))
        else:
            start = np.array(space.search.start)
        entries: list[dict] = []
        bar = None
        if self.progress:
            from tqdm import tqdm

            bar = tqdm(total=self.max_evaluations, desc=f"run {candidate.index + 1}",
                       leave=False, unit="eval")

        def step(entry: dict) -> None:
            entries.append(entry)
            if bar is not None:
                bar.update(1)
                best = max(e["speed"] for e in entries)
                bar.set_postfix(speed_cm_s=f"{100 * best:.2f}", t_min=f"{entry['time_s'] / 60:.0f}")

        robot = self.spec.robot(rng)
        path = self.log_path(candidate)
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
        try:
            res = powell_online(
                robot,
                start=start,
                tol_brent=self.tol_brent,
                tol_powell=self.tol_powell,
                max_evaluations=self.max_evaluations,
                log=path,
                progress=step,
                resume=self.resume,
                meta={"seed": str(candidate.seed), "morphology": self.spec.morphology},
            )
        except SimulationDiverged as exc:
            raise _diverged(exc, entries) from None
        finally:
            if bar is not None:
                bar.close()
        log = [
            {"time_s": e["time_s"], "speed": e["speed"], "x": e["x"]} for e in res.evaluations
        ]
        first_best = next(e for e in res.evaluations if e["speed"] == res.best_speed)
        metrics = {
            "v_max_cm_s": 100.0 * res.best_speed,
            "t_max_min": first_best["time_s"] / 60.0,
            "v_final_cm_s": 100.0 * res.final_speed,
            "t_final_min": res.evaluations[-1]["time_s"] / 60.0,
            "evaluations": len(res.evaluations),
            "converged": res.converged,
            "iterations": list(res.iterations),
            "names": list(res.names),
            "start": [float(v) for v in start],
            "best": [float(v) for v in res.best],
            "final": [float(v) for v in res.final],
            "replayed": sum(bool(e.get("replayed")) for e in res.evaluations),
            "log": log,
        }
        return TaskResult(res.final_speed, metrics)


@dataclass(frozen=True)
class RestEvaluation:
    """One parameter vector on a robot started from rest (engine task).

    Parameters
    ----------
    spec : OnlineSpec
        The robot (its ``upload_s`` is not used: the parameters apply at t = 0).
    frequency : bool
        The candidate's first parameter is the frequency nu = omega / 2 pi (Hz) of every
        oscillator, the others the space's vector.

    The fitness is the window's speed (m/s); metrics ``speed_cm_s``, ``x`` and ``nu_hz``.
    """

    spec: OnlineSpec = OnlineSpec()
    frequency: bool = False

    def __call__(self, candidate: Candidate) -> TaskResult:
        """Build the robot at rest, apply the parameters, settle, measure."""
        from multibody import SimulationDiverged

        v = candidate.vector
        omega = None
        if self.frequency:
            if v.size < 1 or not (np.isfinite(v[0]) and v[0] >= 0):
                raise EvolutionError(f"RestEvaluation: nu must be >= 0 Hz, got {v[:1].tolist()}")
            omega, v = 2.0 * math.pi * float(v[0]), v[1:]
        space = self.spec.make_space()
        x = space.check(v, f"RestEvaluation candidate {candidate.key}")
        robot = self.spec.robot(candidate.rng(), omega=omega, from_rest=True)
        try:
            speed = robot.evaluate(x)
        except SimulationDiverged as exc:
            raise _diverged(exc, []) from None
        nu = None if omega is None else omega / (2.0 * math.pi)
        metrics = {"speed_cm_s": 100.0 * speed, "x": x.tolist(), "nu_hz": nu}
        return TaskResult(speed, metrics)


def repeat_candidates(repeats: int, run_seed: int = 0) -> list[Candidate]:
    """``repeats`` candidates of independent Powell runs (index = repeat, random starts)."""
    if not (isinstance(repeats, int) and repeats >= 1):
        raise EvolutionError(f"repeats must be an integer >= 1, got {repeats!r}")
    return [Candidate((), run_seed, 0, i) for i in range(repeats)]


def grid_points(space, n: int = 9) -> np.ndarray:
    """The ``n x n`` grid over a 2-parameter space's box, rows of ``(x0, x1)`` (x1 fastest)."""
    if not (isinstance(n, int) and n >= 2):
        raise EvolutionError(f"a grid needs n >= 2 points per axis, got {n!r}")
    if len(space.names) != 2:
        raise EvolutionError(f"a grid needs a 2-parameter space, got {tuple(space.names)}")
    a, b = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n), indexing="ij")
    return np.array([space.scale(z) for z in np.column_stack([a.ravel(), b.ravel()])])


def grid_candidates(space, n: int = 9, run_seed: int = 0) -> list[Candidate]:
    """The systematic search's candidates (index = grid point, row order)."""
    return [Candidate(tuple(x), run_seed, 0, i) for i, x in enumerate(grid_points(space, n))]


def frequency_candidates(
    gaits: Sequence[Sequence[float]],
    frequencies: Sequence[float],
    trials: int = 6,
    run_seed: int = 0,
) -> list[Candidate]:
    """Fig. 21's candidates: generation = gait, index = frequency, trial = seeded start."""
    if not (isinstance(trials, int) and trials >= 1):
        raise EvolutionError(f"trials must be an integer >= 1, got {trials!r}")
    bad = [f for f in frequencies if not (math.isfinite(f) and f > 0)]
    if bad or not len(frequencies):
        raise EvolutionError(f"frequencies must be > 0 Hz, got {list(frequencies)}")
    return [
        Candidate((float(nu), *map(float, gait)), run_seed, g, i, t)
        for g, gait in enumerate(gaits)
        for i, nu in enumerate(frequencies)
        for t in range(trials)
    ]


def evaluate_checkpointed(
    engine: Engine | None,
    task: Any,
    candidates: Sequence[Candidate],
    path: str | Path | None = None,
    progress: bool | None = None,
    desc: str = "evaluation",
) -> list[EvaluationRecord]:
    """Evaluate a batch on ``engine`` (serial when None), keeping finished records in ``path``.

    The JSON file (written atomically after every record) holds ``{"records": [{"params",
    "record"}]}``; run again, records whose candidate (identity and parameters) is still in
    the batch are taken from it and only the others are evaluated. Records in the
    candidates' order.
    """
    cands = list(candidates)
    done: dict[tuple[int, int, int], EvaluationRecord] = {}
    want = {c.key: c for c in cands}
    p = None if path is None else Path(path)
    if p is not None:
        loco_io.clean_stale_temporaries(p.parent)
        if p.exists():
            data = loco_io.read_json(p, "batch checkpoint", EvolutionError)
            for item in data.get("records", []):
                rec = EvaluationRecord.from_dict(item["record"])
                c = want.get(rec.key)
                if c is not None and c.params == tuple(float(v) for v in item["params"]):
                    if c.seed == rec.seed:
                        done[rec.key] = rec

    def save(rec: EvaluationRecord) -> None:
        done[rec.key] = rec
        if p is None:
            return
        items = [  # in the candidates' order, whatever order they finished in
            {"params": list(c.params), "record": done[c.key].to_dict()}
            for c in cands
            if c.key in done
        ]
        dump_json(p, {"kind": "online batch", "records": items})

    todo = [c for c in cands if c.key not in done]
    if todo:
        evaluate_batch(engine, task, todo, on_record=save, progress=progress, desc=desc)
    return [done[c.key] for c in cands]


_COLUMNS = ("v_max_cm_s", "t_max_min", "v_final_cm_s", "t_final_min")


def table_rows(records: Sequence[EvaluationRecord], robot: str | None = None) -> list[dict]:
    """One row per Powell run (the paper's Table 1/3/4 columns), the paper's row beside it.

    A failed run's row has NaN speeds and its failure.
    """
    paper = PAPER.get(robot or "", {}).get("rows", [])
    rows = []
    for k, rec in enumerate(records):
        m = rec.metrics
        row: dict[str, Any] = {"exp": k + 1}
        for c in _COLUMNS:
            row[c] = float(m[c]) if rec.ok else float("nan")
        row["evaluations"] = m.get("evaluations")
        row["converged"] = m.get("converged")
        row["failure"] = rec.failure
        if k < len(paper):
            for c, v in zip(_COLUMNS, paper[k], strict=True):
                row[f"paper_{c}"] = float(v)
        rows.append(row)
    return rows


def table_summary(rows: Sequence[dict], robot: str | None = None) -> dict:
    """Mean and sample SD of every column over our runs, and over the paper's six (``robot``)."""
    out: dict[str, Any] = {}
    paper = PAPER.get(robot or "", {}).get("rows", [])
    for k, c in enumerate(_COLUMNS):
        for key, vals in ((c, [r[c] for r in rows]), (f"paper_{c}", [p[k] for p in paper])):
            arr = np.array(vals, dtype=float)
            arr = arr[np.isfinite(arr)]
            if arr.size:
                sd = float(arr.std(ddof=1)) if arr.size > 1 else 0.0
                out[key] = {"mean": float(arr.mean()), "sd": sd, "n": int(arr.size)}
    return out


def linear_fit(x: Sequence[float], y: Sequence[float]) -> dict:
    """Least-squares line ``y = slope x + intercept`` and its R^2."""
    xa, ya = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if xa.size < 2 or xa.shape != ya.shape:
        raise EvolutionError(f"linear_fit needs >= 2 paired values, got {xa.size} and {ya.size}")
    slope, intercept = np.polyfit(xa, ya, 1)
    resid = ya - (slope * xa + intercept)
    ss = float(((ya - ya.mean()) ** 2).sum())
    r2 = 1.0 - float((resid**2).sum()) / ss if ss > 0 else float("nan")
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2}
