"""Powell's direction-set method on the unit box, for noisy objectives measured online.

The structure is scipy's bounded Powell (``scipy.optimize.minimize(method="Powell")``, which
follows Numerical Recipes' ``powell``): one line search along each direction, the extrapolated
point, and the direction of largest decrease replaced by the iteration's net move. Two things
differ, both for an objective that is measured on a moving robot rather than computed:

* **A line search never loses ground.** scipy's bounded line search returns the best point of
  its own bounded Brent search over the whole feasible segment, even when that is worse than
  the current point, whose value it already holds. On a smooth function the segment's best
  is seldom worse; on a noisy, multimodal speed landscape it often is: four of six online
  quadruped runs (example 56, 2026-12-17) ended on points of 0.3 cm/s after passing 2 cm/s,
  because the last new direction's segment held only slow gaits. Here the search keeps the
  current point unless the line's best point measured faster.
* **The line tolerance is in parameter units.** Each direction is scaled to a largest
  component of 1 before its search, so ``xtol`` (the paper's tol_Brent, 0.05) is a distance
  on the [0, 1]-scaled parameters for every direction, also for the short net-move
  directions of later iterations.

Evaluations are counted; the search stops when ``maxfev`` is reached, with the best point it
holds.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["PowellOutcome", "powell_minimize"]


@dataclass
class PowellOutcome:
    """Result of :func:`powell_minimize`.

    Attributes
    ----------
    x : ndarray
        Final point (in the unit box).
    fun : float
        Its value, as measured when the search accepted it.
    success : bool
        True when the relative decrease of an iteration fell below ``ftol``; False when the
        evaluation budget ran out first.
    nfev : int
        Evaluations of the objective.
    """

    x: np.ndarray
    fun: float
    success: bool
    nfev: int


class _Budget(Exception):
    """The evaluation budget is spent."""


def _segment(z: np.ndarray, d: np.ndarray) -> tuple[float, float]:
    """The alphas with ``z + alpha d`` inside the unit box (``d`` not zero)."""
    lo, hi = -np.inf, np.inf
    for zi, di in zip(z, d, strict=True):
        if di > 0:
            lo, hi = max(lo, -zi / di), min(hi, (1.0 - zi) / di)
        elif di < 0:
            lo, hi = max(lo, (1.0 - zi) / di), min(hi, -zi / di)
    return lo, hi


def powell_minimize(
    f: Callable[[np.ndarray], float],
    z0: np.ndarray,
    xtol: float = 0.05,
    ftol: float = 0.02,
    maxfev: int = 200,
    callback: Callable[[np.ndarray], None] | None = None,
) -> PowellOutcome:
    """Minimise ``f`` over the unit box ``[0, 1]^n`` from ``z0`` with Powell's method.

    Parameters
    ----------
    f : callable
        Objective of a point of the unit box (a speed measured online: -speed).
    z0 : array
        Start, inside the box.
    xtol : float
        Line-search tolerance on the scaled parameters (the paper's tol_Brent).
    ftol : float
        Relative decrease of an iteration below which the search has converged (tol_Powell).
    maxfev : int
        Budget of evaluations.
    callback : callable, optional
        Called with the current point after each iteration's line searches.
    """
    from scipy.optimize import minimize_scalar

    z = np.clip(np.asarray(z0, dtype=float), 0.0, 1.0)
    n = z.size
    nfev = 0

    def g(x: np.ndarray) -> float:
        nonlocal nfev
        if nfev >= maxfev:
            raise _Budget
        nfev += 1
        return float(f(x))

    def line(z: np.ndarray, fz: float, d: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
        scale = float(np.max(np.abs(d)))
        if scale == 0.0:
            return z, fz, d
        d = d / scale
        lo, hi = _segment(z, d)
        if not hi - lo > 0.0:
            return z, fz, d
        r = minimize_scalar(lambda a: g(np.clip(z + a * d, 0.0, 1.0)), bounds=(lo, hi),
                            method="bounded", options={"xatol": xtol})  # fmt: skip
        if r.fun < fz:  # keep the current point unless the line measured better
            return np.clip(z + r.x * d, 0.0, 1.0), float(r.fun), d
        return z, fz, d

    dirs = np.eye(n)
    try:
        fz = g(z)
        x1 = z.copy()
        while True:
            fx, big, ibig = fz, 0.0, 0
            for i in range(n):
                before = fz
                z, fz, _ = line(z, fz, dirs[i])
                if before - fz > big:
                    big, ibig = before - fz, i
            if callback is not None:
                callback(z)
            if 2.0 * (fx - fz) <= ftol * (abs(fx) + abs(fz)) + 1e-20:
                return PowellOutcome(z, fz, True, nfev)
            move = z - x1
            x1 = z.copy()
            _, reach = _segment(z, move)
            fx2 = g(np.clip(z + min(reach, 1.0) * move, 0.0, 1.0))
            if fx > fx2:
                t = 2.0 * (fx + fx2 - 2.0 * fz) * (fx - fz - big) ** 2 - big * (fx - fx2) ** 2
                if t < 0.0:
                    z, fz, d = line(z, fz, move)
                    if np.any(d):
                        dirs[ibig] = dirs[-1]
                        dirs[-1] = d
    except _Budget:
        return PowellOutcome(z, fz, False, nfev)
