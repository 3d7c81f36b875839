"""The population (SIMD) engine of Controller.simulate against the scalar compiled path."""

import numpy as np
import pytest

from oscillators.controllers import ServoLag, ServoLimits
from oscillators.population import PopulationOptions

from .conftest import random_population

KINDS = ["sinusoidal", "ffc", "tfc", "neural", "invsin", "cpg", "waveform", "walking"]
LIM, PLANT = ServoLimits(max_rate=4.0), ServoLag(0.04)


def _both(c, ps, n, **kw):
    a = c.simulate(ps, n, limits=LIM, plant=PLANT, **kw)
    b = c.simulate(ps, n, limits=LIM, plant=PLANT, engine="casadi")
    return a, b


@pytest.mark.parametrize("kind", KINDS)
def test_libm_population_equals_scalar_compiled_path(controllers, kind):
    # no rounding-changing flag: the same operations as CasADi's C, to 1e-12 relative
    c = controllers[kind]
    ps = random_population(c, 37, seed=21)  # 37: a padded last block
    a, b = _both(c, ps, 300, options=PopulationOptions(math="libm", compile=c.options))
    np.testing.assert_allclose(a.setpoints, b.setpoints, rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(a.measured, b.measured, rtol=1e-12, atol=1e-300)
    assert a.meta["engine"] == "population" and b.meta["engine"] == "casadi"


def _tame(c, m, seed):
    """Parameter sets near the defaults: no chaotic member amplifies rounding (CPG)."""
    lo, hi = c.layout.bounds()
    rng = np.random.default_rng(seed)
    p = c.layout.defaults() + 0.1 * (hi - lo) * rng.uniform(-1, 1, (m, len(lo)))
    return np.clip(p, lo, hi)


@pytest.mark.parametrize("kind", KINDS)
def test_simd_population_error_is_bounded(controllers, kind):
    # default math: own sin/cos (<= 4.5e-16 abs) and libmvec (few ulp), grown over 300
    # closed-loop steps; a flipped event (neural trigger, re-timing) would show as O(1)
    c = controllers[kind]
    ps = random_population(c, 37, seed=22) if kind != "cpg" else _tame(c, 37, 22)
    a, b = _both(c, ps, 300)
    assert a.meta["math"] == "simd"
    # the neural network (weights up to 10, two tanh in series, fed back) amplifies the
    # few-ulp tanh/exp differences most: measured 6e-10 rad; the others <= 1e-13
    tol = 1e-8 if kind == "neural" else 1e-11
    np.testing.assert_allclose(a.setpoints, b.setpoints, rtol=0, atol=tol)


@pytest.mark.parametrize("kind", ["neural", "cpg", "walking"])
def test_thread_split_is_identical(controllers, kind):
    c = controllers[kind]
    ps = random_population(c, 150, seed=23)
    one = c.simulate(ps, 200, limits=LIM, plant=PLANT, threads=1)
    two = c.simulate(ps, 200, limits=LIM, plant=PLANT, threads=2)
    np.testing.assert_array_equal(one.setpoints, two.setpoints)
    np.testing.assert_array_equal(one.measured, two.measured)


def test_population_engine_takes_any_step_count_and_can_skip_measured(controllers):
    c = controllers["sinusoidal"]
    ps = random_population(c, 3, seed=24)
    r = c.simulate(ps, 150, measured=False)
    assert r.setpoints.shape == (3, 150, 4) and r.measured is None
    ref = c.simulate(ps, 150, engine="casadi", chunk=50)
    np.testing.assert_allclose(r.setpoints, ref.setpoints, atol=1e-12)
