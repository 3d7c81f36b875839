"""Discrete state and action spaces of thesis section 6.4 (states, actions, valid pairs).

Each module's actuator position is discretised to ``levels`` equally spaced positions between
its bounds (eq. 6.14); a state is the vector of the modules' levels, an action the vector of
per-module level changes in {-1, 0, +1} (eq. 6.15). Actions that would take a module past a
bound are invalid (eq. 6.16), so a module has 2 valid actions at a bound and 3 elsewhere and a
robot of ``n`` modules has ``(3 (levels - 2) + 4) ** n`` valid state-action pairs (19^n for 7
levels: 361, 6859, 130321).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from cosim.learning.qlearning.errors import QLearningError

__all__ = ["DiscreteSpaces"]


@dataclass(frozen=True)
class DiscreteSpaces:
    """State and action spaces of ``n_modules`` modules discretised to ``levels`` positions.

    Parameters
    ----------
    lower, upper : tuple of float
        Actuator bounds of each module, rad (joint order).
    levels : int
        Distinct positions per module (thesis: 7), at least 2.

    Notes
    -----
    States are numbered in mixed radix with module 0 the most significant digit; actions the
    same way in base 3 with digit 0, 1, 2 meaning -1, 0, +1 (so action ``(3**n - 1) // 2`` is
    "hold all").
    """

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    levels: int = 7

    def __post_init__(self) -> None:
        lo = np.asarray(self.lower, dtype=float)
        hi = np.asarray(self.upper, dtype=float)
        if lo.ndim != 1 or lo.shape != hi.shape or lo.size == 0:
            raise QLearningError(
                f"DiscreteSpaces: lower and upper need one bound per module, got {self.lower!r} "
                f"and {self.upper!r}"
            )
        if not np.all(hi > lo):
            raise QLearningError(
                f"DiscreteSpaces: every upper bound must exceed its lower bound, got "
                f"lower={self.lower!r}, upper={self.upper!r}"
            )
        if int(self.levels) != self.levels or self.levels < 2:
            raise QLearningError(f"DiscreteSpaces.levels must be an integer >= 2: {self.levels}")

    @cached_property
    def _actions(self) -> np.ndarray:
        return np.array(list(itertools.product((-1, 0, 1), repeat=self.n_modules)), dtype=np.int8)

    @cached_property
    def _valid(self) -> np.ndarray:
        n = self.n_modules
        if self.levels**n * 3**n > 50_000_000:
            raise QLearningError(
                f"DiscreteSpaces: a table of {self.levels}^{n} states x 3^{n} actions is too "
                "large (thesis 6.5.4: infeasible for the six-module Lizard)"
            )
        nxt = self.all_states()[:, None, :] + self._actions[None, :, :]
        return np.all((nxt >= 0) & (nxt < self.levels), axis=2)

    # ------------------------------------------------------------------ sizes
    @property
    def n_modules(self) -> int:
        """Number of modules (actuators)."""
        return len(self.lower)

    @property
    def n_states(self) -> int:
        """Size of the state space, ``levels ** n`` (thesis: 49, 343, 2401)."""
        return self.levels**self.n_modules

    @property
    def n_actions(self) -> int:
        """Size of the action space, ``3 ** n`` (thesis: 9, 27, 81)."""
        return 3**self.n_modules

    @property
    def n_pairs(self) -> int:
        """Valid state-action pairs (thesis: 361, 6859, 130321), ``(3 levels - 2) ** n``.

        Each module has 2 valid moves at either bound and 3 at the ``levels - 2`` inner levels.
        """
        return (3 * self.levels - 2) ** self.n_modules

    @property
    def step_size(self) -> np.ndarray:
        """Distance between neighbouring levels of each module, rad."""
        return (np.asarray(self.upper) - np.asarray(self.lower)) / (self.levels - 1)

    # ------------------------------------------------------------------ encodings
    def all_states(self) -> np.ndarray:
        """Level vectors of every state, shape (n_states, n_modules), in state order."""
        return np.array(
            list(itertools.product(range(self.levels), repeat=self.n_modules)), dtype=np.int64
        )

    def encode(self, level_vector: np.ndarray) -> int:
        """State index of a level vector."""
        s = 0
        for v in np.asarray(level_vector, dtype=np.int64):
            s = s * self.levels + int(v)
        return s

    def decode(self, state: int) -> np.ndarray:
        """Level vector of a state index."""
        out = np.empty(self.n_modules, dtype=np.int64)
        for i in range(self.n_modules - 1, -1, -1):
            state, out[i] = divmod(int(state), self.levels)
        return out

    def action_vector(self, action: int) -> np.ndarray:
        """Per-module level changes (-1, 0, +1) of an action index."""
        return self._actions[int(action)].astype(np.int64)

    def action_index(self, deltas: np.ndarray) -> int:
        """Action index of per-module level changes in {-1, 0, +1}."""
        a = 0
        for d in np.asarray(deltas, dtype=np.int64):
            if d not in (-1, 0, 1):
                raise QLearningError(f"action component must be -1, 0 or +1, got {d}")
            a = a * 3 + int(d) + 1
        return a

    @property
    def hold_action(self) -> int:
        """Index of the action that keeps every module at its level."""
        return (self.n_actions - 1) // 2

    # ------------------------------------------------------------------ masks and positions
    def valid_mask(self, state: int) -> np.ndarray:
        """Boolean mask of the actions valid in ``state`` (none leaves a module's range)."""
        if "_valid" in self.__dict__:
            return self._valid[int(state)]
        nxt = self.decode(state)[None, :] + self._actions
        return np.all((nxt >= 0) & (nxt < self.levels), axis=1)

    def valid_table(self) -> np.ndarray:
        """Valid-action masks of all states, shape (n_states, n_actions) (read-only view)."""
        v = self._valid.view()
        v.flags.writeable = False
        return v

    def module_masks(self, level_vector: np.ndarray) -> np.ndarray:
        """Per-module masks over (-1, 0, +1), shape (n_modules, 3) (Gymnasium MultiDiscrete)."""
        lv = np.asarray(level_vector, dtype=np.int64)
        return np.stack([lv > 0, np.ones_like(lv, dtype=bool), lv < self.levels - 1], axis=1)

    def positions(self, level_vector: np.ndarray) -> np.ndarray:
        """Actuator positions of a level vector, rad."""
        lv = np.asarray(level_vector, dtype=float)
        return np.asarray(self.lower) + lv * self.step_size

    def discretise(self, q: np.ndarray) -> np.ndarray:
        """Level vector of actuator positions ``q`` (rad): the nearest level, corners beyond.

        Thesis 6.4.1: a position within half a step of a level belongs to it; positions
        beyond the bounds belong to the corner levels.
        """
        lv = np.rint((np.asarray(q, dtype=float) - np.asarray(self.lower)) / self.step_size)
        return np.clip(lv, 0, self.levels - 1).astype(np.int64)
