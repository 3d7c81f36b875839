import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oscillators.controllers import (
    FULL_NAMES,
    Features,
    feature_layout,
    feature_map,
    feature_waveform,
    feature_waveform_sx,
)

IDX = {n: k for k, n in enumerate(FULL_NAMES)}


def full(**kw):
    f = np.array([0.4, 0.4, 0, 0, 1, 1, 0.5, 0.5, 1, 1, 0, 0, 1.0])
    for k, v in kw.items():
        f[IDX[k]] = v
    return f


def triangle(t, amp, off, period, c=0.0):
    """Independent reference: symmetric triangle, rising through off at t = c."""
    u = np.mod((t - c) / period, 1.0)
    return off + amp * np.where(u < 0.25, 4 * u, np.where(u < 0.75, 2 - 4 * u, 4 * u - 4))


T = np.linspace(0, 3, 3001)


def test_all_neutral_is_symmetric_triangle():
    np.testing.assert_allclose(
        feature_waveform(T, full(A_up=0.5, A_down=0.5, B=0.1, C=0.2, D=1.5)),
        triangle(T, 0.5, 0.1, 1.5, 0.2),
        atol=1e-12,
    )


def test_features_off_map_to_neutral_values():
    layout = feature_layout(Features.none())
    m, c = feature_map(Features.none())
    p = layout.to_vector(A_up=0.5, B=0.1, C=0.2, D=1.5)
    np.testing.assert_allclose(m @ p + c, full(A_up=0.5, A_down=0.5, B=0.1, C=0.2, D=1.5))


def test_symmetry_limits_sawtooth_and_reverse():
    # dual off: E -> 1 is a sawtooth over the whole cycle, E -> -1 a reverse sawtooth
    m, c = feature_map(Features(dual=False))
    lay = feature_layout(Features(dual=False))
    e = 0.98
    w = feature_waveform(T, m @ lay.to_vector(A_up=1.0, E_up=e, D=1.0) + c)
    dw = np.diff(w)
    rising = dw > 0
    assert rising.mean() == pytest.approx((1 + e) / 2, abs=0.01)
    w = feature_waveform(T, m @ lay.to_vector(A_up=1.0, E_up=-e, D=1.0) + c)
    assert (np.diff(w) > 0).mean() == pytest.approx((1 - e) / 2, abs=0.01)
    w = feature_waveform(T, m @ lay.to_vector(A_up=1.0, E_up=0.0, D=1.0) + c)
    np.testing.assert_allclose(w, triangle(T, 1.0, 0.0, 1.0), atol=1e-12)


def test_dual_halves_are_independent():
    w = feature_waveform(T, full(A_up=0.6, A_down=0.2, B=0.0, D=1.0))
    assert w.max() == pytest.approx(0.6) and w.min() == pytest.approx(-0.2)
    u = np.mod(T, 1.0)
    np.testing.assert_allclose(w[u < 0.5], triangle(T, 0.6, 0, 1.0)[u < 0.5], atol=1e-12)


def test_width_skew_and_squareness():
    f = full(A_up=1.0, A_down=1.0, alpha_up=0.5, gamma_up=0.0, D=1.0)
    w = feature_waveform(T, f)
    u = np.mod(T, 1.0)
    # pulse in the first quarter only (alpha 0.5 of the half, skew 0 = at the start)
    assert np.all(w[(u > 0.25) & (u < 0.5)] == 0)
    assert w[(u < 0.25)].max() == pytest.approx(1.0)
    # skew 1: the pulse sits at the end of the half
    w = feature_waveform(T, full(A_up=1.0, alpha_up=0.5, gamma_up=1.0, D=1.0))
    assert np.all(w[(u > 0.0) & (u < 0.25)] == 0) and w[(u > 0.25) & (u < 0.5)].max() == 1.0
    # skew has no effect at full width
    np.testing.assert_array_equal(
        feature_waveform(T, full(gamma_up=0.1)), feature_waveform(T, full(gamma_up=0.9))
    )
    # squareness: clipped at q, rescaled: the plateau reaches the full amplitude
    w = feature_waveform(T, full(A_up=1.0, q_up=0.25, D=1.0))
    assert w.max() == pytest.approx(1.0)
    assert np.mean(np.isclose(w, 1.0)) == pytest.approx(0.5 * 0.75, abs=0.01)


