"""Tabular Q-learning (thesis Algorithm 5): optimistic table, epsilon-greedy, masked updates."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from cosim.learning.qlearning.errors import QLearningError

__all__ = ["QSettings", "epsilon_greedy", "greedy", "new_table", "q_update"]


@dataclass(frozen=True)
class QSettings:
    """Learning parameters (thesis Table 6.1; every value is R: the table's values are lost).

    Parameters
    ----------
    alpha : float
        Learning rate (R: 0.1).
    gamma : float
        Discount per learning step (R: 0.9; Algorithm 4 prints none, eq. 6.12 is lost).
    epsilon : float
        Exploration probability of the epsilon-greedy policy (R: 0.1).
    q0 : float
        Optimistic initial value of every valid pair (R: 20, above the ``1 / (1 - gamma) = 10``
        that rewards of about ``exp(0) = 1`` per step earn).
    """

    alpha: float = 0.1
    gamma: float = 0.9
    epsilon: float = 0.1
    q0: float = 20.0

    def __post_init__(self) -> None:
        for k, lo, hi in (("alpha", 0.0, 1.0), ("gamma", 0.0, 1.0), ("epsilon", 0.0, 1.0)):
            v = getattr(self, k)
            if not (isinstance(v, int | float) and lo <= v <= hi) or (k == "alpha" and v == 0):
                raise QLearningError(f"QSettings.{k} must be in ({lo}, {hi}], got {v!r}")
        if not (isinstance(self.q0, int | float) and math.isfinite(self.q0)):
            raise QLearningError(f"QSettings.q0 must be a finite number, got {self.q0!r}")

    def as_dict(self) -> dict:
        """JSON-ready copy."""
        return asdict(self)


def new_table(valid: np.ndarray, q0: float) -> np.ndarray:
    """Q-table of shape ``valid.shape``: ``q0`` on valid pairs, ``-inf`` on invalid ones."""
    return np.where(valid, float(q0), -np.inf)


def q_update(
    table: np.ndarray,
    s: int,
    a: int,
    r: float,
    s_next: int,
    terminal: bool,
    alpha: float,
    gamma: float,
) -> float:
    """One Q-learning update in place; returns the new ``Q(s, a)``.

    ``Q(s,a) += alpha (r + gamma max_a' Q(s',a') - Q(s,a))`` (eq. 6.12, Algorithm 5 line 10); a
    terminal (flipped) step uses the reward alone: ``Q(s,a) += alpha (r - Q(s,a))`` (line 13).
    Invalid pairs hold ``-inf`` and never win the max.
    """
    old = table[s, a]
    if not np.isfinite(old):
        raise QLearningError(f"q_update: action {a} is not valid in state {s}")
    target = r if terminal else r + gamma * float(np.max(table[s_next]))
    new = old + alpha * (target - old)
    table[s, a] = new
    return float(new)


def greedy(table: np.ndarray, s: int) -> int:
    """Valid action of highest value in state ``s`` (the first of ties: deterministic)."""
    return int(np.argmax(table[s]))


def epsilon_greedy(
    table: np.ndarray, s: int, valid: np.ndarray, epsilon: float, rng: np.random.Generator
) -> int:
    """Epsilon-greedy action (eq. 6.13) among the valid ones; ties broken at random.

    With probability ``epsilon`` a uniformly random valid action, otherwise one of the
    highest-valued ones (random among ties, which optimistic initial values make common).
    """
    idx = np.flatnonzero(valid)
    if rng.random() < epsilon:
        return int(idx[rng.integers(idx.size)])
    row = table[s, idx]
    best = idx[row == row.max()]
    return int(best[0] if best.size == 1 else best[rng.integers(best.size)])
