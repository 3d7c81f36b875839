import numpy as np
import pytest

from identification.calibration import CalibrationConfig, fit_calibration
from identification.io import SynthSweepConfig, synthesize_sweeps


@pytest.fixture(scope="session")
def sweeps():
    return synthesize_sweeps(SynthSweepConfig(), seed=1)


@pytest.fixture(scope="session")
def calibration(sweeps):
    return fit_calibration(sweeps, CalibrationConfig(method="forward"))


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