SHAPE = st.tuples(
    st.floats(-1.5, 1.5), st.floats(-1.5, 1.5),  # amplitudes
    st.floats(-0.98, 0.98), st.floats(-0.98, 0.98),  # symmetry
    st.floats(0.05, 1.0), st.floats(0.05, 1.0),  # width
    st.floats(0.0, 1.0), st.floats(0.0, 1.0),  # skew
    st.floats(0.02, 1.0), st.floats(0.02, 1.0),  # squareness
    st.floats(-1.0, 1.0), st.floats(-5.0, 5.0), st.floats(0.1, 5.0),  # B, C, D
)  # fmt: skip


@settings(max_examples=150, deadline=None)
@given(SHAPE)
def test_period_range_and_continuity(shape):
    f = np.array(shape)
    a_u, a_d, e_u, e_d, al_u, al_d, _, _, q_u, q_d, b, _, d = f
    t = np.linspace(0, 2 * d, 20001)
    w = feature_waveform(t, f)
    # period
    np.testing.assert_allclose(feature_waveform(t + d, f), w, atol=1e-9)
    # range
    assert w.max() <= b + max(a_u, 0) - min(a_d, 0) + 1e-12
    assert w.min() >= b + min(a_u, 0) - max(a_d, 0) - 1e-12
    # continuity: no jump larger than the steepest slope allows over one sample
    slope = 0.0
    for amp, e, al, q in ((a_u, e_u, al_u, q_u), (a_d, e_d, al_d, q_d)):
        p = (1 + e) / 2
        slope = max(slope, abs(amp) / q / (al * min(p, 1 - p)) * 2 / d)
    assert np.abs(np.diff(w)).max() <= slope * (t[1] - t[0]) * (1 + 1e-6) + 1e-12


def test_symbolic_equals_numpy():
    t = ca.SX.sym("t")
    p = ca.SX.sym("p", 13)
    fn = ca.Function("w", [t, p], [feature_waveform_sx(t, p)])
    rng = np.random.default_rng(1)
    for _ in range(20):
        f = np.array([rng.uniform(lo, hi) for lo, hi in [
            (-1, 1), (-1, 1), (-0.9, 0.9), (-0.9, 0.9), (0.1, 1), (0.1, 1), (0, 1), (0, 1),
            (0.05, 1), (0.05, 1), (-1, 1), (-2, 2), (0.2, 3)]])  # fmt: skip
        ts = rng.uniform(-5, 5, 50)
        ref = feature_waveform(ts, f)
        got = np.array([float(fn(x, f)) for x in ts])
        np.testing.assert_allclose(got, ref, atol=1e-12)


_CTRL = []


def _controller():
    from oscillators.controllers import FeatureWaveformController

    if not _CTRL:
        _CTRL.append(FeatureWaveformController(2))
    return _CTRL[0]


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2**31 - 1))
def test_compiled_controller_period_and_range(seed):
    c = _controller()
    lo, hi = c.layout.bounds()
    p = lo + (hi - lo) * np.random.default_rng(seed).random(len(lo))
    p[0] = 0.5  # common period (s); joint periods 0.5 s and 1 s
    p[c.layout.index("D[0]")], p[c.layout.index("D[1]")] = 1.0, 2.0
    jp = c.joint_parameters(p)
    u = c.simulate(p, 400).setpoints[0]
    t = np.arange(400) * 0.01
    for j in range(2):
        np.testing.assert_allclose(u[:, j], np.clip(feature_waveform(t, jp[j]), -np.pi / 2,
                                                     np.pi / 2), atol=1e-9)  # fmt: skip
        d = jp[j, IDX["D"]]
        k = round(d / 0.01)
        np.testing.assert_allclose(u[k:, j], u[:-k, j], atol=1e-9)


# --- each feature at its neutral value is the simpler waveform --------------------------
def _pwl_lobe(s, amp, p, alpha, s0, q):
    """Independent reference lobe on ``s`` in [0, 1]: a trapezoid through its breakpoints.

    The pulse starts at ``s0``, lasts ``alpha``, rises to the full amplitude at the fraction
    ``q p`` of the pulse and falls from ``1 - q (1 - p)``; zero outside.
    """
    xp = [s0, s0 + alpha * q * p, s0 + alpha * (1 - q * (1 - p)), s0 + alpha]
    return amp * np.interp(s, xp, [0.0, 1.0, 1.0, 0.0], left=0.0, right=0.0)


