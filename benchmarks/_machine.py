"""What this machine gives two CPU-bound processes, measured in the benchmark's own run.

The engines' speed-up targets (1.7 on 2 cores) assume two cores that each run as fast as one
alone. On the shared virtual machine here they need not: the same pure-Python loop took 4.4 s
and 7.3 s alone minutes apart, and two copies side by side finished 1.3-1.6x faster than one
after the other (2026-12-17, every other process paused). :func:`parallel_ceiling` measures
that ceiling in the same run as the engines, so an engine's speed-up can be read against what
the machine allowed at that moment.
"""

from __future__ import annotations

import multiprocessing as mp
import statistics
import time

__all__ = ["parallel_ceiling"]


def _spin(n: int) -> float:
    t = time.perf_counter()
    x = 0
    for i in range(n):
        x += i * i % 7
    return time.perf_counter() - t


def parallel_ceiling(n: int = 6_000_000, repeats: int = 3) -> float:
    """Median over ``repeats`` of (two loops one after the other) / (two loops side by side).

    2.0 means two independent processes run at full speed on two cores; each loop of ``n``
    iterations takes about 1 s here. Pairs alternate serial and parallel to share drifts.
    """
    ctx = mp.get_context("spawn")
    ratios = []
    with ctx.Pool(2) as pool:
        pool.map(_spin, [1000, 1000])  # start both workers before timing
        for _ in range(repeats):
            t = time.perf_counter()
            _spin(n)
            _spin(n)
            serial = time.perf_counter() - t
            t = time.perf_counter()
            pool.map(_spin, [n, n], chunksize=1)
            ratios.append(serial / (time.perf_counter() - t))
    return statistics.median(ratios)
