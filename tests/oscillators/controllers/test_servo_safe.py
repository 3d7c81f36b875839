import numpy as np
import pytest

from oscillators.controllers import ControllerParameterError, ServoLag, ServoLimits

from .conftest import random_population

KINDS = ["sinusoidal", "ffc", "tfc", "neural", "invsin", "cpg", "waveform", "walking"]


@pytest.mark.parametrize("kind", KINDS)
def test_every_controller_stays_in_range_and_rate(controllers, kind):
    c = controllers[kind]
    ps = random_population(c, 6, seed=3)
    lim = ServoLimits(-0.4, 0.3, max_rate=2.0)
    res = c.simulate(ps, 200, dt=0.01, limits=lim, plant=ServoLag(0.03))
    u = res.setpoints
    assert u.min() >= -0.4 - 1e-12 and u.max() <= 0.3 + 1e-12
    du = np.abs(np.diff(np.concatenate([np.zeros((6, 1, c.n_modules)), u], axis=1), axis=1))
    assert du.max() <= 2.0 * 0.01 + 1e-12


def test_clamp_is_active_for_a_wide_sinusoid(controllers):
    c = controllers["sinusoidal"]
    p = c.parameters({"A[spine]": 1.5, "O[spine]": 1.0})
    u = c.simulate(p, 200, limits=ServoLimits()).setpoints[0, :, 2]
    assert u.max() == pytest.approx(np.pi / 2)
    t = np.arange(200) * 0.01
    raw = 1.5 * np.sin(2 * np.pi * 0.5 * t) + 1.0
    np.testing.assert_allclose(u, np.clip(raw, -np.pi / 2, np.pi / 2), atol=1e-12)


def test_limits_validation():
    with pytest.raises(ControllerParameterError, match="max_rate"):
        ServoLimits(max_rate=0.0)
    with pytest.raises(ControllerParameterError, match="lower <= upper"):
        ServoLimits(1.0, -1.0)
    with pytest.raises(ControllerParameterError, match="one value per module"):
        ServoLimits((0.0, 0.0), (1.0, 1.0)).vector(3)
    with pytest.raises(ControllerParameterError, match="tau"):
        ServoLag(-1.0)


def test_per_module_limits(controllers):
    c = controllers["sinusoidal"]
    lim = ServoLimits((-0.1, -0.2, -0.3, -0.4), (0.1, 0.2, 0.3, 0.4))
    u = c.simulate(c.layout.defaults(), 300, limits=lim).setpoints[0]
    np.testing.assert_allclose(u.max(axis=0), [0.1, 0.2, 0.3, 0.4])
