import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.polynomial import Polynomial

from identification import FitError
from identification.calibration import (
    CalibrationConfig,
    PolynomialMap,
    fit_calibration,
    fit_polynomial,
    scaled_cost,
    select_degree,
    train_test_split,
)
from identification.io import SynthSweepConfig, synthesize_sweeps

TRUE_WEIGHTS = (-120.0, 2.2, -4.0e-3, 1.0e-5, 0.0)  # angle(P), deg / count**k


def polynomial_data(rng, n=4000, sd=0.5, weights=TRUE_WEIGHTS):
    reading = rng.uniform(65.0, 210.0, n)
    angle = Polynomial(weights)(reading) + rng.normal(0.0, sd, n)
    return reading, angle


def test_recovers_known_polynomial(rng):
    weights = (-150.0, 2.6, -5.0e-3, 2.0e-5, -2.0e-8)
    reading, angle = polynomial_data(rng, weights=weights)
    fit = fit_polynomial(reading, angle, 4)
    # compare the curve (the raw weights are ill-conditioned) and the scaled coefficients
    grid = np.linspace(70, 205, 50)
    np.testing.assert_allclose(
        fit.mapping.reading_to_angle(grid), Polynomial(weights)(grid), atol=0.1
    )
    # scaled truth: angle = sum c_k u^k with P = mean + scale u
    m = fit.mapping
    truth_scaled = Polynomial(weights)(Polynomial([m.reading_mean, m.reading_scale])).coef
    # standard errors of OLS coefficients: sd * sqrt(diag((X'X)^-1))
    u = (reading - m.reading_mean) / m.reading_scale
    design = np.vander(u, 5, increasing=True)
    se = 0.5 * np.sqrt(np.diag(np.linalg.inv(design.T @ design)))
    np.testing.assert_array_less(np.abs(np.array(m.coefficients) - truth_scaled), 4 * se)
    # the unscaled weights w_k (thesis eq. 5.1) describe the same curve
    np.testing.assert_allclose(
        Polynomial(m.unscaled_coefficients)(grid), m.reading_to_angle(grid), atol=1e-6
    )
    assert fit.train_rmse_deg == pytest.approx(0.5, rel=0.05)
    assert fit.condition_number < 50  # feature scaling keeps degree 4 well conditioned


def test_split_is_seeded_and_disjoint():
    a, b, c = (train_test_split(1000, 0.2, seed) for seed in (7, 7, 8))
    np.testing.assert_array_equal(a.train, b.train)
    assert not np.array_equal(a.train, c.train)
    assert a.test.size == 200 and a.train.size == 800
    assert np.intersect1d(a.train, a.test).size == 0
    np.testing.assert_array_equal(np.union1d(a.train, a.test), np.arange(1000))
    with pytest.raises(FitError):
        train_test_split(10, 1.2)


def test_calibration_split_reproducible(sweeps):
    cfg = CalibrationConfig(split_seed=3)
    one, two = fit_calibration(sweeps, cfg), fit_calibration(sweeps, cfg)
    assert one.test_rmse_deg == two.test_rmse_deg
    assert one.maps["pooled"].coefficients == two.maps["pooled"].coefficients
    other = fit_calibration(sweeps, CalibrationConfig(split_seed=4))
    assert other.test_rmse_deg != one.test_rmse_deg


def test_select_degree_finds_the_true_degree(rng):
    reading, angle = polynomial_data(rng, sd=0.3)
    selection = select_degree(reading, angle, (1, 2, 3, 4, 5, 6))
    assert selection.degree == 3
    assert selection.cv_rmse_deg[0] > 2 * selection.cv_rmse_deg[2]


def test_monotonicity_and_inversion():
    bumpy = PolynomialMap((0.0, 1.0, 0.0, -1.0), 0.0, 1.0, -1.0, 1.0)  # u - u^3
    report = bumpy.check_monotonic()
    assert not report.monotonic
    np.testing.assert_allclose(sorted(report.turning_points), [-1 / np.sqrt(3), 1 / np.sqrt(3)])
    with pytest.raises(FitError, match="not monotonic"):
        report.raise_if_bad("test map")
    good = PolynomialMap((90.0, 60.0, -3.0, 1.0), 138.0, 40.0, 65.0, 210.0)
    report = good.check_monotonic()
    assert report.monotonic and report.increasing and report.roundtrip_error < 1e-9
    angles = np.linspace(-20.0, 200.0, 101)  # includes the linear continuations
    np.testing.assert_allclose(
        good.reading_to_angle(good.angle_to_reading(angles)), angles, atol=1e-8
    )
    assert isinstance(good.angle_to_reading(90.0), float)


