"""Studies of the paper and the thesis run on the co-simulation engine.

* :mod:`cosim.studies.paper` -- sparse and delayed communication in a distributed CPG, with
  and without the snake body (paper section 5.1, Figs. 8 and 9).
* :mod:`cosim.studies.hoap3` -- the thesis's chapter 4 on HOAP-3: the feature waveform
  fitted to the model-based reference walk, the crescendo start, the evolution's fitness
  (import it by its module path).
* :mod:`cosim.studies.thesis` -- the thesis's chapter 3 controller tables (sine, Fourier,
  neural oscillator, inverse sinusoid) evolved and evaluated on the evaluation engine.

The engine (:mod:`cosim`) never imports this package.
"""

from .paper import ChainSetup, body_reference_lags, convergence_trial, delay_trial, joint_phases

_THESIS = ("STUDIES", "StudySettings", "run_study")


def __getattr__(name: str):
    # the thesis study loads lazily, so ``python -m cosim.studies.thesis`` runs it cleanly
    if name in _THESIS:
        from . import thesis

        return getattr(thesis, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "STUDIES",
    "ChainSetup",
    "StudySettings",
    "body_reference_lags",
    "convergence_trial",
    "delay_trial",
    "joint_phases",
    "run_study",
]
