"""Q-learning environment throughput and learning throughput over a 2-worker Dask cluster.

Every figure is measured in this run. Prints ``BENCH <name> <value>`` lines:

* ``minibot_env_steps_per_s``  Gymnasium steps of ``loco_cosim/Minibot-v0`` (discrete
  actions, thesis step rule: until the targets are reached or 0.25 s) per CPU second of this
  process (one core; CPU time, since the shared machine's wall clock varies with its load)
* ``minibot_env_steps_per_wall_s`` the same per wall second (for comparison)
* ``minibot_env_rtf``          simulated seconds per CPU second in those steps
* ``qlearning_serial_wall_s`` / ``qlearning_dask2_wall_s``  wall time of the same
  independent learning runs (Minibot, different seeds: 6 of 80 s quick, about 4 CPU s each;
  8 of 300 s full) as tasks of the evaluation engine, on its serial engine in this process
  and on its Dask engine (a ``LocalCluster`` of 2 worker processes, 1 thread each; cluster
  start-up and the workers' imports excluded, both warmed the same way), in rounds of two
  runs with the engines taking turns, so the machine's drift falls on both alike
* ``qlearning_speedup_dask_2`` their ratio (target >= 1.7 on 2 free cores)
* ``qlearning_engines_identical`` 1 when every run's Q-table (SHA-256) and learnt time agree
  between the engines (the benchmark fails otherwise)
* ``machine_speedup_2``        two pure-Python processes side by side against one after the other,
  this run (:mod:`_machine`): the ceiling the machine gave the engines at that moment
* ``load_avg_1min``            the machine's 1-minute load average at the end (2 cores)

Usage: ``python benchmarks/bench_qlearning.py [--quick]`` (quick: about 2-4 min when loaded).
"""

from __future__ import annotations

import argparse
import hashlib
import os
import time
from dataclasses import dataclass, replace

import numpy as np
from _machine import interleaved, parallel_ceiling

from cosim.learning.envs import LocomotionEnv
from cosim.learning.evaluation import Candidate, DaskEngine, SerialEngine, TaskResult
from cosim.learning.qlearning import QLearningRun, thesis_settings


def _learn(settings, seed: int) -> tuple[np.ndarray, float]:
    run = QLearningRun(settings, seed=seed).run()
    return run.table, run.learn_time


def env_throughput(n_steps: int) -> dict[str, float]:
    env = LocomotionEnv("minibot")
    obs, info = env.reset(seed=0)
    env.action_space.seed(0)
    sim_t, steps = 0.0, 0
    c0, w0 = time.process_time(), time.perf_counter()
    while steps < n_steps:
        obs, r, term, trunc, info = env.step(env.action_space.sample(mask=info["action_mask"]))
        sim_t += info["step_duration"]
        steps += 1
        if term or trunc:
            obs, info = env.reset()
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    return {
        "minibot_env_steps_per_s": steps / cpu,
        "minibot_env_steps_per_wall_s": steps / wall,
        "minibot_env_rtf": sim_t / cpu,
    }


@dataclass(frozen=True)
class _LearnTask:
    """Engine task: one Minibot learning run of seed ``candidate.index``; fitness = learnt s."""

    settings: object

    def __call__(self, candidate) -> TaskResult:
        table, learnt = _learn(self.settings, int(candidate.index))
        return TaskResult(float(learnt), {"table_sha256": hashlib.sha256(table).hexdigest()})


def _warm() -> None:
    # imports and the compiled libraries a learning run needs, in every worker
    QLearningRun(replace(thesis_settings("minibot"), learning_period=0.3, eval_every=0), seed=99)


def dask_speedup(n_runs: int, period: float) -> dict[str, float]:
    """Serial vs the evaluation engine's 2-worker Dask ``LocalCluster``, same runs.

    In rounds of two runs, the engines taking turns (:func:`_machine.interleaved`).
    """
    st = replace(thesis_settings("minibot", learning_period=period, eval_every=0))
    st = replace(st, task=replace(st.task, episode_duration=min(15.0, period)))
    task = _LearnTask(st)
    cands = [Candidate((float(s),), 0, 0, s) for s in range(n_runs)]
    _warm()
    with DaskEngine(workers=2) as dask:
        dask.client.run(_warm)  # both workers, not just the first to answer
        walls, recs = interleaved({"serial": SerialEngine(), "dask": dask}, task, cands, 2)
    serial, par = recs["serial"], recs["dask"]
    serial_wall, dask_wall = walls["serial"], walls["dask"]
    identical = all(
        a.metrics["table_sha256"] == b.metrics["table_sha256"] and a.fitness == b.fitness
        for a, b in zip(serial, par, strict=True)
    )
    if not identical:
        raise AssertionError("serial and Dask runs differ")
    return {
        "qlearning_serial_wall_s": serial_wall,
        "qlearning_dask2_wall_s": dask_wall,
        "qlearning_speedup_dask_2": serial_wall / dask_wall,
        "qlearning_runs": float(n_runs),
        "qlearning_simulated_s_per_run": period,
        "qlearning_engines_identical": float(identical),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    figures = env_throughput(150 if a.quick else 1500)
    figures.update(dask_speedup(6, 80.0) if a.quick else dask_speedup(8, 300.0))
    figures["machine_speedup_2"] = parallel_ceiling()
    figures["load_avg_1min"] = os.getloadavg()[0]
    for k, v in figures.items():
        print(f"BENCH {k} {v:.4g}")


if __name__ == "__main__":
    main()
