"""Potentiometer calibration: the :class:`Calibration` object and its fit from sweeps.

A calibration maps raw readings to joint angles with one scaled polynomial per servo (optionally
with a direction term for hysteresis), its degree chosen by cross-validation and its noise
model fitted on the residuals (thesis 5.1.2). Saved and loaded as JSON.
"""

from identification.calibration.fit import (
    CalibrationConfig,
    CalibrationResiduals,
    calibration_residuals,
    fit_calibration,
)
from identification.calibration.model import (
    Calibration,
)
from identification.calibration.polymap import (
    MonotonicityReport,
    PolynomialMap,
)
from identification.calibration.regression import (
    DegreeSelection,
    ScaledLeastSquares,
    Split,
    fit_polynomial,
    scaled_cost,
    select_degree,
    train_test_split,
)

__all__ = [
    "Calibration",
    "CalibrationConfig",
    "CalibrationResiduals",
    "DegreeSelection",
    "MonotonicityReport",
    "PolynomialMap",
    "ScaledLeastSquares",
    "Split",
    "calibration_residuals",
    "fit_calibration",
    "fit_polynomial",
    "scaled_cost",
    "select_degree",
    "train_test_split",
]
