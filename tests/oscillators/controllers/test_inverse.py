import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oscillators.controllers import (
    InverseSinusoidalController,
    ServoLag,
    ServoLimits,
    inverse_sinusoid,
    inverse_sinusoid_sx,
)


@settings(max_examples=200, deadline=None)
@given(
    st.floats(0.0, 0.9999),
    st.floats(0.05, 1.5),
    st.floats(-0.5, 0.5),
    st.floats(0.1, 3.0),
)
def test_round_trip_both_branches(frac, amp, off, f):
    period = 1 / f
    t = frac * period
    theta = amp * math.sin(2 * math.pi * f * t) + off
    vel = math.cos(2 * math.pi * f * t)
    if abs(vel) < 1e-6:  # at the crest/trough the branch is ambiguous; tested below
        return
    t_star = float(inverse_sinusoid(theta, np.sign(vel), amp, off, f))
    d = (t_star - t + period / 2) % period - period / 2
    # conditioning: d t ~ eps / (A 2 pi f |cos|)
    assert abs(d) <= 1e-9 / abs(vel) * period + 1e-12
    assert 0 <= t_star < period


def test_crest_trough_and_clipping():
    amp, off, f = 0.5, 0.1, 2.0
    period = 0.5
    for direction in (1, -1):
        assert inverse_sinusoid(0.6, direction, amp, off, f) == pytest.approx(period / 4)
        assert inverse_sinusoid(-0.4, direction, amp, off, f) == pytest.approx(3 * period / 4)
        assert inverse_sinusoid(5.0, direction, amp, off, f) == pytest.approx(period / 4)
        assert inverse_sinusoid(-5.0, direction, amp, off, f) == pytest.approx(3 * period / 4)
    assert inverse_sinusoid(0.1, 1, amp, off, f) == pytest.approx(0.0)
    assert inverse_sinusoid(0.1, -1, amp, off, f) == pytest.approx(period / 2)


def test_symbolic_matches_numpy():
    th, d = ca.SX.sym("th"), ca.SX.sym("d")
    fn = ca.Function("inv", [th, d], [inverse_sinusoid_sx(th, d, 0.7, -0.2, 1.5)])
    rng = np.random.default_rng(0)
    for _ in range(200):
        x, s = rng.uniform(-1.5, 1.5), rng.choice([-1.0, 1.0])
        assert float(fn(x, s)) == pytest.approx(float(inverse_sinusoid(x, s, 0.7, -0.2, 1.5)))


def test_follows_plain_sinusoid_when_actuator_tracks():
    c = InverseSinusoidalController(3)
    p = c.parameters(A=0.5, O=0.1, f=1.0, delta=0.1)
    u = c.simulate(p, 300).setpoints[0]  # ideal servo: never re-timed
    t = np.arange(300) * 0.01
    np.testing.assert_allclose(u[:, 1], 0.5 * np.sin(2 * np.pi * t) + 0.1, atol=1e-9)


def test_retiming_turns_back_at_a_blocked_actuator():
    c = InverseSinusoidalController(1)
    p = c.parameters(A=0.8, O=0.0, f=0.5, delta=0.05)
    # the clamp at +-0.4 stands in for an obstacle: the actuator cannot follow past it
    inst = c.make_instance(p, ServoLimits(-1.0, 1.0))
    y, out, retimed = 0.0, [], []
    for _ in range(600):
        u = float(inst.step(0.01, [y])[0])
        out.append(u)
        y = min(max(u, -0.4), 0.4)  # blocked actuator
    out = np.array(out)
    # without re-timing the command would reach 0.8; re-timing keeps it near the block
    assert out.max() < 0.4 + 0.05 + 2 * np.pi * 0.5 * 0.8 * 0.01 + 1e-9
    assert out.min() > -0.4 - 0.05 - 2 * np.pi * 0.5 * 0.8 * 0.01 - 1e-9
    # and it keeps oscillating between the blocks
    assert out[300:].max() > 0.35 and out[300:].min() < -0.35
    del retimed


def test_lagging_actuator_triggers_retiming():
    c = InverseSinusoidalController(2, homogeneous=True)
    p = c.parameters(A=0.6, O=0.0, f=0.8, delta=0.05)
    res = c.simulate(p, 1000, plant=ServoLag(0.08))
    assert (
        np.abs(res.setpoints[0, 100:, 0] - 0.6 * np.sin(2 * np.pi * 0.8 * res.t[100:])).max() > 0.1
    )
