"""HOAP-3 speed and accuracy: standing and walking real-time factors at the default settings,
validated against a stiff reference, and evaluations on two Dask workers.

Prints ``BENCH <name> <value>`` lines (CPU time: the machine is shared):

* ``hoap3_stand_rtf``               simulated s per CPU s, zero set-points
* ``hoap3_walk_rtf``                the model-based reference walk (target >= 5)
* ``hoap3_reference_error_pct``     |d_default - d_ref| / d_ref of the walk's forward distance
  against ``SimSettings.reference()`` (0.5 ms, spectral radius 0.9, tol 1e-4), same contact
  (target <= 5); also printed: the final foot-placement error (mm, both soles) and the mean
  trunk-height error (mm)
* ``hoap3_eval_speedup_dask_2``     evaluations on a 2-worker ``dask.distributed.LocalCluster``
  (one thread each): total task CPU / busiest worker's CPU (the speedup the workers' load
  balance allows on two free cores; target >= 1.7); ``..._wall`` the wall-clock ratio against
  the same evaluations run serially in this process (meaningful on a quiet machine only).
  The project's evaluation engine (``cosim.learning.evaluation``) was not on main when this
  was written: this is a plain ``client.map`` over :func:`cosim.studies.hoap3.evaluate_genome`.

Usage: ``python benchmarks/bench_hoap3.py [--quick]`` (quick: 8-step walk, 8 evaluations of
6 s, ~2-3 min; full: 12 steps, 16 evaluations of 10 s).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from multibody import (
    SimSettings,
    WalkPlan,
    build_humanoid,
    load_humanoid,
    plan_walk,
    run_trajectory,
)


def stand_rtf(duration: float) -> float:
    """Real-time factor (CPU) of standing at zero set-points."""
    sim = build_humanoid(load_humanoid("hoap3"))
    c0 = time.process_time()
    for _ in range(int(round(duration / 0.01))):
        sim.set_targets(np.zeros(sim.n_joints))
        sim.advance(0.01)
    return duration / (time.process_time() - c0)


def walk(settings: SimSettings, gait) -> tuple:
    """The reference walk under ``settings``: (WalkResult, final sole centres, sim)."""
    sim = build_humanoid(load_humanoid("hoap3"), settings)
    p = gait.plan
    r = run_trajectory(sim, gait.at, p.duration, window=(p.walk_start, p.duration))
    return r, np.array([sim.sole_centre(s) for s in "rl"]), sim


def _task(genome, duration):
    t0 = time.process_time()
    from cosim.studies.hoap3 import evaluate_genome

    f = evaluate_genome(np.asarray(genome), duration)
    return f, time.process_time() - t0, os.getpid()


def eval_speedup(n: int, duration: float) -> tuple[float, float, float]:
    """(CPU-balance speedup, wall speedup, evaluations per wall s on Dask)."""
    from dask.distributed import Client, LocalCluster

    from cosim.studies.hoap3 import fit_reference, walking_controller

    gait = plan_walk(load_humanoid("hoap3"), WalkPlan(n_steps=8))
    base = fit_reference(gait, n_periods=1, n_starts=3).vector
    rng = np.random.default_rng(0)
    lo, hi = walking_controller().layout.bounds()
    genomes = [np.clip(base * (1 + 0.02 * rng.standard_normal(base.size)), lo, hi)
               for _ in range(n)]  # fmt: skip
    w0 = time.perf_counter()
    serial = [_task(g, duration) for g in genomes]
    wall_serial = time.perf_counter() - w0
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:  # fmt: skip
        client.run(lambda: __import__("cosim.studies.hoap3"))  # warm the workers
        w0 = time.perf_counter()
        futures = client.map(_task, genomes, [duration] * n, pure=False)
        out = client.gather(futures)
        wall = time.perf_counter() - w0
    per_worker: dict[int, float] = {}
    for _, cpu, pid in out:
        per_worker[pid] = per_worker.get(pid, 0.0) + cpu
    total = sum(per_worker.values())
    same = max(abs(a[0] - b[0]) for a, b in zip(serial, out, strict=True))
    print(f"# {n} evaluations of {duration} s: serial {wall_serial:.1f} s wall, dask "
          f"{wall:.1f} s wall; worker CPU {sorted(round(v, 1) for v in per_worker.values())} s; "
          f"largest fitness difference serial vs dask {same:.2e} m")  # fmt: skip
    return total / max(per_worker.values()), wall_serial / wall, n / wall


def main() -> None:
    """Run the benchmark and print the BENCH lines."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    quick = args.quick
    print(f"BENCH hoap3_stand_rtf {stand_rtf(5.0 if quick else 10.0):.2f}")
    gait = plan_walk(load_humanoid("hoap3"), WalkPlan(n_steps=8 if quick else 12))
    r_def, feet_def, sim = walk(SimSettings(), gait)
    print(f"# default: fell {r_def.fell}, distance {r_def.distance:.4f} m, "
          f"{sim.solver_statistics()}")
    print(f"BENCH hoap3_walk_rtf {gait.plan.duration / r_def.cpu_time:.2f}")
    r_ref, feet_ref, sim_ref = walk(SimSettings.reference(), gait)
    print(f"# reference: fell {r_ref.fell}, distance {r_ref.distance:.4f} m, "
          f"{sim_ref.solver_statistics()}, rtf {gait.plan.duration / r_ref.cpu_time:.2f}")
    err = abs(r_def.distance - r_ref.distance) / abs(r_ref.distance) * 100
    feet_mm = 1000 * float(np.abs(feet_def - feet_ref)[:, :2].max())
    n = min(len(r_def.pelvis), len(r_ref.pelvis))
    height_mm = 1000 * float(np.mean(np.abs(r_def.pelvis[:n, 2] - r_ref.pelvis[:n, 2])))
    print(f"BENCH hoap3_foot_placement_error_mm {feet_mm:.2f}")
    print(f"BENCH hoap3_trunk_height_error_mm {height_mm:.3f}")
    print(f"BENCH hoap3_reference_error_pct {err:.2f}")
    bal, wall, eps = eval_speedup(8 if quick else 16, 6.0 if quick else 10.0)
    print(f"BENCH hoap3_eval_per_s_dask_2 {eps:.3f}")
    print(f"BENCH hoap3_eval_speedup_dask_2 {bal:.2f}")
    print(f"BENCH hoap3_eval_speedup_dask_2_wall {wall:.2f}")


if __name__ == "__main__":
    main()
