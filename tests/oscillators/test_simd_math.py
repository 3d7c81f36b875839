"""Error bounds of the vectorised math against glibc's scalar libm (< 1 ulp itself).

The own polynomials (``math="own"``) are checked over their whole stated input range; the
libmvec functions the default ``math="simd"`` uses (``exp``, ``asin``) against glibc's
documented few-ulp accuracy. Every value goes through a real population kernel.
"""

import casadi as ca
import numpy as np
import pytest

from oscillators.compile import find_compiler
from oscillators.population import PopulationKernel, PopulationOptions, has_libmvec
from oscillators.simd_math import EXP_REL_ERROR, SIN_ABS_ERROR, SIN_RANGE

EPS = np.finfo(float).eps


def _kernel(math, fns, name):
    x = ca.SX.sym("x")
    none = ca.SX.sym("none", 0)
    f = ca.Function(name, [none, x], [none, ca.vertcat(*[fn(x) for fn in fns])])
    return PopulationKernel(f, f"{name}_{math}", ("member",), PopulationOptions(math=math))


def _eval(kern, x):
    _, (y,) = kern.run(np.zeros((x.size, 0)), [x[:, None]], 1)
    return y[:, 0, :]


@pytest.fixture(scope="module")
def own():
    return _kernel("own", (ca.sin, ca.cos, ca.exp), "t_own_math")


def _inputs(rng, lo, hi, n=200_000):
    return np.concatenate([rng.uniform(lo, hi, n), np.linspace(lo, hi, n)])


@pytest.mark.parametrize("span", [np.pi, 100.0, 1e4, SIN_RANGE])
def test_own_sin_cos_within_stated_bound(own, span):
    x = _inputs(np.random.default_rng(1), -span, span)
    y = _eval(own, x)
    assert np.max(np.abs(y[:, 0] - np.sin(x))) <= SIN_ABS_ERROR
    assert np.max(np.abs(y[:, 1] - np.cos(x))) <= SIN_ABS_ERROR


def test_own_sin_cos_near_multiples_of_half_pi(own):
    # the cancellation points of the reduction: k pi / 2 and their neighbours
    k = np.arange(-2000, 2001)
    x = np.concatenate([k * np.pi / 2, np.nextafter(k * np.pi / 2, np.inf), [0.0, -0.0, 1e-300]])
    y = _eval(own, x)
    assert np.max(np.abs(y[:, 0] - np.sin(x))) <= SIN_ABS_ERROR
    assert np.max(np.abs(y[:, 1] - np.cos(x))) <= SIN_ABS_ERROR
    # small arguments keep their relative accuracy (sin x ~ x)
    small = np.geomspace(1e-300, 0.5, 2000)
    ys = _eval(own, small)[:, 0]
    assert np.max(np.abs(ys - np.sin(small)) / np.sin(small)) <= 2 * EPS


def test_own_sin_is_odd(own):
    x = np.random.default_rng(2).uniform(-50, 50, 10_000)
    np.testing.assert_array_equal(_eval(own, -x)[:, 0], -_eval(own, x)[:, 0])


def test_own_exp_within_stated_bound(own):
    x = _inputs(np.random.default_rng(3), -708.0, 709.0)
    y = _eval(own, x)[:, 2]
    ref = np.exp(x)
    assert np.max(np.abs(y - ref) / ref) <= EXP_REL_ERROR


def test_own_exp_special_values(own):
    x = np.array([0.0, -0.0, 710.0, 1e308, -746.0, -1e308, np.inf, -np.inf, -744.0, -709.5])
    with np.errstate(over="ignore"):
        ref = np.exp(x)
    y = _eval(own, x)[:, 2]
    np.testing.assert_array_equal(y[:8], ref[:8])
    # subnormal results round once: within one subnormal step of libm
    assert np.all(np.abs(y[8:] - ref[8:]) <= 5e-324 + EXP_REL_ERROR * ref[8:])
    assert np.isnan(_eval(own, np.array([np.nan]))[0, 2])


@pytest.mark.skipif(not has_libmvec(find_compiler() or "gcc"), reason="no glibc libmvec")
def test_libmvec_functions_of_the_default_math_within_a_few_ulp():
    kern = _kernel("simd", (ca.exp, ca.asin, ca.tanh), "t_mvec_math")
    rng = np.random.default_rng(4)
    x = _inputs(rng, -700.0, 700.0, 50_000)
    e = _eval(kern, x)[:, 0]
    assert np.max(np.abs(e - np.exp(x)) / np.exp(x)) <= 4 * EPS
    u = _inputs(rng, -1.0, 1.0, 50_000)
    y = _eval(kern, u)
    for col, ref in ((1, np.arcsin(u)), (2, np.tanh(u))):
        assert np.max(np.abs(y[:, col] - ref) / np.maximum(np.abs(ref), 1e-300)) <= 4 * EPS
