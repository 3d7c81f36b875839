"""Potentiometer noise: a position-dependent Gaussian model, its fit and a heteroscedasticity test.

The calibration residuals' spread depends on the position; the model (and the Breusch-Pagan
test that decides whether the dependence is real) feeds the measurement noise of the filters.
"""

from identification.noise.potentiometer import (
    HeteroscedasticityTest,
    PotentiometerNoise,
    breusch_pagan_test,
    fit_noise_model,
    residual_sd_by_position,
)

__all__ = [
    "HeteroscedasticityTest",
    "PotentiometerNoise",
    "breusch_pagan_test",
    "fit_noise_model",
    "residual_sd_by_position",
]
