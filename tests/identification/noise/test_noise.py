import numpy as np
import pytest
from scipy import stats

from identification import FitError, ModelError
from identification.io import SynthSweepConfig
from identification.noise import (
    PotentiometerNoise,
    breusch_pagan_test,
    fit_noise_model,
    residual_sd_by_position,
)


def test_recovers_linear_sd(rng):
    truth = PotentiometerNoise((1.96, (5.09 - 1.96) / 180.0))
    angle = rng.uniform(0.0, 180.0, 20000)
    fit = fit_noise_model(angle, truth.sample(angle, rng))
    assert fit.kind == "linear" and fit.variable == "angle_deg"
    assert fit.coefficients[0] == pytest.approx(1.96, rel=0.03)
    assert fit.coefficients[1] == pytest.approx(truth.coefficients[1], rel=0.05)


def test_recovers_quadratic_and_reading_variable(rng):
    truth = PotentiometerNoise((1.0, 0.0, 2e-4), variable="reading")
    reading = rng.uniform(60.0, 210.0, 30000)
    fit = fit_noise_model(reading, truth.sample(reading, rng), degree=2, variable="reading")
    grid = np.linspace(60, 210, 7)
    np.testing.assert_allclose(fit.sd(grid), truth.sd(grid), rtol=0.05)


def test_fit_from_synthetic_sweeps(calibration):
    truth = SynthSweepConfig()
    grid = np.array([10.0, 90.0, 160.0])
    # the linear fit absorbs part of the end-zone variance; within 15 % of the truth
    np.testing.assert_allclose(calibration.reading_sd(grid), truth.linear_sd(grid), rtol=0.15)
    assert calibration.heteroscedasticity.heteroscedastic


def test_breusch_pagan_against_independent_regression(rng):
    x = rng.uniform(0, 180, 3000)
    e = rng.normal(0, 1, x.size) * (1.0 + x / 90.0)
    test = breusch_pagan_test(x, e)
    ref = stats.linregress(x, e**2)
    assert test.statistic == pytest.approx(x.size * ref.rvalue**2, rel=1e-9)
    assert test.p_value < 1e-6 and test.heteroscedastic
    weak = breusch_pagan_test(x, rng.normal(0, 1, x.size) * (1.0 + x / 5000.0))
    assert weak.p_value == pytest.approx(stats.chi2.sf(weak.statistic, weak.dof), rel=1e-10)


def test_breusch_pagan_size_under_the_null():
    rng = np.random.default_rng(0)
    rejections = sum(
        breusch_pagan_test(x := rng.uniform(0, 1, 400), rng.normal(size=400)).heteroscedastic
        for _ in range(400)
    )
    # 5 % level: binomial(400, 0.05) has mean 20, sd 4.4
    assert 5 <= rejections <= 36
    assert x.size == 400


def test_binned_sd(rng):
    x = np.repeat(np.arange(10.0), 500)
    r = rng.normal(0, 1, x.size) * (1 + x)
    centers, sd, counts = residual_sd_by_position(x, r, width=1.0)
    np.testing.assert_allclose(sd, 1 + np.arange(10.0), rtol=0.1)
    assert counts.tolist() == [500] * 10 and centers[0] == 0.5


def test_noise_model_dict_round_trip_and_validation():
    noise = PotentiometerNoise((2.0, 0.01, 1e-5), variable="reading", sd_floor=0.5)
    assert PotentiometerNoise.from_dict(noise.to_dict()) == noise
    assert noise.sd(-200.0) == 0.5  # polynomial 0.4 < floor: the floor keeps sd positive
    assert isinstance(noise.sd(3.0), float) and noise.sd(np.ones(3)).shape == (3,)
    with pytest.raises(ModelError):
        PotentiometerNoise(())
    with pytest.raises(ModelError):
        PotentiometerNoise((1.0,), variable="volts")
    with pytest.raises(FitError):
        fit_noise_model([1.0, 2.0], [0.1, 0.2])
