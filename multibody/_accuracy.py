"""Comparing simulators at equal accuracy.

Each simulator at its cheapest setting within a tolerance of its own converged answer (used by
``benchmarks/bench_multibody.py``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from multibody.errors import SettingsError


def relative_error(result: Sequence, reference: Sequence) -> float:
    """Largest relative error over the items of a result, ``max_i |r_i - ref_i| / |ref_i|``.

    Items are scalars or vectors (e.g. one crawl displacement per gait); norms are Euclidean.
    """
    if len(result) != len(reference) or not len(reference):
        raise SettingsError(
            f"relative_error: {len(result)} results against {len(reference)} reference values"
        )
    errs = []
    for r, ref in zip(result, reference, strict=True):
        scale = float(np.linalg.norm(np.atleast_1d(ref)))
        if scale == 0.0:
            raise SettingsError("relative_error: a reference value is zero")
        errs.append(float(np.linalg.norm(np.atleast_1d(r) - np.atleast_1d(ref))) / scale)
    return max(errs)


@dataclass(frozen=True)
class StepChoice:
    """Outcome of :func:`largest_accurate_step`.

    Attributes
    ----------
    step : float or None
        The largest step of the candidates whose result, and the result of every finer
        candidate, is within the tolerance of the reference; None if even the finest is not.
    errors : dict
        Relative error (see :func:`relative_error`) of every candidate step.
    reference : list
        The result at the reference step.
    """

    step: float | None
    errors: dict[float, float]
    reference: list


def largest_accurate_step(
    run: Callable[[float], Sequence],
    steps: Sequence[float],
    reference_step: float,
    tolerance: float = 0.05,
) -> StepChoice:
    """The largest step whose result is within ``tolerance`` of the converged one.

    A large step that agrees by chance (its error is not monotone) does not count: every finer
    candidate must pass too.

    Parameters
    ----------
    run : callable
        ``run(step)`` -> result (a sequence of scalars or vectors, e.g. one crawl displacement
        per gait, m).
    steps : sequence of float
        Candidate steps, s (any order), all larger than ``reference_step``.
    reference_step : float
        The step of the converged answer, s.
    tolerance : float
        Relative tolerance (0.05: 5 %).

    Returns
    -------
    StepChoice
    """
    if not steps or min(steps) <= reference_step:
        raise SettingsError(
            f"largest_accurate_step: candidate steps {list(steps)} must all exceed the "
            f"reference step {reference_step}"
        )
    reference = list(run(reference_step))
    errors = {float(h): relative_error(list(run(h)), reference) for h in sorted(steps)}
    chosen = None
    for h in sorted(errors):  # finest first: stop at the first failure
        if errors[h] > tolerance:
            break
        chosen = h
    return StepChoice(chosen, errors, reference)


def fastest_accurate(
    candidates: dict[str, tuple[float, Sequence, Sequence]], tolerance: float = 0.05
) -> tuple[str | None, dict[str, float]]:
    """The fastest candidate within ``tolerance`` of its own converged answer.

    Parameters
    ----------
    candidates : dict
        name -> (speed, e.g. a real-time factor; result; that candidate's own converged
        result), results as for :func:`relative_error`.
    tolerance : float
        Relative tolerance.

    Returns
    -------
    name : str or None
        The fastest passing candidate (None if none passes).
    errors : dict
        Relative error of every candidate.
    """
    errors = {k: relative_error(list(r), list(ref)) for k, (_, r, ref) in candidates.items()}
    passing = [k for k in candidates if errors[k] <= tolerance]
    best = max(passing, key=lambda k: candidates[k][0]) if passing else None
    return best, errors
