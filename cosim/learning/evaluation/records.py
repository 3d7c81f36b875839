"""What goes into an evaluation and what comes out: candidates, task results, records.

A :class:`Candidate` is one parameter vector with its identity in the run (run seed,
generation, index, trial). Its random generator derives from that identity only, through
``numpy.random.SeedSequence(run_seed, spawn_key=(generation, index, trial))``, never from the
worker or the order in which workers pick candidates up: the same run gives the same records
on one core, in local processes or on a cluster.

A task (any picklable callable ``task(candidate)``) returns a fitness, a :class:`TaskResult`
(fitness and metrics) or raises :class:`EvaluationFailed` (a fall, a divergence: fitness 0 and
the reason). The engines turn every outcome into one frozen :class:`EvaluationRecord`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import CosimError

__all__ = [
    "FAILURE_KINDS",
    "BoundedVector",
    "Candidate",
    "EngineError",
    "EvaluationError",
    "EvaluationFailed",
    "EvaluationRecord",
    "TaskResult",
    "candidates_of",
]

class BoundedVector:
    """``bounds()`` and ``size`` of a task whose candidates are bounded parameter vectors.

    For frozen dataclasses with the fields ``names``, ``lower`` and ``upper`` (tuples).
    """

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lower, upper)`` of the parameter vector."""
        return np.array(self.lower), np.array(self.upper)

    @property
    def size(self) -> int:
        """Length of the parameter vector."""
        return len(self.names)


#: Failure kinds (the text before the first ``":"`` of :attr:`EvaluationRecord.failure`).
FAILURE_KINDS = ("fell", "diverged", "nan", "timeout", "error", "crashed", "lost", "skipped")


class EvaluationError(CosimError, ValueError):
    """Bad evaluation input (candidate, engine settings, task spec) named with its source."""


class EngineError(CosimError, RuntimeError):
    """The engine itself failed (pool broken too often, scheduler unreachable)."""


class EvaluationFailed(Exception):
    """Raised by a task for a failed evaluation (fitness 0, never a crash of the run).

    Parameters
    ----------
    kind
        One of :data:`FAILURE_KINDS` (``"fell"``, ``"diverged"``, ...).
    message
        What happened, for the record.
    metrics
        What was measured before the failure (e.g. the distance when the robot flipped).
    """

    def __init__(self, kind: str, message: str, metrics: Mapping[str, Any] | None = None):
        if kind not in FAILURE_KINDS:
            raise EvaluationError(f"EvaluationFailed kind must be one of {FAILURE_KINDS}: {kind!r}")
        super().__init__(f"{kind}: {message}")
        self.kind = kind
        self.metrics = dict(metrics or {})


@dataclass(frozen=True)
class Candidate:
    """One parameter vector to evaluate, with its identity in the run.

    Parameters
    ----------
    params : tuple of float
        The parameter vector (units of the task's parameters).
    run_seed : int
        Seed of the whole run (>= 0).
    generation, index : int
        Where the candidate sits in the run (>= 0); an optimiser without generations uses
        ``generation`` for its iteration.
    trial : int
        Evaluations of this (generation, index) before this one (an operator's repeat, a
        replaced seed candidate); gives a repeated evaluation its own random stream.
    """

    params: tuple[float, ...]
    run_seed: int = 0
    generation: int = 0
    index: int = 0
    trial: int = 0

    def __post_init__(self) -> None:
        p = tuple(float(v) for v in np.asarray(self.params, dtype=float).reshape(-1))
        object.__setattr__(self, "params", p)
        for name in ("run_seed", "generation", "index", "trial"):
            v = getattr(self, name)
            if not isinstance(v, int | np.integer) or v < 0:
                raise EvaluationError(f"Candidate.{name} must be an integer >= 0, got {v!r}")
            object.__setattr__(self, name, int(v))

    @property
    def key(self) -> tuple[int, int, int]:
        """``(generation, index, trial)``: unique within a run."""
        return self.generation, self.index, self.trial

    def seed_sequence(self) -> np.random.SeedSequence:
        """The candidate's seed sequence (from the run seed and the identity only)."""
        return np.random.SeedSequence(self.run_seed, spawn_key=self.key)

    @property
    def seed(self) -> int:
        """A 64-bit integer seed derived from :meth:`seed_sequence` (for tools that want one)."""
        return int(self.seed_sequence().generate_state(1, np.uint64)[0])

    def rng(self) -> np.random.Generator:
        """A fresh generator of the candidate's random stream."""
        return np.random.default_rng(self.seed_sequence())

    def stream(self, purpose: int) -> np.random.Generator:
        """A fresh generator of sub-stream ``purpose`` (>= 0) of the candidate's identity.

        Independent of :meth:`rng` and of every other purpose, so a task that draws for two
        things (start angles, initial CPG phases) gets the same numbers for each whatever it
        draws for the other.
        """
        seq = np.random.SeedSequence(self.run_seed, spawn_key=(*self.key, 1 << 32, int(purpose)))
        return np.random.default_rng(seq)

    @property
    def vector(self) -> np.ndarray:
        """``params`` as a float array."""
        return np.array(self.params, dtype=float)


