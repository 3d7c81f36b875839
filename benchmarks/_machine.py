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

__all__ = ["interleaved", "parallel_ceiling"]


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


def interleaved(engines: dict, task, candidates: list, round_size: int) -> tuple[dict, dict]:
    """Wall time of every engine on the same candidates, measured in alternating rounds.

    The batch is cut into rounds of ``round_size`` candidates; in each round every engine
    evaluates that round (the order rotates from round to round), so a drift of the machine's
    speed over minutes (2x here) falls on all engines alike instead of on whichever ran last.

    Parameters
    ----------
    engines : dict
        Name -> a started, warmed :class:`cosim.learning.evaluation.Engine`.
    task : callable
        The evaluation task.
    candidates : list of Candidate
        The batch; every engine evaluates all of it.
    round_size : int
        Candidates per round (``2 x workers`` keeps each worker busy).

    Returns
    -------
    walls : dict
        Name -> total wall time over the rounds, s.
    records : dict
        Name -> records in the candidates' order.
    """
    names = list(engines)
    walls = dict.fromkeys(names, 0.0)
    records: dict = {k: [] for k in names}
    for r, i in enumerate(range(0, len(candidates), round_size)):
        chunk = candidates[i : i + round_size]
        for k in names[r % len(names):] + names[: r % len(names)]:
            t = time.perf_counter()
            records[k] += engines[k].evaluate(task, chunk)
            walls[k] += time.perf_counter() - t
    return walls, records
