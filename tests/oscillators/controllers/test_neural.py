import numpy as np

from oscillators.controllers import NeuralOscillatorController, ServoLag, ServoLimits


def _run(c, p, n=1000, tau=0.05):
    return c.simulate(p, n, plant=ServoLag(tau)).setpoints[0]


def test_sustained_oscillation_on_servo_lag():
    c = NeuralOscillatorController(2)
    p = c.parameters(w_in=2.0, b_h=0.1, w_out=-3.0, b_o=0.0, w_th=0.5)
    u = _run(c, p, 2000)[:, 0]
    changes = np.flatnonzero(np.diff(u) != 0)
    late = changes[changes > 1000]
    # keeps switching over the second half: a sustained oscillation
    assert late.size >= 10
    # between two changes the set-point is constant: two set-points per cycle
    half = u[1000:]
    vals = np.unique(np.round(half, 6))
    assert vals.size <= 4
    assert half.max() - half.min() > 2.5  # swings over most of the +-pi/2 range
    period = 2 * np.median(np.diff(late)) * 0.01
    assert 0.1 < period < 2.0


def test_silent_when_threshold_never_met():
    c = NeuralOscillatorController(3)
    p = c.parameters(w_th=0.0)
    u = _run(c, p, 500)
    np.testing.assert_array_equal(u, 0.0)


def test_trigger_only_when_actuator_slow():
    c = NeuralOscillatorController(1)
    p = c.parameters(w_in=2.0, b_h=0.1, w_out=-3.0, b_o=0.0, w_th=0.5)
    res = c.simulate(p, 500, plant=ServoLag(0.05))
    u, y = res.setpoints[0, :, 0], res.measured[0, :, 0]
    y_prev = np.concatenate([[0.0], y[:-1]])
    k = np.flatnonzero(np.diff(u) != 0) + 1
    assert np.all(np.abs(y[k] - y_prev[k]) < 0.5 * 0.01)
    np.testing.assert_allclose(u[k], c.ann(y[k], p, -np.pi / 2, np.pi / 2), atol=1e-12)


def test_homogeneous_uncoupled_modules_identical_without_body():
    c = NeuralOscillatorController(4)
    u = _run(c, c.layout.defaults(), 300)
    np.testing.assert_array_equal(u[:, 0], u[:, 3])


def test_output_scaled_to_servo_range():
    c = NeuralOscillatorController(1)
    res = c.simulate(c.layout.defaults(), 500, limits=ServoLimits(0.0, 1.0), plant=ServoLag(0.05))
    u = res.setpoints[0, :, 0]
    assert u.min() >= 0.0 and u.max() <= 1.0 and u.max() - u.min() > 0.5


def test_exp_form_of_tanh_is_tanh():
    import casadi as ca

    from oscillators.controllers.neural import _tanh

    x = ca.SX.sym("x")
    f = ca.Function("t", [x], [_tanh(x)])
    xs = np.concatenate([np.linspace(-30, 30, 20001), [-800.0, 800.0, -np.inf, np.inf, 0.0]])
    got = np.asarray(f.map(xs.size)(xs[None, :])).ravel()
    np.testing.assert_allclose(got, np.tanh(xs), atol=1e-15, rtol=0)