def candidates_of(
    params: Sequence[Sequence[float]] | np.ndarray, run_seed: int = 0, generation: int = 0
) -> list[Candidate]:
    """Candidates ``index = 0, 1, ...`` of one generation from rows of parameters."""
    return [Candidate(tuple(p), run_seed, generation, i) for i, p in enumerate(params)]


@dataclass(frozen=True)
class TaskResult:
    """What a task returns: fitness (>= 0 by convention, larger is better) and metrics."""

    fitness: float
    metrics: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class EvaluationRecord:
    """The outcome of one evaluation.

    Attributes
    ----------
    generation, index, trial : int
        The candidate's identity (see :class:`Candidate`).
    seed : int
        The candidate's derived seed (:attr:`Candidate.seed`).
    fitness : float
        The task's fitness; 0 for every failure.
    metrics : dict
        Task measurements (e.g. ``distance_m``); JSON-ready values.
    failure : str or None
        ``None`` for a valid evaluation, else ``"<kind>: <what happened>"`` with a kind of
        :data:`FAILURE_KINDS`.
    wall_time : float
        Wall-clock time of the evaluation on its worker, s (the only field that may differ
        between engines).
    """

    generation: int
    index: int
    trial: int
    seed: int
    fitness: float
    metrics: Mapping[str, Any]
    failure: str | None
    wall_time: float

    @property
    def key(self) -> tuple[int, int, int]:
        """``(generation, index, trial)``."""
        return self.generation, self.index, self.trial

    @property
    def ok(self) -> bool:
        """No failure."""
        return self.failure is None

    @property
    def failure_kind(self) -> str | None:
        """The failure's kind (``"timeout"``, ``"fell"``, ...), or None."""
        return None if self.failure is None else self.failure.split(":", 1)[0]

    def outcome(self) -> tuple:
        """Everything but the wall time: equal for equal runs on any engine."""
        return (self.key, self.seed, self.fitness, _freeze(self.metrics), self.failure)

    def to_dict(self) -> dict:
        """JSON-ready form (for checkpoints)."""
        return {
            "generation": self.generation,
            "index": self.index,
            "trial": self.trial,
            "seed": str(self.seed),  # 64-bit: keep it exact in JSON readers using doubles
            "fitness": self.fitness,
            "metrics": dict(self.metrics),
            "failure": self.failure,
            "wall_time": self.wall_time,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> EvaluationRecord:
        """Inverse of :meth:`to_dict`."""
        return cls(
            int(data["generation"]),
            int(data["index"]),
            int(data["trial"]),
            int(data["seed"]),
            float(data["fitness"]),
            dict(data["metrics"]),
            data["failure"],
            float(data["wall_time"]),
        )

    @classmethod
    def failed(
        cls,
        candidate: Candidate,
        failure: str,
        wall_time: float = 0.0,
        metrics: Mapping[str, Any] | None = None,
    ) -> EvaluationRecord:
        """A failure record (fitness 0) for ``candidate``."""
        g, i, t = candidate.key
        return cls(g, i, t, candidate.seed, 0.0, dict(metrics or {}), failure, wall_time)


def _freeze(value: Any) -> Any:
    if isinstance(value, Mapping):
        return tuple(sorted((k, _freeze(v)) for k, v in value.items()))
    if isinstance(value, list | tuple):
        return tuple(_freeze(v) for v in value)
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return value
