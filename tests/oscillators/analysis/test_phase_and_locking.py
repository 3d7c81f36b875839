import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oscillators import CpgNetwork, chain
from oscillators.analysis import (
    circular_mean,
    circular_sd,
    cycles_to_converge,
    kuramoto_order,
    peak_times,
    phase_differences,
    phases_from_events,
    phases_from_hilbert,
    phases_from_states,
    steady_state,
    wrap,
)
from oscillators.errors import AnalysisError

T = np.arange(0, 20, 0.01)


def _cosines(lags, freq=0.5, amp=0.4, off=0.1):
    ph = 2 * np.pi * freq * T[:, None] + np.asarray(lags)
    return ph, off + amp * np.cos(ph)


def test_three_phase_definitions_agree_on_a_cosine():
    lags = [0.0, 0.7, -1.2]
    true, y = _cosines(lags)
    ev = phases_from_events(T, y)
    hb = phases_from_hilbert(T, y)
    st_ = phases_from_states(T, true)
    for est, tol in ((ev, 2e-3), (hb, 2e-3), (st_, 1e-12)):
        lock = phase_differences(est, pairs=[(0, 1), (0, 2)], desired=[0.7, -1.2])
        np.testing.assert_allclose(lock.error, 0, atol=tol)
        assert lock.method == est.method
    # events: phase 0 mod 2 pi at the peaks, same as the state's phase
    ok = np.isfinite(ev.phase[:, 0])
    np.testing.assert_allclose(wrap(ev.phase[ok, 0] - true[ok, 0]), 0, atol=2e-3)


def test_events_ignore_a_ripple_at_the_trough():
    """A joint held up by the ground near its trough (the YaMoR snake's middle joint under
    the corrected contact) shows a small local maximum there; it is not a cycle's peak."""
    true, y = _cosines([0.0])
    rippled = y + 0.15 * np.exp(-((wrap(true - np.pi) / 0.15) ** 2))  # prominence ~ 15 %
    ev = phases_from_events(T, rippled)
    ok = np.isfinite(ev.phase[:, 0])
    np.testing.assert_allclose(wrap(ev.phase[ok, 0] - true[ok, 0]), 0, atol=5e-3)
    assert peak_times(T, rippled[:, 0]).size == peak_times(T, y[:, 0]).size == 9


def test_hilbert_refuses_non_oscillating_signals():
    with pytest.raises(AnalysisError, match="cycles"):
        phases_from_hilbert(T, np.cos(2 * np.pi * 0.05 * T))  # one cycle only
    ramp = np.where(T < 10, 0.0, 1.0) * np.cos(2 * np.pi * T)
    with pytest.raises(AnalysisError, match="envelope"):
        phases_from_hilbert(T, ramp)
    with pytest.raises(AnalysisError, match="peak"):
        phases_from_events(T, np.zeros_like(T) + 1.0)


def test_circular_statistics():
    rng = np.random.default_rng(0)
    a = wrap(3.0 + rng.normal(0, 0.1, 20000))
    assert circular_mean(a) == pytest.approx(3.0, abs=5e-3)
    assert circular_sd(a) == pytest.approx(0.1, rel=0.03)
    assert circular_sd(np.full(10, 1.0)) == pytest.approx(0.0, abs=1e-7)


@settings(max_examples=30, deadline=None)
@given(st.floats(-10, 10), st.floats(-np.pi + 0.01, np.pi - 0.01))
def test_wrap_is_periodic_and_bounded(a, b):
    w = wrap(a)
    assert -np.pi <= w < np.pi
    assert np.isclose(np.cos(w), np.cos(a)) and np.isclose(np.sin(w), np.sin(a))
    assert wrap(b) == pytest.approx(b)


def test_kuramoto_and_convergence_on_the_cpg():
    net = CpgNetwork(chain(5, 5.0, 2 * np.pi / 5))
    p = net.parameters(amplitude=0.5)
    tr = net.simulator().run(net.random_state(np.random.default_rng(1)), p, 2000, states=True)
    ph = phases_from_states(tr.t, net.split_state(tr.y)["phi"])
    psi = np.arange(5) * 2 * np.pi / 5
    r = kuramoto_order(ph, offsets=psi)
    assert r[-1] == pytest.approx(1.0, abs=1e-9) and r[0] < 0.99
    assert kuramoto_order(ph)[-1] < 1e-6  # a full travelling wave has zero plain order
    conv = cycles_to_converge(ph, [(k, k + 1) for k in range(4)], [2 * np.pi / 5] * 4, 0.25)
    assert conv.converged and 0 < conv.cycles < 5
    # tighter tolerance takes longer
    tight = cycles_to_converge(ph, [(k, k + 1) for k in range(4)], [2 * np.pi / 5] * 4, 0.25, 1e-3)
    assert tight.time > conv.time
    never = cycles_to_converge(ph, [(0, 1)], [0.0], 0.25)
    assert not never.converged and never.cycles == np.inf


def test_steady_state_period_amplitude_offset():
    net = CpgNetwork(chain(3, 5.0, 0.5))
    p = net.parameters(amplitude=[0.2, 0.4, 0.6], offset=[0.0, 0.1, -0.1])
    tr = net.simulator().run(net.random_state(np.random.default_rng(2)), p, 3000)
    ss = steady_state(tr.t, tr.y, tol=1e-4)
    assert ss.converged and 0 < ss.t_steady < 20
    assert ss.period == pytest.approx(4.0, rel=1e-3)
    np.testing.assert_allclose(ss.amplitude, [0.2, 0.4, 0.6], atol=2e-4)
    np.testing.assert_allclose(ss.offset, [0.0, 0.1, -0.1], atol=2e-4)
    fig = ss.plot()
    assert fig is not None


def test_bad_analysis_input():
    with pytest.raises(AnalysisError, match="strictly increasing"):
        phases_from_states(np.zeros(5), np.zeros((5, 2)))
    with pytest.raises(AnalysisError, match="non-finite"):
        phases_from_events(T, np.full_like(T, np.nan))
    ph = phases_from_states(T, np.zeros((T.size, 2)))
    with pytest.raises(AnalysisError, match="out of range"):
        phase_differences(ph, pairs=[(0, 5)])
    with pytest.raises(AnalysisError, match="frequency"):
        cycles_to_converge(ph, [(0, 1)], [0.0], -1.0)
