"""Powell's method on the unit box (cosim.learning.powell) against analytic functions and scipy."""

import numpy as np
import pytest
from scipy.optimize import minimize

from cosim.learning.powell import powell_minimize

Z0 = np.array([0.1, 0.1])


def bowl(c):
    c = np.asarray(c, dtype=float)
    return lambda z: float(np.sum(((np.asarray(z) - c) / np.linspace(0.5, 1.5, c.size)) ** 2))


@pytest.mark.parametrize("c", [(0.3, 0.8), (0.6, 0.2, 0.45, 0.9, 0.1)])
def test_finds_a_quadratic_minimum_like_scipy(c):
    f = bowl(c)
    z0 = np.full(len(c), 0.5)
    ours = powell_minimize(f, z0, xtol=1e-4, ftol=1e-8, maxfev=2000)
    ref = minimize(f, z0, method="Powell", bounds=[(0, 1)] * len(c),
                   options={"xtol": 1e-4, "ftol": 1e-8, "maxfev": 2000})  # fmt: skip
    assert ours.success
    np.testing.assert_allclose(ours.x, c, atol=1e-3)
    np.testing.assert_allclose(ours.x, ref.x, atol=1e-3)
    assert ours.fun == pytest.approx(f(ours.x))


def test_a_minimum_on_the_bound_is_reached_and_never_left():
    seen = []

    def f(z):
        seen.append(np.array(z))
        return bowl((1.4, -0.2))(z)  # outside the box: the corner (1, 0) is the constrained minimum

    res = powell_minimize(f, (0.5, 0.5), xtol=1e-4, ftol=1e-10, maxfev=500)
    np.testing.assert_allclose(res.x, (1.0, 0.0), atol=1e-3)
    assert all(((0.0 <= z) & (z <= 1.0)).all() for z in seen)


def _two_basins(z):
    # a narrow deep minimum at Z0 and a broad shallow one at (0.7, 0.7)
    z = np.asarray(z, dtype=float)
    return float(-np.exp(-np.sum((z - Z0) ** 2) / 0.02**2)
                 - 0.5 * np.exp(-np.sum((z - 0.7) ** 2) / 0.3**2))  # fmt: skip


def test_a_line_search_never_loses_ground():
    f0 = _two_basins(Z0)
    ours = powell_minimize(_two_basins, Z0, xtol=0.05, ftol=0.02, maxfev=200)
    assert ours.fun <= f0 and np.allclose(ours.x, Z0)
    # scipy's bounded line search moves to the segment's own (shallower) minimum
    ref = minimize(_two_basins, Z0, method="Powell", bounds=[(0, 1)] * 2,
                   options={"xtol": 0.05, "ftol": 0.02, "maxfev": 200})  # fmt: skip
    assert ref.fun > f0 + 0.5


def test_the_budget_is_kept():
    calls = []

    def f(z):
        calls.append(1)
        return bowl((0.2, 0.7, 0.4))(z)

    res = powell_minimize(f, (0.9, 0.1, 0.5), xtol=1e-6, ftol=1e-14, maxfev=7)
    assert len(calls) == res.nfev == 7 and not res.success
    assert res.fun == pytest.approx(f(res.x))
