import numpy as np
import pytest

from identification import ModelError
from identification.kalman import (
    chi2_band,
    chi2_quantile,
    constant_acceleration_model,
    constant_velocity_model,
    dominant_frequency,
    innovation_log_likelihood,
    make_filter,
    nees_test,
    nis_test,
    rts_smooth,
    run_filter,
    sinusoidal_model,
    sinusoidal_offset_model,
    tune_noise,
)

OMEGA, DT, OFFSET = 2 * np.pi * 0.5, 0.02, 90.0


def simulate(model, n, r, rng, x0):
    """Draw a state and measurement sequence from the model itself."""
    x = np.empty((n, model.dim_x))
    dev = np.asarray(x0, float) - model.equilibrium
    chol = np.linalg.cholesky(model.Q + 1e-15 * np.eye(model.dim_x))
    for k in range(n):
        if k:
            dev = model.F @ dev + chol @ rng.normal(size=model.dim_x)
        x[k] = dev + model.equilibrium
    z = x[:, 0] + rng.normal(size=n) * np.sqrt(r(x[:, 0]) if callable(r) else r)
    return x, z


def rmse(a, b):
    return float(np.sqrt(np.mean((np.asarray(a) - b) ** 2)))


def test_filter_beats_raw_readings_on_noisy_sinusoid(rng):
    t = DT * np.arange(1000)
    truth = 40 * np.sin(OMEGA * t + 0.3) + OFFSET
    sd = 2.0 + 4.0 * (truth - 50.0) / 80.0  # position-dependent, 2..6 deg
    z = truth + rng.normal(size=t.size) * sd
    model = sinusoidal_model(OMEGA, 1.0, DT, offset=OFFSET)
    result = run_filter(model, z, lambda p: (2.0 + 4.0 * (p - 50.0) / 80.0) ** 2)
    smooth = rts_smooth(result)
    raw, filt, smo = (
        rmse(z, truth),
        rmse(result.position[50:], truth[50:]),
        rmse(smooth.position, truth),
    )
    assert filt < 0.3 * raw
    assert smo < filt
    np.testing.assert_allclose(smooth.x[-1], result.x_post[-1])
    assert np.all(smooth.P[:, 0, 0] <= result.P_post[:, 0, 0] + 1e-12)


def test_nis_and_nees_consistent_for_correct_model(rng):
    model = sinusoidal_model(OMEGA, 50.0, DT, offset=OFFSET)
    x, z = simulate(model, 3000, 9.0, rng, [OFFSET + 30.0, 0.0])
    result = run_filter(model, z, 9.0, x0=[OFFSET, 0.0], p0=np.diag([40.0**2, 100.0**2]))
    nis = nis_test(result.nis, burn_in=20)
    assert nis.consistent and nis.lower < 1.0 < nis.upper
    assert nis.fraction_inside == pytest.approx(0.95, abs=0.02)
    # NEES samples of one run are autocorrelated: test the last step of independent runs
    last_true, last_est, last_cov = [], [], []
    for _ in range(200):  # the prior is exact, so any step of a run is a valid NEES sample
        xs, zs = simulate(model, 25, 9.0, rng, [OFFSET + 30.0, 0.0])
        run = run_filter(model, zs, 9.0, x0=[OFFSET + 30.0, 0.0], p0=np.diag([1e-9, 1e-9]))
        last_true.append(xs[-1])
        last_est.append(run.x_post[-1])
        last_cov.append(run.P_post[-1])
    nees = nees_test(np.array(last_true), np.array(last_est), np.array(last_cov))
    assert nees.consistent and nees.dof == 2 and nees.n == 200
    overconfident = nees_test(np.array(last_true), np.array(last_est), 0.3 * np.array(last_cov))
    assert not overconfident.consistent


@pytest.mark.parametrize("wrong", ["r_too_small", "omega_wrong", "q_too_small"])
def test_nis_outside_band_for_wrong_model(rng, wrong):
    model = sinusoidal_model(OMEGA, 50.0, DT, offset=OFFSET)
    _, z = simulate(model, 3000, 9.0, rng, [OFFSET + 30.0, 0.0])
    r, used = 9.0, model
    if wrong == "r_too_small":
        r = 0.9
    elif wrong == "omega_wrong":
        used = sinusoidal_model(2.0 * OMEGA, 50.0, DT, offset=OFFSET)
    else:
        used = model.with_noise(0.05)
    nis = nis_test(run_filter(used, z, r).nis, burn_in=20)
    assert not nis.consistent and nis.mean > nis.upper


def test_chi2_band_values():
    lo, hi = chi2_band(1, 1, 0.05)
    assert lo == pytest.approx(0.000982069, rel=1e-5) and hi == pytest.approx(5.023886, rel=1e-6)
    lo, hi = chi2_band(1000, 1, 0.05)
    assert lo == pytest.approx(0.9144, abs=2e-3) and hi == pytest.approx(1.0892, abs=2e-3)
    with pytest.raises(ModelError):
        chi2_band(0, 1)


def test_chi2_quantile_against_scipy_stats():
    from scipy import stats

    q = np.array([1e-6, 0.025, 0.5, 0.975, 1 - 1e-6])
    for dof in (1, 2, 3, 17, 2000):
        np.testing.assert_allclose(chi2_quantile(q, dof), stats.chi2.ppf(q, dof), rtol=1e-10)


