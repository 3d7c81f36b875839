"""Identification of servos and sensors: potentiometer calibration, noise, Kalman filters.

Public subpackages, each with its ``__all__``:

- :mod:`identification.calibration`: the :class:`~identification.calibration.Calibration`
  (reading <-> angle, JSON) and its fit from sweeps;
- :mod:`identification.noise`: position-dependent potentiometer noise and its test;
- :mod:`identification.kalman`: process models, Kalman filter and RTS smoother, consistency
  tests, noise tuning, filtering of a recorded trace;
- :mod:`identification.servo`: the rate-limited second-order servo model and its fit;
- :mod:`identification.io`: sweeps and trace CSV files, synthetic data sets.

Exceptions are :mod:`identification.errors` (exported here). Plots live in
:mod:`identification.plots` (matplotlib, imported on demand); command lines in
:mod:`identification.calibrate`, :mod:`identification.filter` and :mod:`identification.synth`.
The names this package exported flat until 0.2 still work, with a ``DeprecationWarning``
naming their new home. See ``docs/identification.md``.
"""

from __future__ import annotations

import importlib
import warnings

from identification import calibration, io, kalman, noise, servo
from identification.errors import (
    CalibrationFileError,
    CalibrationRangeError,
    FitError,
    IdentificationError,
    ModelError,
)

__all__ = [
    "CalibrationFileError",
    "CalibrationRangeError",
    "FitError",
    "IdentificationError",
    "ModelError",
    "calibration",
    "io",
    "kalman",
    "noise",
    "servo",
]

_MOVED_TO = {
    "identification.calibration": calibration.__all__,
    "identification.noise": noise.__all__,
    "identification.kalman": kalman.__all__,
    "identification.servo": servo.__all__,
    "identification.io": io.__all__,
    # The CPG's amplitude dynamics are oscillator analysis; identification does not depend on
    # oscillators, so this deprecated alias is resolved only when it is used.
    "oscillators.analysis": [
        "CpgDynamicsReport",
        "analyse_cpg_amplitude",
        "cpg_amplitude_step",
        "cpg_amplitude_system",
        "cpg_settling_time",
    ],
}
_DEPRECATED = {name: module for module, names in _MOVED_TO.items() for name in names}


def __getattr__(name: str) -> object:
    """Deprecated flat names (``identification.Calibration`` and so on), for one release."""
    module = _DEPRECATED.get(name)
    if module is None:
        raise AttributeError(f"module 'identification' has no attribute {name!r}")
    warnings.warn(
        f"identification.{name} is deprecated and will be removed in the next release; "
        f"import it from {module}",
        DeprecationWarning,
        stacklevel=2,
    )
    return getattr(importlib.import_module(module), name)
