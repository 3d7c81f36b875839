import math

import numpy as np
import pytest

from oscillators import chain
from oscillators.controllers import (
    CpgController,
    Features,
    FeatureWaveformController,
    FourierController,
    InverseSinusoidalController,
    NeuralOscillatorController,
    SinusoidalController,
    WalkingController,
)

YBOT = ("head_l", "head_r", "spine", "tail")


def _all():
    return {
        "sinusoidal": SinusoidalController(YBOT),
        "ffc": FourierController(YBOT, 1),
        "tfc": FourierController(YBOT, 2),
        "neural": NeuralOscillatorController(YBOT),
        "invsin": InverseSinusoidalController(YBOT),
        "cpg": CpgController(chain(4, bias=math.pi / 3)),
        "waveform": FeatureWaveformController(3, Features(skew=False)),
        "walking": WalkingController("reduced"),
    }


_CACHE = {}


@pytest.fixture(scope="session")
def controllers():
    if not _CACHE:
        _CACHE.update(_all())
    return _CACHE


def random_population(controller, m, seed=0):
    lo, hi = controller.layout.bounds()
    rng = np.random.default_rng(seed)
    return lo + (hi - lo) * rng.random((m, len(lo)))