def test_joseph_form_update():
    model = sinusoidal_model(OMEGA, 5.0, DT)
    kf = make_filter(model, [10.0, 1.0], np.array([[4.0, 0.5], [0.5, 9.0]]))
    kf.predict()
    p_prior = kf.P.copy()
    r = 2.5
    kf.update(np.array([[12.0]]), R=np.array([[r]]))
    h = model.H
    k = p_prior @ h.T / (h @ p_prior @ h.T + r)
    ikh = np.eye(2) - k @ h
    np.testing.assert_allclose(kf.P, ikh @ p_prior @ ikh.T + r * k @ k.T, rtol=1e-12)
    np.testing.assert_allclose(kf.P, ikh @ p_prior, rtol=1e-10)  # optimal gain: forms agree


def test_missing_measurements_predict_only(rng):
    model = constant_velocity_model(1.0, DT)
    z = 5.0 + 2.0 * DT * np.arange(200) + rng.normal(0, 0.5, 200)
    z[100:110] = np.nan
    result = run_filter(model, z, 0.25)
    np.testing.assert_allclose(result.x_post[105], result.x_prior[105])
    assert np.isnan(result.nis[105]) and np.isfinite(result.nis[111])
    assert result.P_post[109, 0, 0] > result.P_post[99, 0, 0]


def test_lean_likelihood_equals_filterpy_run(rng):
    model = sinusoidal_model(OMEGA, 20.0, DT, offset=OFFSET)
    _, z = simulate(model, 400, 9.0, rng, [OFFSET, 50.0])
    z[17] = np.nan

    def r(p):
        return 4.0 + 0.05 * np.abs(p)

    assert innovation_log_likelihood(model, z, r) == pytest.approx(
        run_filter(model, z, r).log_likelihood, rel=1e-12
    )


def test_tuning_recovers_noise_levels(rng):
    truth = sinusoidal_model(OMEGA, 200.0, DT, offset=OFFSET)
    _, z = simulate(truth, 1000, 16.0, rng, [OFFSET + 20.0, 0.0])
    tuned = tune_noise(truth.with_noise(1.0), z, 1.0)
    assert tuned.success
    assert tuned.r_scale == pytest.approx(16.0, rel=0.15)
    assert 200.0 / 2 < tuned.qc < 200.0 * 2
    assert tuned.log_likelihood >= run_filter(truth, z, 16.0).log_likelihood - 1e-6
    assert not tuned.at_bound


def test_tuning_flags_a_search_bound(rng):
    truth = sinusoidal_model(OMEGA, 200.0, DT, offset=OFFSET)
    _, z = simulate(truth, 600, 16.0, rng, [OFFSET, 0.0])
    tuned = tune_noise(truth.with_noise(1.0), z, 16.0, bounds_log10=(-8.0, 1.0))
    assert tuned.at_bound and tuned.qc == pytest.approx(10.0)


def test_tuned_likelihood_is_a_filterpy_run_at_a_local_maximum(rng):
    # 3 states and a fixed offset noise: Q(qc) = Q(0) + qc Q(1) must hold for the stacked pass
    truth = sinusoidal_offset_model(OMEGA, 50.0, DT, qc_offset=0.5)
    _, z = simulate(truth, 500, 9.0, rng, [OFFSET + 10.0, 0.0, OFFSET])

    def r_base(p):
        return 2.0 + 0.02 * np.abs(p)

    tuned = tune_noise(truth.with_noise(1.0), z, r_base)
    assert tuned.success and not tuned.at_bound

    def loglik(qc, scale):
        return run_filter(truth.with_noise(qc), z, lambda p: scale * r_base(p)).log_likelihood

    assert tuned.log_likelihood == pytest.approx(loglik(tuned.qc, tuned.r_scale), rel=1e-10)
    for dq, dr in ((1.02, 1.0), (1 / 1.02, 1.0), (1.0, 1.02), (1.0, 1 / 1.02)):
        assert loglik(tuned.qc * dq, tuned.r_scale * dr) <= tuned.log_likelihood + 1e-9


@pytest.mark.parametrize("factory", [constant_velocity_model, constant_acceleration_model])
def test_kinematic_models_track_a_ramp_and_parabola(rng, factory):
    t = DT * np.arange(800)
    truth = 10.0 + 20.0 * t + 3.0 * t**2
    z = truth + rng.normal(0, 3.0, t.size)
    result = run_filter(factory(50.0, DT), z, 9.0)
    assert rmse(result.position[100:], truth[100:]) < 0.4 * rmse(z, truth)


def test_dominant_frequency(rng):
    t = 0.01 * np.arange(1500)
    z = 30 * np.sin(2 * np.pi * 0.8 * t) + rng.normal(0, 5, t.size) + 70
    assert dominant_frequency(t, z) == pytest.approx(0.8, rel=0.01)


def test_input_validation():
    with pytest.raises(ModelError):
        run_filter(constant_velocity_model(1.0, DT), [], 1.0)
    with pytest.raises(ModelError):
        run_filter(constant_velocity_model(1.0, DT), [1.0, 2.0], -1.0)


def test_tuned_measurement_variance_helper(rng):
    truth = sinusoidal_model(OMEGA, 100.0, DT, offset=OFFSET)
    _, z = simulate(truth, 600, 4.0, rng, [OFFSET, 0.0])
    tuned = tune_noise(truth, z, lambda p: 1.0 + 0.0 * p)
    assert tuned.measurement_variance(2.0) == pytest.approx(2.0 * tuned.r_scale)
    assert tuned.measurement_variance(lambda p: 2.0 * np.ones_like(p))(np.zeros(1))[0] == (
        pytest.approx(2.0 * tuned.r_scale)
    )
    assert tuned.r_scale == pytest.approx(4.0, rel=0.25)