def test_synthetic_calibration_accuracy(sweeps):
    truth = SynthSweepConfig()
    direct = fit_calibration(sweeps)
    forward = fit_calibration(sweeps, CalibrationConfig(method="forward"))
    for cal, lo, hi in ((direct, 20.0, 160.0), (forward, 0.0, 180.0)):
        # reading noise 2-5 counts is 2.5-7 deg: the RMSE is the noise, the curve is close
        angles = np.linspace(lo, hi, 29)
        err = cal.reading_to_angle(truth.mean_reading(angles)) - angles
        assert np.max(np.abs(err)) < 1.5
        assert 3.0 < cal.test_rmse_deg < 7.0
        assert cal.train_cost < 0.002 and cal.test_cost < 0.004
    # the direct (thesis) regression is biased at the ends; forward is not
    ends = np.array([0.0, 180.0])
    err_direct = np.abs(direct.reading_to_angle(truth.mean_reading(ends)) - ends)
    err_forward = np.abs(forward.reading_to_angle(truth.mean_reading(ends)) - ends)
    assert err_forward.max() < err_direct.max()


def test_hysteresis_term_recovered():
    config = SynthSweepConfig(hysteresis=4.0, servos=2, sweeps_per_servo=6)
    data = synthesize_sweeps(config, seed=2)
    cal = fit_calibration(data, CalibrationConfig(hysteresis=True, method="forward"))
    slope = 180.0 / (config.reading_at_max - config.reading_at_min)  # deg per count
    # up readings are 2 counts low, so the same reading means an angle 2 * slope higher
    assert cal.maps["pooled"].hysteresis_deg == pytest.approx(2.0 * slope, rel=0.2)
    up = cal.reading_to_angle(150.0, direction="up")
    down = cal.reading_to_angle(150.0, direction="down")
    assert up - down == pytest.approx(4.0 * slope, rel=0.2)


def test_per_servo_fits(sweeps):
    cal = fit_calibration(sweeps, CalibrationConfig(per_servo=True))
    assert cal.servos == sweeps.servos
    for servo in sweeps.servos:
        assert cal.servo_stats[servo]["n_test"] > 100
    # servos differ by their offsets/gains: their maps differ by a few degrees
    a = cal.reading_to_angle(140.0, servo="0")
    b = cal.reading_to_angle(140.0, servo="1")
    assert a != b and abs(a - b) < 6.0


def test_degree_auto_in_calibration(sweeps):
    cal = fit_calibration(sweeps, CalibrationConfig(degree=None, candidate_degrees=(1, 2, 3, 4)))
    assert cal.degree_selection is not None and cal.degree == cal.degree_selection.degree
    assert cal.degree >= 2  # the synthetic potentiometer is bowed


def test_scaled_cost():
    assert scaled_cost([10.0, 20.0], [10.0, 22.0], 180.0) == pytest.approx(
        0.5 * 0.5 * (2 / 180) ** 2
    )


def test_fit_errors():
    with pytest.raises(FitError):
        fit_polynomial([1.0, 2.0, 3.0], [1.0, 2.0, 3.0], 4)
    with pytest.raises(FitError):
        fit_polynomial(np.ones(20), np.arange(20.0), 2)
    with pytest.raises(FitError):
        CalibrationConfig(method="magic")


@settings(max_examples=30, deadline=None)
@given(
    coefficients=st.lists(st.floats(-3.0, 3.0), min_size=2, max_size=5),
    angles=st.lists(st.floats(-300.0, 300.0), min_size=1, max_size=20),
)
def test_inversion_property(coefficients, angles):
    # make the polynomial monotonic on [-1, 1]: slope c1 dominates the other terms
    coef = list(coefficients)
    coef[1] = 1.0 + sum(k * abs(c) for k, c in enumerate(coef) if k > 1) + abs(coef[1])
    mapping = PolynomialMap(tuple(coef), 100.0, 50.0, 50.0, 150.0)
    assert mapping.check_monotonic().monotonic
    readings = mapping.angle_to_reading(np.array(angles))
    np.testing.assert_allclose(mapping.reading_to_angle(readings), angles, atol=1e-7)
