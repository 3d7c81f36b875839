"""Q-learning environment throughput and learning throughput over a 2-worker Dask cluster.

Every figure is measured in this run. Prints ``BENCH <name> <value>`` lines:

* ``minibot_env_steps_per_s``  Gymnasium steps of ``loco_cosim/Minibot-v0`` (discrete
  actions, thesis step rule: until the targets are reached or 0.25 s) per CPU second of this
  process (one core; CPU time, since the shared machine's wall clock varies with its load)
* ``minibot_env_steps_per_wall_s`` the same per wall second (for comparison)
* ``minibot_env_rtf``          simulated seconds per CPU second in those steps
* ``qlearning_serial_wall_s`` / ``qlearning_dask2_wall_s``  wall time of the same
  independent learning runs (Minibot, different seeds), serially in this process and on a
  ``LocalCluster`` of 2 worker processes (1 thread each; cluster start-up excluded)
* ``qlearning_speedup_dask_2`` their ratio (target >= 1.7 on 2 free cores); the runs are
  checked to give bit-identical Q-tables on both engines
* ``load_avg_1min``            the machine's 1-minute load average at the end (2 cores)

Usage: ``python benchmarks/bench_qlearning.py [--quick]`` (quick: about 2-4 min when loaded).
"""

from __future__ import annotations

import argparse
import os
import time
from dataclasses import replace

import numpy as np

from cosim.learning.envs import LocomotionEnv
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


def dask_speedup(n_runs: int, period: float) -> dict[str, float]:
    from dask.distributed import Client, LocalCluster

    st = replace(thesis_settings("minibot", learning_period=period, eval_every=0))
    st = replace(st, task=replace(st.task, episode_duration=min(15.0, period)))
    seeds = list(range(n_runs))
    w0 = time.perf_counter()
    serial = [_learn(st, s) for s in seeds]
    serial_wall = time.perf_counter() - w0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        client.submit(_learn, replace(st, learning_period=0.5), 99).result()  # warm the workers
        w0 = time.perf_counter()
        par = client.gather([client.submit(_learn, st, s, pure=False) for s in seeds])
        dask_wall = time.perf_counter() - w0
    for (a, _), (b, _) in zip(serial, par, strict=True):
        if not np.array_equal(a, b):
            raise AssertionError("serial and Dask runs differ")
    return {
        "qlearning_serial_wall_s": serial_wall,
        "qlearning_dask2_wall_s": dask_wall,
        "qlearning_speedup_dask_2": serial_wall / dask_wall,
        "qlearning_runs": float(n_runs),
        "qlearning_simulated_s_per_run": period,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    figures = env_throughput(150 if a.quick else 1500)
    figures.update(dask_speedup(4, 8.0 if a.quick else 60.0))
    figures["load_avg_1min"] = os.getloadavg()[0]
    for k, v in figures.items():
        print(f"BENCH {k} {v:.4g}")


if __name__ == "__main__":
    main()
