import numpy as np
import pytest

from oscillators import CpgNetwork, chain, ring, star
from oscillators.analysis import (
    compare_closed_form,
    desired_phases,
    periodic_orbit,
    perturbation_response,
)
from oscillators.errors import AnalysisError


def test_single_oscillator_floquet_multipliers():
    net = CpgNetwork(chain(1))
    a_r, a_x = 1.0, 1.5
    p = net.parameters(omega=np.pi / 2, amplitude=0.5, offset=0.1, a_r=a_r, a_x=a_x)
    orb = periodic_orbit(net, p)
    assert orb.period == pytest.approx(4.0, abs=1e-9)
    assert orb.trivial_error < 1e-8
    others = np.sort(np.delete(orb.multipliers, orb.trivial_index).real)
    expected = np.sort([np.exp(-a_r * 2)] * 2 + [np.exp(-a_x * 2)] * 2)  # exp(-a T / 2), double
    np.testing.assert_allclose(others, expected, rtol=1e-5)
    assert orb.stable
    assert orb.plot() is not None


def test_chain_multipliers_follow_the_laplacian():
    w, amp = 5.0, 0.3
    net = CpgNetwork(chain(4, w, 0.8))
    p = net.parameters(amplitude=amp, a_r=2.0, a_x=2.0)
    orb = periodic_orbit(net, p)
    lam = 2 - 2 * np.cos(np.arange(1, 4) * np.pi / 4)  # path-graph Laplacian, non-zero modes
    phase_mu = np.exp(-w * amp * lam * orb.period)
    mu = np.abs(orb.multipliers)
    for m in phase_mu:
        assert np.min(np.abs(mu - m) / m) < (1e-5 if m > 1e-6 else 1e-3)
    assert orb.trivial_error < 1e-8


def test_closed_form_comparison_on_a_ring_and_star():
    for g in (ring(5, 3.0), star(3, 4.0, [0.3, -0.6, 1.2])):
        net = CpgNetwork(g)
        p = net.parameters(amplitude=0.4, offset=0.05)
        tr = net.simulator(method="rk4").run(
            net.random_state(np.random.default_rng(0)), p, 3000, states=True
        )
        cmp_ = compare_closed_form(net, p, tr.t, tr.y)
        assert cmp_.max_error < 1e-6
        np.testing.assert_allclose(cmp_.phase_error, 0, atol=1e-6)
    psi = desired_phases(
        CpgNetwork(chain(3, 5.0, 0.5)), CpgNetwork(chain(3, 5.0, 0.5)).parameters()
    )
    np.testing.assert_allclose(psi, [0, 0.5, 1.0])


def test_perturbation_decays_at_the_slowest_floquet_rate():
    w, amp = 5.0, 0.5
    net = CpgNetwork(chain(5, w, 0.8))
    p = net.parameters(amplitude=amp)
    orb = periodic_orbit(net, p)
    delta = np.random.default_rng(3).normal(0, 0.3, 25)
    resp = perturbation_response(net, p, orb.x0, delta, duration=15.0)
    slowest = w * amp * (2 - 2 * np.cos(np.pi / 5))
    assert resp.decay_rate == pytest.approx(slowest, rel=0.02)
    assert 0 < resp.recovery_time < 15
    assert resp.plot() is not None


def test_unlocked_network_is_refused():
    net = CpgNetwork(chain(2, 5.0))
    p = net.parameters(omega=[1.0, 2.0])
    with pytest.raises(AnalysisError, match="common omega"):
        compare_closed_form(net, p, np.arange(3.0), np.zeros((3, 10)))
