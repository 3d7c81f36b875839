"""Drivers that learn gaits on top of the co-simulation engine.

* :mod:`cosim.learning.evolution` -- offline GA/ES evolution of gait parameters (thesis 5.3.1)
  and :class:`GaitEvaluator`, its fitness through the :class:`cosim.Master`;
* :mod:`cosim.learning.online` -- online Powell / grid search while the robot keeps moving
  (paper 4.2, 5.2), the robot stepped by the master so links, delay and loss apply;
* :mod:`cosim.learning.embodied` -- fitness of a gait through the serial board and camera
  (thesis 5.3.2);
* :mod:`cosim.learning.evaluation` -- the evaluation engine the drivers share: batches of
  candidates evaluated serially, in local processes or on a Dask cluster, one record per
  candidate (``docs/evaluation.md``); :class:`GaitEvaluator` lives there.

The engine (:mod:`cosim`) never imports this package; drivers use the engine's public API.
"""

from __future__ import annotations

from .evaluation import GaitEvaluator
from .evolution import (
    EvolutionResult,
    EvolutionSettings,
    GeneSpace,
    GeneticEvolution,
    evolve,
    genome_to_sine_gait,
    sine_gait_space,
)
from .online import OnlineResult, OnlineRobot, SnakeParameters, grid_search, powell_online

__all__ = [
    "BoardEvaluator",
    "EvolutionResult",
    "EvolutionSettings",
    "GaitEvaluator",
    "GeneSpace",
    "GeneticEvolution",
    "OnlineResult",
    "OnlineRobot",
    "SnakeParameters",
    "evolve",
    "genome_to_sine_gait",
    "grid_search",
    "powell_online",
    "sine_gait_space",
]


def __getattr__(name: str):
    if name == "BoardEvaluator":  # imports the hardware package (camera, serial board)
        from .embodied import BoardEvaluator

        return BoardEvaluator
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
