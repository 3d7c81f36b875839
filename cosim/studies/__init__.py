"""Studies of the paper and the thesis run on the co-simulation engine.

* :mod:`cosim.studies.paper` -- sparse and delayed communication in a distributed CPG, with
  and without the snake body (paper section 5.1, Figs. 8 and 9).

The engine (:mod:`cosim`) never imports this package.
"""

from .paper import ChainSetup, body_reference_lags, convergence_trial, delay_trial, joint_phases

__all__ = ["ChainSetup", "body_reference_lags", "convergence_trial", "delay_trial", "joint_phases"]
