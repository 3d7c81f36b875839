"""Evaluation engines: Y-bot 10 s evaluations of the compiled sine controller, same run.

The same batch of candidates (sinusoidal gaits within a crawling range, 13 parameters) is
evaluated by the serial engine, a 2-process pool and a 2-worker Dask ``LocalCluster``, in
rounds of 4 candidates with the three engines taking turns in each round (the shared machine's
speed drifts up to 2x over minutes; alternating puts the drift on all three alike). Each
engine is started and warmed up first (imports, the robot built, the controller library
loaded on every worker) with short evaluations, so the figures are the batch throughput of a
running engine, as in an evolution of many generations. Prints

* ``BENCH eval_speedup_process_2 <x>``: serial wall time / 2-process wall time (target >= 1.7
  on 2 idle cores),
* ``BENCH eval_speedup_dask_2 <x>``: the same for Dask (target >= 1.7),
* ``BENCH dask_overhead_ms_per_task <ms>``: (Dask wall - serial wall) / tasks for a trivial
  task (:class:`ToyTask`, microseconds of work), per task of the batch,
* ``BENCH engines_identical 1`` (0 when any record differs between the engines, wall times
  aside),

``BENCH machine_speedup_2 <x>``: two pure-Python processes side by side against one after the
other in this run (:mod:`_machine`), the ceiling the machine gave the engines, and the
machine's load average (the speed-ups need two idle cores).

Usage: ``python benchmarks/bench_evaluation.py [--quick] [--candidates N]``.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
from _machine import interleaved, parallel_ceiling

from cosim.learning.evaluation import (
    DaskEngine,
    GaitSpec,
    GaitTask,
    ProcessEngine,
    SerialEngine,
    ToyTask,
    candidates_of,
)


def crawl_candidates(task: GaitTask, n: int, seed: int = 0) -> np.ndarray:
    """Sine gaits in a crawling range: f 0.5-1.2 Hz, A 0.3-0.8 rad, |O| <= 0.2 rad."""
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(n):
        p = [rng.uniform(0.5, 1.2)]
        for _m in task.modules:
            p += [rng.uniform(0.3, 0.8), rng.uniform(-0.2, 0.2), rng.uniform(0, 2 * np.pi)]
        rows.append(p)
    return np.array(rows)


def per_eval(recs) -> str:
    """Mean wall time of one evaluation on its worker."""
    return f" (mean {np.mean([r.wall_time for r in recs]):.2f} s per evaluation on its worker)"


def timed(engine, task, cands) -> tuple[float, list]:
    t0 = time.perf_counter()
    recs = engine.evaluate(task, cands)
    return time.perf_counter() - t0, recs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="8 candidates, 100 trivial tasks")
    ap.add_argument("--candidates", type=int, default=None, help="10 s evaluations per engine")
    ap.add_argument("--duration", type=float, default=10.0, help="simulated s per evaluation")
    args = ap.parse_args()
    n = args.candidates or (8 if args.quick else 16)
    n_trivial = 100 if args.quick else 400
    if n < 1:
        ap.error(f"--candidates must be >= 1, got {n}")

    task = GaitTask.build(GaitSpec(duration=args.duration))
    warm = GaitTask.build(GaitSpec(duration=0.2))
    cands = candidates_of(crawl_candidates(task, n), run_seed=1)
    warm_cands = candidates_of(crawl_candidates(warm, 4, seed=1), run_seed=2)
    trivial = ToyTask()
    trivial_cands = candidates_of(np.zeros((n_trivial, 2)), run_seed=3)
    print(f"load average before: {os.getloadavg()}")

    serial = SerialEngine()
    with ProcessEngine(workers=2) as proc, DaskEngine(workers=2) as dask:
        engines = {"serial": serial, "process": proc, "dask": dask}
        for e in engines.values():
            e.evaluate(warm, warm_cands)
        walls, recs = interleaved(engines, task, cands, round_size=4)
        t_serial_triv, _ = timed(serial, trivial, trivial_cands)
        dask.evaluate(trivial, trivial_cands[:10])
        t_dask_triv, _ = timed(dask, trivial, trivial_cands)
    t_serial, t_proc, t_dask = walls["serial"], walls["process"], walls["dask"]
    r_serial, r_proc, r_dask = recs["serial"], recs["process"], recs["dask"]
    print(f"serial: {n} x {args.duration:g} s in {t_serial:.2f} s{per_eval(r_serial)}")
    print(f"process x2: {t_proc:.2f} s{per_eval(r_proc)}")
    print(f"dask x2: {t_dask:.2f} s{per_eval(r_dask)}; trivial x{n_trivial}: {t_dask_triv:.3f} s")
    print("(rounds of 4 candidates, the three engines alternating in each round)")

    same = all(
        a.outcome() == b.outcome() == c.outcome()
        for a, b, c in zip(r_serial, r_proc, r_dask, strict=True)
    )
    failed = sum(not r.ok for r in r_serial)
    fit = [r.fitness for r in r_serial]
    print(f"records: {failed} failures of {n}; distances {min(fit):.3f}..{max(fit):.3f} m")
    print(f"load average after: {os.getloadavg()}")
    print(f"BENCH eval_speedup_process_2 {t_serial / t_proc:.2f}")
    print(f"BENCH eval_speedup_dask_2 {t_serial / t_dask:.2f}")
    print(f"BENCH dask_overhead_ms_per_task {(t_dask_triv - t_serial_triv) / n_trivial * 1e3:.2f}")
    print(f"BENCH engines_identical {int(same)}")
    print(f"BENCH machine_speedup_2 {parallel_ceiling():.2f}")  # what the machine allowed


if __name__ == "__main__":
    main()
