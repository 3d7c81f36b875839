import numpy as np
import pytest

from oscillators.controllers import (
    Features,
    FitError,
    canonical_form,
    estimate_period,
    feature_layout,
    feature_map,
    feature_waveform,
    fit_waveform,
)

T = np.arange(0, 3.6, 0.01)


def _target(features, values, noise, seed=0):
    lay = feature_layout(features)
    m, c = feature_map(features)
    truth = lay.to_vector(values)
    rng = np.random.default_rng(seed)
    clean = feature_waveform(T, m @ truth + c)
    return truth, clean, clean + rng.normal(0, noise, T.size)


TRUTH = {"A_up": 0.5, "A_down": 0.3, "E_up": 0.4, "E_down": -0.2, "alpha_up": 0.8,
         "alpha_down": 0.6, "q_up": 0.7, "q_down": 0.9, "B": 0.1, "C": 0.13, "D": 1.2}  # fmt: skip


def test_recovers_known_parameters_from_noisy_data():
    f = Features(skew=False)
    truth, clean, y = _target(f, TRUTH, 0.01)
    r = fit_waveform(T, y, f)  # period estimated, then refined
    assert r.success
    assert r.rms == pytest.approx(0.01, rel=0.1)  # down to the noise
    np.testing.assert_allclose(r.vector, truth, atol=0.02)
    assert np.sqrt(np.mean((r.evaluate(T) - clean) ** 2)) < 0.005


def test_recovers_with_skew_when_phase_is_known():
    f = Features()
    values = {**TRUTH, "gamma_up": 0.3, "gamma_down": 0.7}
    truth, clean, y = _target(f, values, 0.005, seed=1)
    r = fit_waveform(T, y, f, period=1.2, fixed={"C": 0.13})
    np.testing.assert_allclose(r.vector, truth, atol=0.03)
    assert np.sqrt(np.mean((r.evaluate(T) - clean) ** 2)) < 0.003


def test_simple_triangle_recovered_exactly():
    f = Features.none()
    truth, clean, _ = _target(f, {"A_up": 0.7, "B": -0.2, "C": 0.4, "D": 0.9}, 0.0)
    r = fit_waveform(T, clean, f, period=0.9)
    assert r.rms < 1e-8
    np.testing.assert_allclose(r.vector, truth, atol=1e-6)


def test_canonical_form_is_the_same_waveform():
    f = Features()
    lay = feature_layout(f)
    m, c = feature_map(f)
    p = lay.to_vector({**TRUTH, "A_up": -0.4, "A_down": 0.1})
    q = canonical_form(p, f)
    assert q[lay.index("A_up")] + q[lay.index("A_down")] >= 0
    np.testing.assert_allclose(
        feature_waveform(T, m @ q + c), feature_waveform(T, m @ p + c), atol=1e-12
    )


def test_estimate_period():
    _, clean, _ = _target(Features(skew=False), TRUTH, 0.0)
    assert estimate_period(T, clean) == pytest.approx(1.2, rel=0.01)


def test_bad_targets():
    with pytest.raises(FitError, match="at least 20"):
        fit_waveform(T[:5], T[:5])
    y = np.sin(T)
    y[3] = np.nan
    with pytest.raises(FitError, match="finite"):
        fit_waveform(T, y, period=1.0)
    with pytest.raises(FitError, match="same length"):
        fit_waveform(T, T[:-1])
