import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oscillators.controllers import FourierController, SinusoidalController

T = np.arange(400) * 0.01


def test_sinusoid_matches_formula(controllers):
    c = controllers["sinusoidal"]
    p = c.parameters({"f": 1.3, "A[head_l]": 0.5, "O[head_l]": -0.2, "phi[head_l]": 2.0})
    u = c.simulate(p, 400).setpoints[0, :, 0]
    np.testing.assert_allclose(u, 0.5 * np.sin(2 * np.pi * 1.3 * T + 2.0) - 0.2, atol=1e-12)


def test_homogeneous_sinusoid_clones_parameters():
    c = SinusoidalController(3, homogeneous=True)
    u = c.simulate(c.parameters({"A": 0.3, "phi": 1.0}), 100).setpoints[0]
    np.testing.assert_allclose(u[:, 0], u[:, 2])


def test_ffc_is_a_normalised_sinusoid(controllers):
    c = controllers["ffc"]
    p = c.parameters({"w": 4.0, "A[spine]": 0.7, "a0[spine]": 0.0, "a1[spine]": 0.3,
                      "b1[spine]": 0.4})  # fmt: skip
    u = c.simulate(p, 400).setpoints[0, :, 2]
    # a1 cos + b1 sin = 0.5 sin(w t + atan2(a1, b1)); normalised by 0.5
    np.testing.assert_allclose(u, 0.7 * np.sin(4.0 * T + math.atan2(0.3, 0.4)), atol=1e-12)


@settings(max_examples=25, deadline=None)
@given(
    st.lists(st.floats(-1, 1), min_size=5, max_size=5),
    st.floats(0.05, 1.5),
)
def test_tfc_normalisation_bounds(coeffs, amp):
    c = _tfc()
    if max(abs(x) for x in coeffs) < 1e-3:
        return
    names = ["a0[0]", "a1[0]", "b1[0]", "a2[0]", "b2[0]"]
    p = c.parameters(dict(zip(names, coeffs, strict=True)), **{"A[0]": amp, "w": 2 * math.pi})
    # one full period at fine resolution
    inst = c.make_instance(p)
    u = np.array([inst.step(0.001)[0] for _ in range(1000)])
    assert np.abs(u).max() <= amp * (1 + 1e-12)
    assert np.abs(u).max() >= amp * (1 - 2e-3)  # sampled at 1 ms: peak between samples
    # the normaliser is the exact extreme: compare with a dense independent evaluation
    s = np.linspace(0, 2 * math.pi, 200001)
    a0, a1, b1, a2, b2 = coeffs
    f = a0 + a1 * np.cos(s) + b1 * np.sin(s) + a2 * np.cos(2 * s) + b2 * np.sin(2 * s)
    q = c.prepare(p)
    assert 1 / q[-1] == pytest.approx(np.abs(f).max(), rel=1e-8, abs=1e-12)


_TFC = []


def _tfc():
    if not _TFC:
        _TFC.append(FourierController(1, 2))
    return _TFC[0]


def test_ffc_offset_term_shifts_and_bounds(controllers):
    c = controllers["ffc"]
    p = c.parameters({"A[tail]": 1.0, "a0[tail]": 0.5, "a1[tail]": 0.0, "b1[tail]": 0.5})
    u = c.simulate(p, 400).setpoints[0, :, 3]
    # f = 0.5 + 0.5 sin: crest 1, trough 0 -> theta in [0, 1]
    assert u.max() == pytest.approx(1.0, abs=1e-3) and u.min() == pytest.approx(0.0, abs=1e-3)