def _pwl_waveform(t, lobe_up, lobe_down, b, c, d):
    u = np.mod((t - c) / d, 1.0)
    return b + np.where(u < 0.5, lobe_up(2 * u), -lobe_down(2 * u - 1))


def _simpler(feature, f, t):
    """The waveform without ``feature``, from its own (simpler) definition."""
    a_u, a_d, e_u, e_d, al_u, al_d, g_u, g_d, q_u, q_d, b, c, d = f
    p_u, p_d = (1 + e_u) / 2, (1 + e_d) / 2
    s0_u, s0_d = g_u * (1 - al_u), g_d * (1 - al_d)
    if feature == "symmetry":  # peak in the middle of each pulse: p = 1/2
        p_u = p_d = 0.5
    if feature == "width":  # the pulse fills its half-cycle; where it sits is then moot
        al_u = al_d = 1.0
        s0_u = s0_d = 0.0
    if feature == "skew":  # the narrowed pulse is centred in its half-cycle
        s0_u, s0_d = (1 - al_u) / 2, (1 - al_d) / 2
    if feature == "squareness":  # plain triangles: the plateau shrinks to the peak
        q_u = q_d = 1.0
    if feature == "dual":  # the lower half is the time-mirror of the upper half
        return _pwl_waveform(
            t,
            lambda s: _pwl_lobe(s, a_u, p_u, al_u, s0_u, q_u),
            lambda s: _pwl_lobe(1 - s, a_u, p_u, al_u, s0_u, q_u),
            b, c, d,
        )  # fmt: skip
    return _pwl_waveform(
        t,
        lambda s: _pwl_lobe(s, a_u, p_u, al_u, s0_u, q_u),
        lambda s: _pwl_lobe(s, a_d, p_d, al_d, s0_d, q_d),
        b, c, d,
    )  # fmt: skip


FEATURES = ("symmetry", "dual", "width", "skew", "squareness")


@pytest.mark.parametrize("feature", FEATURES)
@settings(max_examples=40, deadline=None)
@given(shape=SHAPE)
def test_each_feature_at_neutral_reduces_to_simpler_waveform(feature, shape):
    full_free = np.array(shape)
    off = Features(**{feature: False})
    layout, (m, c) = feature_layout(off), feature_map(off)
    # the switched-off controller takes the remaining values of the free shape
    lo, hi = layout.bounds()
    free = np.clip([full_free[IDX[n]] for n in layout.names], lo, hi)
    values = dict(zip(layout.names, free, strict=True))
    full = m @ layout.to_vector(values) + c
    t = np.linspace(-1.0, 3.0, 4001) * full[IDX["D"]]
    w = feature_waveform(t, full)
    # atol: rounding of the phase u (~1e-14) times the steepest slope allowed by the bounds
    np.testing.assert_allclose(w, _simpler(feature, full, t), atol=1e-7)
    if feature == "dual":  # odd about the phase C: w(C - s) - B = -(w(C + s) - B)
        b, c0 = full[IDX["B"]], full[IDX["C"]]
        np.testing.assert_allclose(
            feature_waveform(c0 - t, full) - b, -(feature_waveform(c0 + t, full) - b), atol=1e-7
        )
    if feature == "width":  # at full width the skew has no effect
        moved = full.copy()
        moved[IDX["gamma_up"]], moved[IDX["gamma_down"]] = 0.1, 0.9
        np.testing.assert_array_equal(feature_waveform(t, moved), w)
    # and the switched-off parameters sit at their neutral values in the full vector
    neutral = {"symmetry": {"E_up": 0, "E_down": 0}, "width": {"alpha_up": 1, "alpha_down": 1},
               "skew": {"gamma_up": 0.5, "gamma_down": 0.5}, "squareness": {"q_up": 1, "q_down": 1},
               "dual": {}}[feature]  # fmt: skip
    for name, v in neutral.items():
        assert full[IDX[name]] == v
