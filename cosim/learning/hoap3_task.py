"""HOAP-3 walking as a task of the evaluation engine: a 55-vector in, the forward distance out.

:class:`Hoap3Task` is a picklable task for :mod:`cosim.learning.evaluation` (any engine:
serial, local processes, Dask), the humanoid counterpart of
:class:`~cosim.learning.evaluation.GaitTask`. A candidate is the 55-parameter reduced walking
vector of :func:`cosim.studies.hoap3.gene_space` (period, four right-leg joints x 13, the
ankle-roll amplitudes). Each evaluation resets HOAP-3 to the straight standing pose, grows
the waveform in from it over the crescendo (``ramp``, thesis 4.3) and walks ``walk`` more
seconds with set-points every ``control_step``; the robot is built once per worker process
(keyed by model and settings) and reset for every candidate, so equal candidates give equal
records on any engine and number of workers.

Fitness (``Hoap3Spec.fitness``): ``"forward"`` (default), the pelvis's forward (x)
displacement over the scored window, m, clipped at 0 (a robot walking backwards scores 0);
``"distance"``, SPEC's horizontal distance start -> end in any direction. A fall (trunk tilt
or height past :class:`multibody.FallLimits`) is a ``"fell"`` failure with fitness 0, as the
thesis scores falls; a diverged simulation a ``"diverged"`` failure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cosim.learning.evaluation.records import (
    BoundedVector,
    Candidate,
    EvaluationError,
    EvaluationFailed,
    TaskResult,
)

__all__ = ["FITNESS_KINDS", "Hoap3Spec", "Hoap3Task"]

#: What :attr:`Hoap3Spec.fitness` may name.
FITNESS_KINDS = ("forward", "distance")


@dataclass(frozen=True)
class Hoap3Spec:
    """What one HOAP-3 evaluation is.

    Parameters
    ----------
    walk : float
        Scored time after the crescendo, s (SPEC and thesis: 10 s).
    ramp : float
        Crescendo from the standing pose into the waveform, s (not scored).
    control_step : float
        Set-point interval, s.
    fitness : str
        ``"forward"`` (x displacement, clipped at 0) or ``"distance"`` (horizontal, any
        direction), m.
    feed : str, optional
        Set-point feed of the servos (``multibody.FEED_KINDS``); ``None``: the humanoid's
        default (:data:`multibody.HUMANOID_FEED`).
    model : str
        Humanoid model name or file (``multibody.load_humanoid``).
    """

    walk: float = 10.0
    ramp: float = 4.0
    control_step: float = 0.01
    fitness: str = "forward"
    feed: str | None = None
    model: str = "hoap3"

    def __post_init__(self) -> None:
        for name in ("walk", "control_step"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise EvaluationError(f"Hoap3Spec.{name} must be a finite number > 0 s, got {v!r}")
        r = self.ramp
        if not (isinstance(r, int | float) and math.isfinite(r) and r >= 0):
            raise EvaluationError(f"Hoap3Spec.ramp must be a finite number >= 0 s, got {r!r}")
        if self.fitness not in FITNESS_KINDS:
            raise EvaluationError(
                f"Hoap3Spec.fitness must be one of {FITNESS_KINDS}, got {self.fitness!r}"
            )
        from multibody import FEED_KINDS

        if self.feed is not None and self.feed not in FEED_KINDS:
            raise EvaluationError(f"Hoap3Spec.feed must be one of {FEED_KINDS}, got {self.feed!r}")
        n = self.duration / self.control_step
        if abs(n - round(n)) > 1e-9 * max(1.0, n):
            raise EvaluationError(
                f"Hoap3Spec: ramp + walk ({self.duration} s) must be a whole number of control "
                f"steps ({self.control_step} s)"
            )

    @property
    def duration(self) -> float:
        """Simulated time of one evaluation (crescendo + scored walk), s."""
        return float(self.ramp + self.walk)

    def sim_settings(self):
        """The :class:`multibody.SimSettings` of the robot (contact completed by the model)."""
        from multibody import HUMANOID_FEED, SimSettings

        return SimSettings(feed=self.feed or HUMANOID_FEED)


@dataclass(frozen=True)
class Hoap3Task(BoundedVector):
    """Picklable HOAP-3 walking evaluation (build it with :meth:`build`).

    Attributes
    ----------
    spec : Hoap3Spec
        The evaluation.
    names : tuple of str
        The 55 gene names in vector order.
    lower, upper : tuple of float
        Gene ranges (:func:`cosim.studies.hoap3.gene_space`).
    """

    spec: Hoap3Spec
    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]

    @classmethod
    def build(cls, spec: Hoap3Spec | None = None) -> Hoap3Task:
        """The task of ``spec`` with the gene space of the 55-parameter walking map."""
        from cosim.studies.hoap3 import gene_space

        space = gene_space()
        return cls(spec or Hoap3Spec(), space.names, space.low, space.high)

    def space(self):
        """The :class:`~cosim.learning.evolution.GeneSpace` of the candidates."""
        from cosim.learning.evolution import GeneSpace

        return GeneSpace(self.names, self.lower, self.upper)

    def __call__(self, candidate: Candidate) -> TaskResult:
        """Walk HOAP-3 with the candidate's 55-vector (on a worker); see the module text."""
        from cosim.studies.hoap3 import run_waveform
        from multibody import SimulationDiverged

        spec = self.spec
        p = candidate.vector
        if p.shape != (self.size,):
            raise EvaluationError(
                f"candidate {candidate.key} has {p.size} parameters, the HOAP-3 walking task "
                f"takes {self.size} ({self.names[0]}, {self.names[1]}, ...)"
            )
        if not np.all(np.isfinite(p)):
            raise EvaluationFailed("nan", f"non-finite parameters {p.tolist()}")
        sim = _runtime(spec)
        try:
            r = run_waveform(p, spec.duration, spec.ramp, sim=sim, record=False,
                             dt=spec.control_step)  # fmt: skip
        except SimulationDiverged as exc:
            raise EvaluationFailed("diverged", str(exc), {"time_s": exc.time}) from None
        d = r.displacement
        metrics = {
            "forward_m": float(d[0]),
            "lateral_m": float(d[1]),
            "distance_m": float(math.hypot(d[0], d[1])),
            "speed_m_s": float(d[0]) / spec.walk,
            "period_s": float(p[0]),
            "solver_steps": int(r.steps),
        }
        if r.fell:
            metrics["fall_time_s"] = float(r.fall_time)
            raise EvaluationFailed(
                "fell", f"HOAP-3 fell at {r.fall_time:.2f} s (trunk tilt or height)", metrics
            )
        fitness = max(0.0, metrics["forward_m"]) if spec.fitness == "forward" else (
            metrics["distance_m"])  # fmt: skip
        return TaskResult(fitness, metrics)


# per worker process: the built robot per (model, settings)
_RUNTIMES: dict[tuple, object] = {}


def _runtime(spec: Hoap3Spec):
    settings = spec.sim_settings()
    key = (spec.model, settings)
    sim = _RUNTIMES.get(key)
    if sim is None:
        from multibody import build_humanoid, load_humanoid

        sim = _RUNTIMES[key] = build_humanoid(load_humanoid(spec.model), settings)
    return sim
