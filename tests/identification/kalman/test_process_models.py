import numpy as np
import pytest
from filterpy.common import Q_continuous_white_noise, van_loan_discretization
from scipy.integrate import solve_ivp

from identification import ModelError
from identification.kalman import (
    constant_acceleration_model,
    constant_velocity_model,
    sinusoidal_model,
    sinusoidal_offset_model,
    van_loan,
)


def integrate_reference(a, g, qc, dt):
    """Phi' = A Phi and P' = A P + P A' + G Qc G' from 0 to dt with a tight ODE solver."""
    n = a.shape[0]
    gqg = g @ np.atleast_2d(qc) @ g.T

    def rhs(_, y):
        phi = y[: n * n].reshape(n, n)
        p = y[n * n :].reshape(n, n)
        return np.concatenate([(a @ phi).ravel(), (a @ p + p @ a.T + gqg).ravel()])

    y0 = np.concatenate([np.eye(n).ravel(), np.zeros(n * n)])
    sol = solve_ivp(rhs, (0.0, dt), y0, method="DOP853", rtol=1e-12, atol=1e-14, max_step=dt / 200)
    y = sol.y[:, -1]
    return y[: n * n].reshape(n, n), y[n * n :].reshape(n, n)


@pytest.mark.parametrize(
    "model",
    [
        sinusoidal_model(2 * np.pi * 0.7, 3.0, 0.05, offset=20.0),
        sinusoidal_model(np.pi, 10.0, 0.5),
        constant_velocity_model(2.0, 0.1),
        constant_acceleration_model(0.5, 0.2),
        sinusoidal_offset_model(3.0, 2.0, 0.05, qc_offset=0.5),
    ],
    ids=["sin-fast", "sin-long-step", "cv", "ca", "sin-offset"],
)
def test_exact_discretisation_matches_tiny_step_integration(model):
    phi, q = integrate_reference(model.A, model.G, model.qc_matrix, model.dt)
    np.testing.assert_allclose(model.F, phi, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(model.Q, q, rtol=1e-8, atol=1e-13)


def test_sinusoidal_closed_form():
    w, qc, dt = 2.5, 4.0, 0.08
    m = sinusoidal_model(w, qc, dt)
    c, s = np.cos(w * dt), np.sin(w * dt)
    np.testing.assert_allclose(m.F, [[c, s / w], [-w * s, c]], atol=1e-14)
    q11 = qc / w**2 * (dt / 2 - np.sin(2 * w * dt) / (4 * w))
    q12 = qc * s**2 / (2 * w**2)
    q22 = qc * (dt / 2 + np.sin(2 * w * dt) / (4 * w))
    np.testing.assert_allclose(m.Q, [[q11, q12], [q12, q22]], rtol=1e-10)
    np.testing.assert_allclose(m.H, [[1.0, 0.0]])
    np.testing.assert_allclose(m.equilibrium, [0.0, 0.0])


def test_matches_filterpy_closed_forms():
    for dt, qc in ((0.01, 1.0), (0.3, 7.0)):
        np.testing.assert_allclose(
            constant_velocity_model(qc, dt).Q, Q_continuous_white_noise(2, dt, qc), rtol=1e-12
        )
        np.testing.assert_allclose(
            constant_acceleration_model(qc, dt).Q, Q_continuous_white_noise(3, dt, qc), rtol=1e-10
        )
    a = np.array([[0.0, 1.0], [-4.0, 0.0]])
    g = np.array([[0.0], [1.5]])
    f_ref, q_ref = van_loan_discretization(a, g, 0.2)
    f, q = van_loan(a, g, [[1.0]], 0.2)
    np.testing.assert_allclose(f, f_ref, rtol=1e-12)
    np.testing.assert_allclose(q, q_ref, rtol=1e-12)


def test_brown_published_example():
    # Brown & Hwang, Random Signals and Applied Kalman Filtering, 4th ed., p. 126-7
    f, q = van_loan([[0, 1], [-1, 0]], [[0.0], [2.0]], [[1.0]], 0.1)
    np.testing.assert_allclose(f, [[0.99500417, 0.09983342], [-0.09983342, 0.99500417]], atol=1e-8)
    np.testing.assert_allclose(q, [[0.00133067, 0.01993342], [0.01993342, 0.39866933]], atol=1e-8)


def test_with_noise_and_validation():
    m = sinusoidal_model(3.0, 1.0, 0.02, offset=5.0)
    m2 = m.with_noise(4.0)
    np.testing.assert_allclose(m2.Q, 4.0 * m.Q, rtol=1e-12)
    np.testing.assert_array_equal(m2.F, m.F)
    assert m2.equilibrium[0] == 5.0
    with pytest.raises(ModelError):
        sinusoidal_model(0.0, 1.0, 0.02)
    with pytest.raises(ModelError):
        constant_velocity_model(-1.0, 0.02)
    with pytest.raises(ModelError):
        van_loan(np.eye(2), np.ones((2, 1)), [[1.0]], 0.0)


def test_offset_model_reduces_to_sinusoidal_without_offset_noise():
    w, qc, dt = 2.0, 3.0, 0.04
    three = sinusoidal_offset_model(w, qc, dt, qc_offset=0.0)
    two = sinusoidal_model(w, qc, dt)
    np.testing.assert_allclose(three.F[:2, :2], two.F, atol=1e-14)
    np.testing.assert_allclose(three.Q[:2, :2], two.Q, rtol=1e-10)
    # a constant offset b: p - b oscillates, so F maps [b, 0, b] to itself
    np.testing.assert_allclose(three.F @ [5.0, 0.0, 5.0], [5.0, 0.0, 5.0], atol=1e-12)
    assert three.with_noise(7.0).qc_offset == 0.0
