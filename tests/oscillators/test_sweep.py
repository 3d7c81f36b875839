"""CpgNetwork.sweep: the population kernel against the scalar compiled path + analysis."""

import numpy as np
import pytest

from oscillators import CpgNetwork, ParameterError, chain, star
from oscillators.analysis import cycles_to_converge, phase_differences, phases_from_states
from oscillators.population import PopulationOptions
from oscillators.sweep import numpy_sweep

LIBM = PopulationOptions(math="libm")


@pytest.fixture(scope="module")
def chain5():
    return CpgNetwork(chain(5, 5.0, 2 * np.pi / 5))


def _sets(net, m, seed=0):
    rng = np.random.default_rng(seed)
    return net.parameter_sets(
        weight=rng.uniform(0.2, 8.0, m),
        biases=rng.uniform(-np.pi, np.pi, (m, len(net.graph.couplings))),
        omega=rng.uniform(1.2, 2.0, (m, net.n)),
        amplitude=rng.uniform(0.2, 1.0, m),
    )


def _scalar(net, x0, p, n_steps, method="euler"):
    return net.simulator(dt=0.01, method=method).run(x0, p, n_steps, states=True)


def _analysis(net, tr, p, tol=0.1):
    phases = phases_from_states(tr.t, net.split_state(tr.y)["phi"])
    pairs = [(net.graph.index(c.i), net.graph.index(c.j)) for c in net.graph.couplings]
    des = net.desired_phase_differences(p)
    return cycles_to_converge(phases, pairs, des, 1.0, tol), phase_differences(phases, pairs, des)


@pytest.mark.parametrize("graph", [chain(5, 5.0, 1.0), star(3, 4.0, 0.5)], ids=["chain", "star"])
def test_sweep_equals_scalar_path_and_analysis(graph):
    net = CpgNetwork(graph)
    ps = _sets(net, 45, seed=1)
    x0 = net.random_state(np.random.default_rng(2))
    res = net.sweep(ps, x0, duration=8.0, options=LIBM)
    assert res.settings["shared_sines"]  # one sine per coupling, still bit for bit
    assert 0 < res.converged.sum() < len(ps)  # both outcomes are exercised
    for k in range(0, 45, 4):
        tr = _scalar(net, x0, ps[k], 800)
        np.testing.assert_array_equal(res.x_end[k], tr.x_end)
        conv, lock = _analysis(net, tr, ps[k])
        assert res.converged[k] == conv.converged
        assert res.convergence_time[k] == conv.time
        np.testing.assert_allclose(res.lags[k], lock.mean, atol=1e-12)
        np.testing.assert_allclose(res.lag_sd[k], lock.circular_sd, atol=1e-6)
        np.testing.assert_allclose(res.lag_error[k], lock.error, atol=1e-12)


@pytest.mark.parametrize("method", ["euler", "rk4"])
def test_generic_path_equals_scalar_path(chain5, method):
    ps = _sets(chain5, 9, seed=3)
    if method == "euler":  # a reverse bias that is not exactly minus the forward one
        ps[:, 3 * 5 + 2 + chain5.layout.n_edges + 1] += 1e-3
    x0 = chain5.random_state(np.random.default_rng(4))
    res = chain5.sweep(ps, x0, duration=3.0, method=method, options=LIBM)
    assert not res.settings["shared_sines"]
    for k in range(9):
        np.testing.assert_array_equal(res.x_end[k], _scalar(chain5, x0, ps[k], 300, method).x_end)


def test_default_simd_sweep_matches_numpy_reference(chain5):
    ps = _sets(chain5, 200, seed=5)
    x0 = chain5.random_state(np.random.default_rng(6))
    res = chain5.sweep(ps, x0, duration=10.0)
    ref = numpy_sweep(chain5, ps, x0, duration=10.0)
    assert res.settings["math"] == "simd"
    np.testing.assert_array_equal(res.converged, ref.converged)
    np.testing.assert_array_equal(res.phase_locked, ref.phase_locked)
    np.testing.assert_array_equal(res.convergence_time, ref.convergence_time)
    np.testing.assert_allclose(res.lags, ref.lags, atol=1e-9)
    np.testing.assert_allclose(res.x_end, ref.x_end, atol=1e-9)


def test_thread_split_of_the_sweep_is_identical(chain5):
    ps = _sets(chain5, 130, seed=7)
    x0 = chain5.random_state(np.random.default_rng(8))
    one = chain5.sweep(ps, x0, duration=2.0, options=PopulationOptions(threads=1))
    two = chain5.sweep(ps, x0, duration=2.0, options=PopulationOptions(threads=2))
    np.testing.assert_array_equal(one.x_end, two.x_end)
    np.testing.assert_array_equal(one.lags, two.lags)


def test_locked_chain_reaches_its_biases(chain5):
    # equal frequencies: every consistent bias pattern of an open chain is reached
    ps = chain5.parameter_sets(weight=[2.0, 5.0, 10.0], biases=[0.3, -1.0, 2.5])
    res = chain5.sweep(ps, chain5.random_state(np.random.default_rng(9)), duration=20.0)
    assert res.locked.all()
    want = [[0.3] * 4, [-1.0] * 4, [2.5] * 4]
    np.testing.assert_allclose(res.desired, want)
    # slowest phase mode decays at w R lambda_1 = w 0.5 (2 - 2 cos(pi/5)) 1/s: 0.38/s at w = 2
    np.testing.assert_allclose(res.final_lags, want, atol=2e-3)
    np.testing.assert_allclose(res.lags, want, atol=1e-2)
    # stronger coupling converges faster
    assert res.convergence_time[0] > res.convergence_time[1] > res.convergence_time[2]


def test_parameter_sets_broadcast(chain5):
    ps = chain5.parameter_sets(weight=[1.0, 2.0], omega=[1.0, 2.0, 3.0, 4.0, 5.0])
    assert ps.shape == (2, chain5.n_params)
    np.testing.assert_array_equal(ps[:, :5], [[1.0, 2.0, 3.0, 4.0, 5.0]] * 2)
    e0 = 3 * 5 + 2
    np.testing.assert_array_equal(ps[1, e0 : e0 + 8], 2.0)
    b = chain5.parameter_sets(count=3, biases=np.arange(4.0))
    bias = b[:, e0 + 8 :]
    np.testing.assert_array_equal(bias[:, 0::2], [np.arange(4.0)] * 3)
    np.testing.assert_array_equal(bias[:, 1::2], [-np.arange(4.0)] * 3)
    np.testing.assert_array_equal(b[0], chain5.parameters(biases=np.arange(4.0)))


def test_bad_sweep_input_is_named(chain5):
    ps = chain5.parameter_sets(count=2)
    with pytest.raises(ParameterError, match="parameter set 1"):
        bad = ps.copy()
        bad[1, 3 * 5 + 2] = -1.0
        chain5.sweep(bad, duration=1.0)
    with pytest.raises(ParameterError, match="multiple of dt"):
        chain5.sweep(ps, duration=1.005)
    with pytest.raises(ParameterError, match="tol"):
        chain5.sweep(ps, duration=1.0, tol=4.0)
    with pytest.raises(ParameterError, match="window"):
        chain5.sweep(ps, duration=1.0, window=1.0)
    with pytest.raises(ParameterError, match=r"shape \(M, 33\)"):
        chain5.sweep(ps[:, :5], duration=1.0)
    with pytest.raises(ParameterError, match="initial states"):
        chain5.sweep(ps, np.zeros((3, 25)), duration=1.0)
    with pytest.raises(ParameterError, match="weight must be"):
        chain5.parameter_sets(weight=np.ones((2, 3)))
