import numpy as np
import pytest

from cosim import LinkSettings, Master, check_component
from cosim.adapters.cpg import CpgModule, distributed_cpg
from oscillators import CpgNetwork, chain, ring
from oscillators.analysis import cycles_to_converge, phases_from_states, wrap

TWO_PI = 2 * np.pi


def run_distributed(net, p, x0, link=None, tick="10ms", duration="10s", seed=0):
    d = distributed_cpg(net, p, x0, link=link)
    m = Master(tick=tick, seed=seed)
    d.add_to(m)
    m.record(*[f"{n}.pr" for n in d.names], *[f"{n}.theta" for n in d.names])
    res = m.run(duration)
    phi = np.column_stack([res[f"{n}.pr"][1][:, 0] for n in d.names])
    theta = np.column_stack([res[f"{n}.theta"][1][:, 0] for n in d.names])
    return res[f"{d.names[0]}.pr"][0], phi, theta, res


@pytest.mark.parametrize("tick", ["10ms", "1ms"])
@pytest.mark.parametrize("graph", [chain(5, 5.0, TWO_PI / 5), ring(4, 3.0)])
def test_zero_delay_reproduces_monolithic(graph, tick):
    net = CpgNetwork(graph)
    p = net.parameters(omega=np.pi / 2, amplitude=[0.3, 0.5, 0.4, 0.6, 0.2][: net.n])
    x0 = net.random_state(np.random.default_rng(3))
    mono = net.simulator(dt=0.01).run(x0, p, 1000, states=True).y
    t, phi, theta, _ = run_distributed(net, p, x0, tick=tick)
    np.testing.assert_allclose(t, np.arange(1001) * 0.01, atol=1e-12)
    np.testing.assert_allclose(phi, mono[:, 0::5], atol=1e-12, rtol=0)
    theta_mono = mono[:, 3::5] + mono[:, 1::5] * np.cos(mono[:, 0::5])
    np.testing.assert_allclose(theta[1:], theta_mono[1:], atol=1e-12)


def test_comm_period_of_one_step_is_monolithic_for_every_policy():
    net = CpgNetwork(chain(5, 5.0, TWO_PI / 5))
    p = net.parameters()
    x0 = net.random_state(np.random.default_rng(0))
    mono = net.simulator(dt=0.01).run(x0, p, 500, states=True).y
    for policy in ("zero", "hold", "extrapolate"):
        _, phi, _, _ = run_distributed(
            net, p, x0, LinkSettings(period="10ms", policy=policy), duration="5s"
        )
        np.testing.assert_allclose(phi, mono[:, 0::5], atol=1e-12, err_msg=policy)


def convergence_cycles(policy, period, seed=1):
    net = CpgNetwork(chain(5, 5.0, TWO_PI / 5))
    p = net.parameters(amplitude=0.5)
    rng = np.random.default_rng(seed)
    x0 = net.initial_state(phi=rng.uniform(0, TWO_PI, 5), r=0.5)
    t, phi, _, _ = run_distributed(
        net, p, x0, LinkSettings(period=period, policy=policy), duration="60s"
    )
    pairs = [(k, k + 1) for k in range(4)]
    # locked: phi_{k+1} - phi_k = varphi_{k,k+1}
    return cycles_to_converge(phases_from_states(t, phi), pairs, [TWO_PI / 5] * 4, 0.25).cycles


def test_sparser_communication_converges_slower_and_zero_slower_than_hold():
    hold_1 = convergence_cycles("hold", "10ms")
    hold_10 = convergence_cycles("hold", "100ms")
    zero_10 = convergence_cycles("zero", "100ms")
    assert np.isfinite(zero_10) and np.isfinite(hold_10)
    # zero policy couples once every 10 steps: about 10x slower than every step
    assert zero_10 > 4 * hold_1
    assert zero_10 > hold_10


def test_delay_error_and_extrapolation_compensates():
    net = CpgNetwork(chain(5, 5.0, TWO_PI / 5))
    p = net.parameters(amplitude=0.5)
    x0 = net.initial_state(phi=np.zeros(5), r=0.5)
    errs = {}
    for policy in ("hold", "extrapolate"):
        link = LinkSettings(period="50ms", delay="100ms", policy=policy)
        t, phi, _, _ = run_distributed(net, p, x0, link, duration="50s")
        lag = wrap(np.diff(phi[-1]) - TWO_PI / 5)
        errs[policy] = np.abs(lag).max()
    # a 100 ms delay of a pi/2 rad/s oscillator shifts the perceived phase by 0.16 rad;
    # holding leaves a lag error (measured 0.078 rad max), while linear extrapolation of a
    # locked (linearly growing) phase compensates the delay exactly
    assert errs["hold"] > 0.05
    assert errs["extrapolate"] < 1e-9


def test_module_contract_and_state_roundtrip():
    m = CpgModule("m", [("a", 5.0, 0.3), ("b", 5.0, -0.3)], x0=(0.1, 0.2, 0, 0, 0))
    check_component(m, n_steps=5)


def test_parameter_change_keeps_theta_continuous():
    m = CpgModule("m", [], amplitude=0.3, x0=(0, 0.3, 0, 0, 0))
    m.reset()
    th = []
    for k in range(300):
        if k == 150:
            m.set_parameters(amplitude=0.6, offset=0.2)
        m.do_step(k * 0.01, 0.01)
        th.append(m.y["theta"][0])
    jumps = np.abs(np.diff(th))
    assert jumps.max() < 0.03  # omega R dt = 0.0094 rad before; critically damped after


def test_per_edge_settings_override_the_global_link():
    net = CpgNetwork(chain(3, 5.0, TWO_PI / 3))
    p = net.parameters()
    x0 = net.random_state(np.random.default_rng(0))
    names = net.graph.nodes
    slow = LinkSettings(period="50ms", delay="100ms", policy="zero")
    d = distributed_cpg(
        net, p, x0, link=LinkSettings(period="10ms"), per_edge={(names[1], names[0]): slow}
    )
    m = Master(tick="10ms")
    d.add_to(m)
    links = m.run("2s").links
    special = f"{names[0]}.pr->{names[1]}.from_{names[0]}"
    assert links[special]["sent"] == 40 and links[special]["mean_latency_s"] == pytest.approx(0.1)
    others = [v for k, v in links.items() if k != special]
    assert len(others) == 3
    assert all(v["sent"] == 200 and v["mean_latency_s"] == 0.0 for v in others)
