import control
import numpy as np
import pytest

from identification import ModelError
from identification.servo import ServoModel, ServoResponse, fit_servo_model

T = np.arange(0.0, 1.5, 0.005)


def responses(model, rng, noise=0.3):
    step = np.where(T > 0.1, 60.0, 0.0)
    sine = 30.0 * np.sin(2 * np.pi * 1.5 * T)
    return [
        ServoResponse(T, u, model.simulate(T, u) + rng.normal(0, noise, T.size))
        for u in (step, sine)
    ]


def test_fit_recovers_rate_limited_second_order(rng):
    truth = ServoModel(wn=30.0, zeta=0.7, rate_limit=200.0)
    fit = fit_servo_model(responses(truth, rng), ServoModel(15.0, 1.2, 500.0))
    assert fit.success
    assert fit.model.wn == pytest.approx(30.0, rel=0.03)
    assert fit.model.zeta == pytest.approx(0.7, rel=0.05)
    assert fit.model.rate_limit == pytest.approx(200.0, rel=0.03)
    assert fit.rmse_deg == pytest.approx(0.3, rel=0.1)


def test_rate_limit_shows_in_the_step():
    slow = ServoModel(40.0, 0.9, 100.0).simulate(T, np.where(T > 0.0, 60.0, 0.0))
    assert np.max(np.diff(slow) / 0.005) <= 100.0 + 1e-9


def test_linear_part_matches_python_control():
    model = ServoModel(wn=20.0, zeta=0.5, rate_limit=1e9)
    t = np.arange(0.0, 1.0, 0.001)
    u = np.where(t > 0.0, 1.0, 0.0)
    ours = model.simulate(t, u, substeps=20)
    ref = control.forced_response(model.to_control(), T=t, U=np.ones_like(t)).outputs
    # zero-order hold of our simulation delays the input by at most one sample
    np.testing.assert_allclose(ours[1:], ref[:-1], atol=5e-3)


def test_validation():
    with pytest.raises(ModelError):
        ServoModel(wn=-1.0)
    with pytest.raises(ModelError):
        ServoModel().simulate([0.0], [1.0])


def test_advance_in_pieces_equals_simulate():
    model = ServoModel(30.0, 0.7, 200.0)
    u = np.where(T > 0.1, 60.0, 0.0)
    theta, omega, out = 0.0, 0.0, [0.0]
    n = model.default_substeps(0.005)
    for k in range(1, T.size):
        theta, omega = model.advance(theta, omega, float(u[k - 1]), 0.005, n)
        out.append(theta)
    np.testing.assert_array_equal(out, model.simulate(T, u))
    # from rest at the target nothing moves; a long hold settles on the target
    assert model.advance(10.0, 0.0, 10.0, 0.3) == (10.0, 0.0)
    assert model.advance(0.0, 0.0, 45.0, 2.0)[0] == pytest.approx(45.0, abs=1e-6)
    with pytest.raises(ModelError):
        model.advance(0.0, 0.0, 1.0, -0.1)
