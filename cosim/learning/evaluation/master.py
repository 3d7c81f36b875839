"""Fitness of an open-loop sine gait in simulation, through the co-simulation master.

:class:`GaitEvaluator` is the ``evaluate(genome)`` of :func:`cosim.learning.evolution.evolve`
for :func:`~cosim.learning.evolution.sine_gait_space` genomes: a gait component plays the
set-points over a link (direct by default; any :class:`cosim.LinkSettings`, so delay and loss
apply) to the Exudyn plant, and the master's metrics measure the crawl: fitness = planar
distance from start to end (m), 0 if the robot ends flipped or the simulation diverges (as a
fall on the robot).
"""

from __future__ import annotations

import numpy as np

from ...adapters import FunctionComponent, RobotPlant
from ...links import LinkSettings
from ...master import Master
from ...metrics import Distance, Falls
from ...ports import Port
from ..evolution import genome_to_sine_gait

__all__ = ["GaitEvaluator"]


class GaitEvaluator:
    """``evaluator(genome) -> fitness`` (m) of a sine-gait genome, one master run each.

    Every evaluation starts from the robot at rest: the master resets the plant, and a reset
    robot runs as a freshly built one, to the last bit.
    The gait's set-points at ``t`` drive the plant's step from ``t`` to ``t + step``, with
    amplitudes ramped in over ``ramp`` s.

    Parameters
    ----------
    morphology
        A :class:`multibody.Morphology` or a built-in name / file.
    duration
        Evaluation time (s).
    settings
        :class:`multibody.SimSettings` of the plant.
    step
        Set-point interval and plant macro step (s).
    ramp
        Amplitude ramp-in (s).
    link
        Settings of the set-point link from the gait to the plant (default direct).
    seed
        Master seed (the link's random generator).

    Attributes
    ----------
    diverged
        Messages of the evaluations that diverged (fitness 0).
    log
        Per evaluation: ``distance_m``, ``falls``, ``upright``, ``fitness``.
    """

    def __init__(
        self,
        morphology="ybot",
        duration: float = 10.0,
        settings=None,
        step: float = 0.01,
        ramp: float = 1.0,
        link: LinkSettings | None = None,
        seed: int = 0,
    ) -> None:
        self.plant = RobotPlant("plant", morphology, settings, step)
        self.n_joints = self.plant.sim.n_joints
        self.joint_names = tuple(self.plant.sim.joint_names)
        self.duration = float(duration)
        self.ramp = float(ramp)
        self._gait = None
        player = FunctionComponent(
            "gait",
            step,
            lambda t, dt, u: {"q_ref": self._gait.targets(t, self.ramp)},
            outputs=[Port("q_ref", self.n_joints, "rad", "gait set-points")],
            feedthrough=True,
        )
        m = Master(tick=0.001, seed=seed)  # events only at the steps: a fine tick is free
        m.add(player, self.plant)
        m.connect("gait.q_ref", "plant.q_ref", link)
        m.add_metric("distance", Distance("plant.position"))
        m.add_metric("falls", Falls("plant.upright"))
        self.master = m
        self.diverged: list[str] = []
        self.log: list[dict] = []

    def __call__(self, genome: np.ndarray) -> float:
        """Run the gait of ``genome`` for ``duration``; return the fitness (m)."""
        from multibody import SimulationDiverged

        self._gait = genome_to_sine_gait(genome, self.n_joints)
        m = self.master
        m.initialize()
        try:
            m.run(self.duration)
        except SimulationDiverged as exc:
            self.diverged.append(str(exc))
            self.log.append({"distance_m": 0.0, "falls": 0, "upright": False, "fitness": 0.0})
            return 0.0
        falls = m.metric("falls")
        distance = m.metric("distance").value()
        fitness = distance if falls.upright else 0.0
        self.log.append(
            {
                "distance_m": distance,
                "falls": falls.value(),
                "upright": falls.upright,
                "fitness": fitness,
            }
        )
        return fitness

    def close(self) -> None:
        """Close the master's components."""
        self.master.close()
