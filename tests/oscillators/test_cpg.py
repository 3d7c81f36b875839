import numpy as np
import pytest

from oscillators import (
    CpgNetwork,
    NetworkError,
    ParameterError,
    chain,
    reference_solution,
    ring,
    star,
)

OMEGA = np.pi / 2


def _locked_run(graph, amp, off, seconds=20.0, method="euler"):
    net = CpgNetwork(graph)
    p = net.parameters(omega=OMEGA, amplitude=amp, offset=off)
    sim = net.simulator(method=method)
    x0 = net.random_state(np.random.default_rng(42))
    n = int(round(seconds / 0.01))
    tr = sim.run(x0, p, n, states=True)
    return net, p, tr


def test_closed_form_limit_cycle_chain():
    g = chain(5, 5.0, 2 * np.pi / 5)
    amp = np.array([0.2, 0.3, 0.4, 0.5, 0.6])
    off = np.array([0.0, 0.1, -0.1, 0.2, -0.2])
    net, p, tr = _locked_run(g, amp, off, seconds=40.0)
    s = net.split_state(tr.y)
    # amplitudes -> R_i, offsets -> X_i
    np.testing.assert_allclose(s["r"][-1], amp, atol=1e-9)
    np.testing.assert_allclose(s["x"][-1], off, atol=1e-9)
    # phases locked to the biases: phi_{k+1} - phi_k = varphi
    dphi = np.angle(np.exp(1j * np.diff(s["phi"][-1])))
    np.testing.assert_allclose(dphi, 2 * np.pi / 5, atol=1e-6)
    # theta -> X + R cos(omega t + phase_i + phi0), eqs. 5-6 (Euler: frequency exact)
    last = slice(-400, None)
    t = tr.t[last]
    phase_i = np.arange(5) * 2 * np.pi / 5
    phi0 = s["phi"][-1, 0] - OMEGA * tr.t[-1]
    theta_cf = off + amp * np.cos(OMEGA * t[:, None] + phase_i + phi0)
    theta = s["x"][last] + s["r"][last] * np.cos(s["phi"][last])
    np.testing.assert_allclose(theta, theta_cf, atol=1e-6)


def test_star_locks_to_its_biases_with_rk4():
    g = star(3, 2.0, [0.5, -1.0, 2.0])
    net, p, tr = _locked_run(g, 0.4, 0.0, seconds=30.0, method="rk4")
    phi = net.split_state(tr.y)["phi"][-1]
    np.testing.assert_allclose(
        np.angle(np.exp(1j * (phi[1:] - phi[0]))), [0.5, -1.0, 2.0], atol=1e-6
    )


@pytest.mark.parametrize(("method", "order"), [("euler", 1.0), ("rk4", 4.0)])
def test_convergence_order_against_cvodes(method, order):
    net = CpgNetwork(chain(5, 5.0, 0.8))
    p = net.parameters(amplitude=0.5, offset=0.1)
    x0 = net.random_state(np.random.default_rng(7))
    ref = reference_solution(net.ode, x0, p, [0.0, 2.0], rtol=1e-13, atol=1e-15)[-1]
    errs = []
    dts = [0.02, 0.01, 0.005] if method == "euler" else [0.01, 0.005, 0.0025]
    for dt in dts:
        sim = net.simulator(dt=dt, method=method, chunk=10)
        errs.append(np.abs(sim.run(x0, p, int(round(2.0 / dt))).x_end - ref).max())
    slopes = np.diff(np.log(errs)) / np.diff(np.log(dts))
    np.testing.assert_allclose(slopes, order, atol=0.25)


def test_abrupt_parameter_changes_keep_theta_smooth():
    g = chain(5, 5.0, 2 * np.pi / 5)
    net = CpgNetwork(g)
    p1 = net.parameters(amplitude=0.3)
    p2 = net.parameters(amplitude=0.8, offset=0.4, biases=[-2 * np.pi / 5] * 4)
    sim = net.simulator()
    x0 = net.random_state(np.random.default_rng(0))
    tr = sim.run(x0, p1, 2000, schedule=[(1000, p2)])
    jumps = np.abs(np.diff(tr.y, axis=0))
    # max |theta step| stays within what smooth motion at these rates allows
    bound = 0.01 * (OMEGA + 5 * 2 * 0.8) * 0.8 + 0.01
    assert jumps.max() < bound
    # no spike at the change: the step across it is like its neighbours
    around = max(jumps[995:1000].max(), jumps[1001:1006].max())
    assert jumps[1000].max() <= 1.5 * around


def test_batch_equals_single_runs():
    net = CpgNetwork(ring(4))
    sim = net.simulator()
    rng = np.random.default_rng(5)
    ps = np.array([net.parameters(amplitude=a, offset=o) for a, o in rng.uniform(0, 0.5, (6, 2))])
    x0s = np.array([net.random_state(rng) for _ in range(6)])
    out = sim.run_batch(x0s, ps, 300)
    for k in range(6):
        np.testing.assert_allclose(out[k], sim.run(x0s[k], ps[k], 300).y, atol=1e-14)


def test_parameters_by_node_name_and_errors():
    net = CpgNetwork(chain(3, names=["head", "mid", "tail"]))
    p = net.parameters(amplitude={"head": 0.1, "mid": 0.2, "tail": 0.3})
    np.testing.assert_allclose(p[3:6], [0.1, 0.2, 0.3])
    with pytest.raises(NetworkError, match="unknown node 'neck'"):
        net.parameters(amplitude={"head": 0.1, "neck": 0.2, "tail": 0.3})
    with pytest.raises(ParameterError, match="no value for node"):
        net.parameters(offset={"head": 0.1})
    with pytest.raises(ParameterError, match="amplitude R_i must be >= 0"):
        net.parameters(amplitude=-0.1)
    with pytest.raises(ParameterError, match="a_r"):
        net.parameters(a_r=-20)
    with pytest.raises(ParameterError, match=r"shape \(3,\)"):
        net.parameters(omega=[1.0, 2.0])
    with pytest.raises(ParameterError, match="finite"):
        net.parameters(omega=float("nan"))
    with pytest.raises(ParameterError, match="weight"):
        net.parameters(weight=-1)
    with pytest.raises(ParameterError, match="one value per coupling"):
        net.parameters(biases=[0.1])
    sim = net.simulator()
    with pytest.raises(ParameterError, match="x0"):
        sim.run(np.zeros(4), p, 10)
    with pytest.raises(ParameterError, match="non-finite"):
        sim.run(np.full(15, np.nan), p, 10)
    with pytest.raises(ParameterError, match="dt"):
        net.simulator(dt=0.0)
    with pytest.raises(ParameterError, match="method"):
        net.simulator(method="rk45")
    with pytest.raises(ParameterError, match="gains"):
        bad = p.copy()
        bad[9] = -1
        net.check_parameters(bad)
