"""A cheap stand-in task: checks engines and measures their overhead without a robot.

:class:`ToyTask` scores a parameter vector by a smooth peak plus noise drawn from the
candidate's own random stream (so records show whether the randomness follows the candidate
and not the worker), burns a chosen amount of CPU, and reproduces the failure modes of a real
evaluation on request: an exception, a hang, a NaN (any NaN parameter gives a NaN fitness), a
crash of the evaluating process.
"""

from __future__ import annotations

import os
import signal
import time
from dataclasses import dataclass

import numpy as np

from .records import Candidate, EvaluationFailed, TaskResult

__all__ = ["ToyTask"]


@dataclass(frozen=True)
class ToyTask:
    """``fitness = 1 / (1 + |p - target|^2) + noise * N(0, 1)`` with switchable failures.

    Parameters
    ----------
    target : float
        Location of the peak in every coordinate.
    noise : float
        SD of the additive noise, drawn from :meth:`Candidate.rng`.
    work : int
        Rounds of a small matrix product per evaluation (CPU load, ~10 us each).
    sleep : float
        Seconds to sleep per evaluation (a stand-in for a long simulation).
    hang_above, raise_above, fall_above, crash_above : float, optional
        When ``params[0]`` exceeds the value: sleep for an hour (a hung evaluation), raise
        ``RuntimeError``, raise :class:`EvaluationFailed` ``"fell"``, or kill the evaluating
        process with SIGKILL (a crash inside a library).
    """

    target: float = 0.5
    noise: float = 0.0
    work: int = 0
    sleep: float = 0.0
    hang_above: float | None = None
    raise_above: float | None = None
    fall_above: float | None = None
    crash_above: float | None = None

    def __call__(self, candidate: Candidate) -> TaskResult:
        """Score ``candidate``."""
        p = candidate.vector
        lead = float(p[0]) if p.size else 0.0
        if self.crash_above is not None and lead > self.crash_above:
            os.kill(os.getpid(), signal.SIGKILL)
        if self.hang_above is not None and lead > self.hang_above:
            time.sleep(3600.0)
        if self.raise_above is not None and lead > self.raise_above:
            raise RuntimeError(f"toy failure at params[0] = {lead}")
        if self.fall_above is not None and lead > self.fall_above:
            raise EvaluationFailed("fell", "toy fall", {"lead": lead})
        m = np.full((8, 8), 0.1)
        for _ in range(self.work):
            m = np.tanh(m @ m)
        if self.sleep:
            time.sleep(self.sleep)
        d2 = float(np.sum((p - self.target) ** 2))
        fitness = 1.0 / (1.0 + d2) + self.noise * float(candidate.rng().normal())
        return TaskResult(fitness, {"distance2": d2, "work_check": float(m[0, 0])})
