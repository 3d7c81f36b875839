"""Thesis chapter 6 reproductions: several seeds in parallel, greedy evaluation, comparisons.

Each (configuration, seed) is one :class:`QLearningRun` in its own folder, so a killed
reproduction resumes where its checkpoints are. Runs go to a Dask ``LocalCluster`` (one
process per worker) or run serially with ``workers=0``.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from cosim.learning.qlearning._analysis import oscillation_table, phase_differences
from cosim.learning.qlearning._learn import LearningSettings, QLearningRun, thesis_settings
from loco_io import write_bytes as atomic_write_bytes
from loco_io import write_json as dump_json

__all__ = ["THESIS_CHAPTER6", "THESIS_SINE_CM_S", "learn_one", "reproduce", "sine_gait_speed"]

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


def sine_gait_speed(configuration: str, short: bool, seed: int = 0) -> dict:
    """Speed of a sinusoidal gait (eq. 3.1) evolved on this plant (small GA/ES, 10 s crawls)."""
    from cosim.learning.evolution import (
        EvolutionSettings,
        evolve,
        genome_to_sine_gait,
        sine_gait_space,
    )
    from multibody import SimulationDiverged, build_robot, load_morphology, run_gait

    duration = 2.0 if short else 10.0
    es = (
        EvolutionSettings(population=3, elites=1, generations=1, seed=seed)
        if short
        else EvolutionSettings(population=6, elites=1, generations=2, seed=seed)
    )
    sim = build_robot(load_morphology(configuration))
    space = sine_gait_space(sim.joint_names)

    def fitness(g) -> float:
        try:
            r = run_gait(sim, genome_to_sine_gait(g, sim.n_joints), duration)
        except SimulationDiverged:
            return 0.0
        return r.distance if r.upright else 0.0

    res = evolve(fitness, space, es)
    return {
        "evaluations": res.evaluations,
        "population": es.population,
        "generations": es.generations,
        "crawl_s": duration,
        "speed_cm_s": 100 * res.best_fitness / duration,
        "genome": dict(zip(space.names, np.asarray(res.best_genome).tolist(), strict=True)),
    }


def reproduce(
    configuration: str,
    out_dir: str | Path,
    seeds: tuple[int, ...] = (0, 1),
    short: bool = False,
    workers: int = 2,
    budget_s: float | None = None,
    learning_period: float | None = None,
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
        Dask ``LocalCluster`` workers (processes); 0 runs serially here.
    budget_s : float, optional
        Wall-clock budget per run this session, s (the run resumes next time).
    learning_period : float, optional
        Overrides the thesis's learning period, s.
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
    t0 = time.perf_counter()
    args = [(st, s, str(out / f"seed{s}"), budget_s) for s in seeds]
    if workers:
        from dask.distributed import Client, LocalCluster

        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            futures = [client.submit(learn_one, *a, pure=False) for a in args]
            runs = client.gather(futures)
    else:
        runs = [learn_one(*a) for a in args]
    wall = time.perf_counter() - t0
    sine = sine_gait_speed(configuration, short)
    learnt = [r["final_eval"]["forward_speed_cm_s"] for r in runs]
    sim_s = sum(r["this_session"]["simulated_s"] for r in runs)
    cpu_s = sum(r["this_session"]["cpu_s"] for r in runs)
    summary = {
        "configuration": configuration,
        "short": short,
        "seeds": list(seeds),
        "workers": workers,
        "counts": runs[0]["counts"],
        "thesis": THESIS_CHAPTER6.get(configuration),
        "learning_period_s": st.learning_period,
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
