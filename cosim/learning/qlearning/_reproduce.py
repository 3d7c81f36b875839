"""Thesis chapter 6 reproductions: several seeds in parallel, greedy evaluation, comparisons.

Each (configuration, seed) is one :class:`QLearningRun` in its own folder, so a killed
reproduction resumes where its checkpoints are. The runs are tasks of the evaluation engine
(:mod:`cosim.learning.evaluation`): :class:`QLearningSeedTask` turns a candidate (its ``index`` is
the seed) into one learning run, so the seeds run serially, in local processes or on Dask (a
``LocalCluster`` or a running scheduler; the output folder must then be on storage every worker
sees). A lost worker's run is rescheduled and resumes from its last checkpoint. The evolved
sinusoidal gait it is compared with is evolved on the same engine, with the compiled controller
on the same plant (friction and contact settings of the learning task).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from cosim.learning.evaluation.records import TaskResult
from cosim.learning.qlearning._analysis import oscillation_table, phase_differences
from cosim.learning.qlearning._learn import (
    LearningSettings,
    QLearningRun,
    thesis_settings,
    with_reward_options,
)
from loco_io import write_bytes as atomic_write_bytes
from loco_io import write_json as dump_json

__all__ = [
    "THESIS_CHAPTER6",
    "THESIS_SINE_CM_S",
    "QLearningSeedTask",
    "learn_one",
    "reproduce",
    "sine_gait_speed",
]

THESIS_SINE_CM_S = {"minibot": 3.41, "tripod": 3.10, "quadropod": 4.22, "ybot": 6.23}
"""Evolved sinusoidal gaits, thesis Table 3.11, cm/s."""

THESIS_CHAPTER6 = {
    "minibot": {
        "counts": (49, 9, 361),
        "learning_period_s": 20_000,
        "stable_gait_after_s": 1000,
        "steps_in_first_1000_s": 12_800,
        "speed_cm_s": None,  # lost in the extraction
        "tables": "6.2 (oscillation; values lost)",
    },
    "tripod": {
        "counts": (343, 27, 6859),
        "learning_period_s": 50_000,
        "speed_cm_s": None,
        "tables": "6.3 (oscillation), 6.4 (phase differences); values lost",
    },
    "quadropod": {
        "counts": (2401, 81, 130321),
        "learning_period_s": 100_000,
        "speed_cm_s": None,
        "tables": "6.5, 6.6; values lost",
    },
    "ybot": {
        "counts": (2401, 81, 130321),
        "learning_period_s": 100_000,
        "speed_cm_s": None,
        "tables": "6.7, 6.8; values lost",
    },
}
"""What chapter 6 of the thesis states (numbers the text extraction kept)."""


def learn_one(
    settings: LearningSettings, seed: int, out_dir: str, budget_s: float | None = None
) -> dict:
    """Learn (or resume) one run in ``out_dir``; stop at the period or after ``budget_s`` wall s.

    Returns the run's summary plus, when the period is complete or the budget is used, the
    final greedy evaluation (``final_eval_duration``) with its oscillation and phase tables.
    """
    t0 = time.perf_counter()
    cpu0 = time.process_time()
    run = QLearningRun(settings, seed=seed, out_dir=out_dir)
    start_episode, start_time = run.episode, run.learn_time
    while not run.done and (budget_s is None or time.perf_counter() - t0 < budget_s):
        run.run(max_episodes=1)
    learn_wall, learn_cpu = time.perf_counter() - t0, time.process_time() - cpu0
    ev = run.evaluate(settings.final_eval_duration)
    names = run.task.morphology.module_names
    stride = max(1, int(round(0.01 / settings.task.control_period)))
    s = run.write_outputs(out_dir)
    s.update(
        complete=run.done,
        oscillation_names=list(names),
        this_session={
            "episodes": run.episode - start_episode,
            "simulated_s": run.learn_time - start_time,
            "wall_s": learn_wall,
            "cpu_s": learn_cpu,
        },
        final_eval={
            "duration_s": ev.duration,
            "forward_speed_cm_s": 100 * ev.forward_speed,
            "speed_cm_s": 100 * ev.speed,
            "mean_reward": ev.mean_reward,
            "steps": ev.steps,
            "flipped": ev.flipped,
            "oscillation": oscillation_table(ev.time[::stride], ev.q[::stride], names),
            "phase_differences": phase_differences(ev.q[::stride], names) if len(names) > 1 else {},
        },
    )
    _plot_eval(ev, names, Path(out_dir) / "qlearning_eval.png", settings.task.configuration)
    dump_json(Path(out_dir) / "qlearning_summary.json", s)
    return s


def _plot_eval(ev, names, path: Path, title: str) -> None:
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.5))
    n = min(len(ev.time), 1000)
    for i, nm in enumerate(names):
        a1.plot(ev.time[:n], np.degrees(ev.q[:n, i]), label=nm)
    a1.set(xlabel="time, s", ylabel="actuator position, deg", title=f"{title}: greedy policy")
    a1.legend(fontsize=7)
    a2.plot(100 * ev.position[:, 0], 100 * ev.position[:, 1])
    a2.set(xlabel="x, cm", ylabel="y, cm", title="marker trajectory", aspect="equal")
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())


@dataclass(frozen=True)
class QLearningSeedTask:
    """One Q-learning run as a task of the evaluation engine.

    ``task(candidate)`` learns (or resumes) the run of seed ``candidate.index`` in
    ``<out_dir>/seed<k>`` (:func:`learn_one`); its fitness is the final greedy evaluation's
    speed (m/s) and its metrics the run's summary.

    Parameters
    ----------
    settings : LearningSettings
        The learning settings (thesis defaults: :func:`thesis_settings`).
    out_dir : str
        Parent folder of the per-seed folders (shared storage for remote workers).
    budget_s : float, optional
        Wall-clock budget of each run in this call, s.
    """

    settings: LearningSettings
    out_dir: str
    budget_s: float | None = None

    def __call__(self, candidate) -> TaskResult:
        seed = int(candidate.index)
        s = learn_one(self.settings, seed, str(Path(self.out_dir) / f"seed{seed}"), self.budget_s)
        return TaskResult(s["final_eval"]["speed_cm_s"] / 100.0, s)


def seed_candidates(seeds: tuple[int, ...]) -> list:
    """One engine candidate per seed (``index`` = seed; no parameters to vary)."""
    from cosim.learning.evaluation import Candidate

    return [Candidate((float(s),), 0, 0, int(s)) for s in seeds]


def sine_gait_speed(
    configuration: str,
    short: bool,
    seed: int = 0,
    engine=None,
    cof: float = 0.8,
    contact: str = "default",
    checkpoint: str | Path | None = None,
    population: int | None = None,
    generations: int | None = None,
) -> dict:
    """Speed of a sinusoidal gait (eq. 3.1) evolved on the learning task's plant.

    The compiled sinusoidal controller (:class:`~cosim.learning.evaluation.GaitTask`) is evolved
    with the GA/ES hybrid on ``engine`` (serial when None): 10 s crawls, population 50 and 10
    generations in full mode (the thesis's simulation setting is population 50; its generation
    count is lost, (R)); 3 candidates of 2 s in short mode.
    """
    from cosim.learning.evaluation import GaitSpec, GaitTask
    from cosim.learning.evolution import EvolutionSettings, GeneSpace, evolve

    duration = 2.0 if short else 10.0
    pop = population or (3 if short else 50)
    gens = generations or (1 if short else 10)
    es = EvolutionSettings(population=pop, elites=1 if short else 2, generations=gens, seed=seed)
    from multibody import SimSettings

    # the learning task names a contact preset; the gait task takes its corners
    corners = SimSettings(contact=contact).contact_settings.corners
    task = GaitTask.build(
        GaitSpec(configuration, "sinusoidal", duration, cof, contact_corners=corners)
    )
    space = GeneSpace(task.names, task.lower, task.upper)
    res = evolve(task, space, es, checkpoint, engine=engine)
    return {
        "evaluations": res.evaluations,
        "population": es.population,
        "generations": es.generations,
        "crawl_s": duration,
        "contact_corners": corners,
        "failures": sum(1 for e in res.log if e.get("failure")),
        "speed_cm_s": 100 * res.best_fitness / duration,
        "genome": dict(zip(task.names, np.asarray(res.best_genome).tolist(), strict=True)),
    }


def reproduce(
    configuration: str,
    out_dir: str | Path,
    seeds: tuple[int, ...] = (0, 1),
    short: bool = False,
    workers: int = 2,
    budget_s: float | None = None,
    learning_period: float | None = None,
    engine=None,
    scheduler: str | None = None,
    velocity_scale: float | None = None,
    q0: float | None = None,
) -> dict:
    """Q-learning of a configuration with the thesis's settings, several seeds, and a comparison.

    Parameters
    ----------
    configuration : str
        ``minibot``, ``tripod``, ``quadropod`` or ``ybot``.
    out_dir : path
        One folder per seed (``seed<k>/``) plus ``qlearning_<configuration>.json``.
    seeds : tuple of int
        Independent runs.
    short : bool
        CI mode: 20 s learning periods, 5 s final evaluation, a tiny sine evolution.
    workers : int
        Workers of the engine (``LocalCluster`` or process pool); 0 runs serially here.
    budget_s : float, optional
        Wall-clock budget per run this session, s (the run resumes next time).
    learning_period : float, optional
        Overrides the thesis's learning period, s.
    engine : str or Engine, optional
        Evaluation engine: a name (``"serial"``, ``"process"``, ``"dask"``; default ``"dask"``,
        or ``"serial"`` when ``workers`` is 0) or an engine object (used, not closed).
    scheduler : str, optional
        Dask: a running scheduler (``tcp://host:port`` or a scheduler file) instead of a
        ``LocalCluster``.
    velocity_scale : float, optional
        Overrides the reward's scale, ``exp(velocity_scale * v_f)`` with ``v_f`` in m/s (the
        thesis's unit is lost; default 1 s/m, 100 rewards the speed in cm/s). A checkpoint of
        another scale is refused, so use a new ``out_dir``.
    q0 : float, optional
        Overrides the initial action value (R: 20). Above ``1/(1 - gamma)`` (10) it is
        optimistic, and an optimism of ``q0 - 10`` decays only by ``1 - alpha (1 - gamma)``
        (0.99) per visit of a pair; ``10`` is the value of standing still. Refused checkpoints
        as for ``velocity_scale``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    st = thesis_settings(configuration)
    if short:
        st = replace(
            st, learning_period=20.0, eval_every=3, eval_duration=3.0, final_eval_duration=5.0
        )
    elif learning_period is not None:
        st = replace(st, learning_period=float(learning_period))
    if not short:
        st = replace(st, eval_every=50)
    st = with_reward_options(st, velocity_scale, q0)
    from contextlib import nullcontext

    from cosim.learning.evaluation import Engine, make_engine

    if isinstance(engine, Engine):
        eng, owned = engine, nullcontext()
    else:
        kind = engine or ("serial" if not workers and scheduler is None else "dask")
        eng = make_engine(kind, None if kind == "serial" else (workers or None), scheduler)
        owned = eng
    t0 = time.perf_counter()
    with owned:
        records = eng.evaluate(
            QLearningSeedTask(st, str(out), budget_s), seed_candidates(tuple(seeds)),
            desc=f"Q-learning {configuration}",
        )
        failed = [r for r in records if r.failure]
        if failed:
            raise RuntimeError(
                f"Q-learning run of seed {failed[0].index} failed: {failed[0].failure}"
            )
        runs = [dict(r.metrics) for r in records]
        wall = time.perf_counter() - t0
        sine = sine_gait_speed(
            configuration, short, engine=eng, cof=st.task.cof, contact=st.task.contact,
            checkpoint=out / "sine_evolution_checkpoint.json",
        )
    learnt = [r["final_eval"]["forward_speed_cm_s"] for r in runs]
    sim_s = sum(r["this_session"]["simulated_s"] for r in runs)
    cpu_s = sum(r["this_session"]["cpu_s"] for r in runs)
    summary = {
        "configuration": configuration,
        "short": short,
        "seeds": list(seeds),
        "workers": workers,
        "engine": eng.describe(),
        "counts": runs[0]["counts"],
        "thesis": THESIS_CHAPTER6.get(configuration),
        "learning_period_s": st.learning_period,
        "velocity_scale": st.task.velocity_scale,
        "q0": st.q.q0,
        "complete": all(r["complete"] for r in runs),
        "learnt_so_far_s": [r["learn_time_s"] for r in runs],
        "wall_s": wall,
        "simulated_s_this_session": sim_s,
        "learning_rtf_per_cpu_s": sim_s / cpu_s if cpu_s else None,
        "cpu_s_full_period_per_seed": st.learning_period * cpu_s / sim_s if sim_s else None,
        "learnt_forward_speed_cm_s": learnt,
        "learnt_speed_cm_s": [r["final_eval"]["speed_cm_s"] for r in runs],
        "mean_step_s": [r["mean_step_s"] for r in runs],
        "thesis_mean_step_s": 1000 / 12_800 if configuration == "minibot" else None,
        "evolved_sine_here": sine,
        "thesis_evolved_sine_cm_s": THESIS_SINE_CM_S.get(configuration),
        "learnt_over_sine_here": (
            [v / sine["speed_cm_s"] for v in learnt] if sine["speed_cm_s"] > 0 else None
        ),
        "runs": runs,
    }
    dump_json(out / f"qlearning_{configuration}.json", summary)
    print(
        f"{configuration}: {summary['counts']['states']} states, {summary['counts']['actions']} "
        f"actions, {summary['counts']['state_action_pairs']} state-action pairs"
    )
    if not math.isfinite(wall):
        raise RuntimeError("wall time")
    return summary
