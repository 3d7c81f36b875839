"""Which phase pattern a network locked to, and whether it is the wanted one.

A network with closed loops of couplings can lock to more than one stable pattern. On a ring of
``n`` oscillators with bias ``2 pi / n`` the wanted travelling wave is one of them, but the
patterns whose lags differ from it by ``2 pi q / n`` for a winding number ``q`` are stable too
while ``|2 pi q / n| < pi / 2``, i.e. for rings of five and more (``q = -1`` is the in-phase
state: every lag 0). Which one a run reaches depends on its start. A tree (a chain, a star)
has a single pattern.

:func:`locked_pattern` names the pattern of a run: its locked lags, whether every pair locked
(circular SD under a bound), whether it is the wanted pattern (every lag within a tolerance of
its desired value), and the winding number of every independent loop of the coupling pairs
relative to the wanted pattern (all zero for the wanted one).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError
from .locking import PhaseLocking
from .phase import wrap

__all__ = ["LockedPattern", "locked_pattern", "loop_basis"]


@dataclass(frozen=True)
class LockedPattern:
    """The phase pattern of one run.

    Attributes
    ----------
    lags : array
        Locked (circular mean) ``phi_j - phi_i`` per pair (rad).
    error : array
        ``wrap(lags - desired)`` per pair (rad).
    locked : bool
        Every pair's circular SD is below ``sd_tol``.
    wanted : bool
        Locked and every ``|error|`` below ``tol``.
    winding : tuple of int
        Per independent loop of the pairs (see :func:`loop_basis`): the sum of the errors around
        it divided by ``2 pi`` (an integer for a locked run; 0 for the wanted pattern).
    tol, sd_tol : float
        The tolerances used (rad).
    """

    lags: np.ndarray
    error: np.ndarray
    locked: bool
    wanted: bool
    winding: tuple[int, ...]
    tol: float
    sd_tol: float

    def describe(self) -> str:
        """One line: the wanted pattern, another pattern, or no lock."""
        if not self.locked:
            return "not phase locked: the lags still drift (circular SD above the bound)"
        if self.wanted:
            return "locked to the wanted phase pattern"
        worst = float(np.max(np.abs(self.error)))
        loops = f", loop winding numbers {list(self.winding)}" if self.winding else ""
        return (
            f"WARNING: locked to another phase pattern than the wanted one (largest lag error "
            f"{worst:.3f} rad{loops}); this network is multistable: start closer to the wanted "
            f"pattern or from another seed"
        )

    def as_dict(self) -> dict:
        """Plain dict for JSON summaries."""
        return {
            "locked": self.locked,
            "wanted": self.wanted,
            "lags_rad": self.lags.tolist(),
            "error_rad": self.error.tolist(),
            "winding": list(self.winding),
            "tol_rad": self.tol,
            "sd_tol_rad": self.sd_tol,
        }


def loop_basis(pairs: Sequence[tuple[int, int]]) -> list[list[tuple[int, int]]]:
    """Independent loops of an undirected graph given by its pairs.

    Returns one loop per pair that closes a cycle of a breadth-first spanning forest, as a list
    of ``(pair_index, sign)`` with ``sign = +1`` where the loop runs along the pair ``(i, j)``
    from ``i`` to ``j`` and ``-1`` against it. The sum of ``sign * lag`` around a loop of a
    locked network is a multiple of ``2 pi``.
    """
    pairs = [(int(i), int(j)) for i, j in pairs]
    nodes = sorted({v for p in pairs for v in p})
    adj: dict[int, list[tuple[int, int, int]]] = {v: [] for v in nodes}
    for k, (i, j) in enumerate(pairs):
        adj[i].append((j, k, +1))
        adj[j].append((i, k, -1))
    parent: dict[int, tuple[int, int, int] | None] = {}
    tree: set[int] = set()
    for root in nodes:
        if root in parent:
            continue
        parent[root] = None
        queue = [root]
        while queue:
            v = queue.pop(0)
            for w, k, s in adj[v]:
                if w not in parent:
                    parent[w] = (v, k, s)
                    tree.add(k)
                    queue.append(w)

    def path_to_root(v: int) -> list[tuple[int, int, int]]:
        out = []
        while parent[v] is not None:
            u, k, s = parent[v]
            out.append((v, k, s))  # edge u -> v with sign s
            v = u
        return out

    loops = []
    for k, (i, j) in enumerate(pairs):
        if k in tree:
            continue
        # loop: i -> j along pair k, then j -> root -> i along the tree
        up_j = path_to_root(j)
        up_i = path_to_root(i)
        nodes_j = [v for v, _, _ in up_j]
        nodes_i = [v for v, _, _ in up_i]
        common = set(nodes_j) & set(nodes_i)
        loop = [(k, +1)]
        for v, kk, s in up_j:  # j up to the common ancestor: against the tree direction
            if v in common:
                break
            loop.append((kk, -s))
        for v, kk, s in up_i:  # common ancestor down to i: along the tree direction
            if v in common:
                break
            loop.append((kk, s))
        loops.append(loop)
    return loops


def locked_pattern(
    lock: PhaseLocking,
    desired: Sequence[float] | None = None,
    tol: float = 0.1,
    sd_tol: float = 0.05,
) -> LockedPattern:
    """Classify the pattern of a :class:`~oscillators.analysis.PhaseLocking` result.

    Parameters
    ----------
    lock
        Phase differences of the run (their window should be the locked part, e.g. the
        second half).
    desired
        Desired lags per pair (rad); default ``lock.desired``.
    tol
        Largest ``|lag - desired|`` of the wanted pattern (rad), 0.1 as the paper's
        convergence measure.
    sd_tol
        Largest circular SD of a locked pair (rad).
    """
    if desired is None:
        if lock.desired is None:
            raise AnalysisError("locked_pattern needs the desired lags (none in the result)")
        desired = lock.desired
    d = np.asarray(desired, dtype=float)
    if d.shape != lock.mean.shape:
        raise AnalysisError(f"desired has {d.size} lags for {lock.mean.size} pairs")
    err = wrap(lock.mean - d)
    locked = bool(np.all(lock.circular_sd < sd_tol))
    winding = tuple(
        int(np.rint(sum(s * err[k] for k, s in loop) / (2 * np.pi)))
        for loop in loop_basis(lock.pairs)
    )
    wanted = locked and bool(np.all(np.abs(err) < tol))
    return LockedPattern(
        lags=np.asarray(lock.mean, dtype=float),
        error=np.asarray(err, dtype=float),
        locked=locked,
        wanted=wanted,
        winding=winding,
        tol=float(tol),
        sd_tol=float(sd_tol),
    )
