import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oscillators.controllers import (
    ControllerParameterError,
    ParameterLayout,
    ParameterSpec,
    SinusoidalController,
)
from oscillators.errors import OscillatorError, ParameterError


def test_errors_derive_from_package_hierarchy():
    assert issubclass(ControllerParameterError, ParameterError)
    assert issubclass(ControllerParameterError, OscillatorError)


def test_spec_rejects_default_outside_bounds():
    with pytest.raises(ControllerParameterError, match="'A'.*outside"):
        ParameterSpec("A", "rad", 0.0, 1.0, 2.0)
    with pytest.raises(ControllerParameterError, match="lower <= upper"):
        ParameterSpec("A", "rad", 1.0, 0.0, 0.5)


def test_duplicate_names_rejected():
    s = ParameterSpec("A", "rad", 0.0, 1.0, 0.5)
    with pytest.raises(ControllerParameterError, match="duplicate"):
        ParameterLayout([s, s])


def test_vector_mapping_round_trip_and_defaults():
    c = SinusoidalController(["a", "b"])
    v = c.parameters({"A[a]": 0.3, "phi[b]": 1.0}, f=1.5)
    d = c.layout.to_dict(v)
    assert d["A[a]"] == 0.3 and d["phi[b]"] == 1.0 and d["f"] == 1.5
    assert d["A[b]"] == c.layout.specs[c.layout.index("A[b]")].default
    np.testing.assert_array_equal(c.layout.to_vector(d, strict=True), v)


def test_bad_parameters_give_clear_errors():
    c = SinusoidalController(["a", "b"])
    good = c.layout.defaults()
    with pytest.raises(ControllerParameterError, match=r"length 7.*got shape \(6,\)"):
        c.layout.validate(good[:-1])
    bad = good.copy()
    bad[c.layout.index("A[b]")] = 2.0
    with pytest.raises(ControllerParameterError, match=r"A\[b\] = 2 outside \[0, 1.5708\] rad"):
        c.layout.validate(bad)
    bad = good.copy()
    bad[c.layout.index("O[a]")] = np.nan
    with pytest.raises(ControllerParameterError, match=r"O\[a\] = nan \(not finite\)"):
        c.make_instance(bad)
    with pytest.raises(ControllerParameterError, match="unknown parameter 'Z'"):
        c.parameters({"Z": 1.0})
    with pytest.raises(ControllerParameterError, match="no value for"):
        c.layout.to_vector({"f": 1.0}, strict=True)
    pop = np.tile(good, (3, 1))
    pop[2, 0] = 10.0
    with pytest.raises(ControllerParameterError, match="row 2.*f = 10"):
        c.simulate(pop, 10)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0, 1), min_size=7, max_size=7))
def test_round_trip_property(u):
    c = SinusoidalController(["a", "b"])
    lo, hi = c.layout.bounds()
    v = lo + (hi - lo) * np.array(u)
    np.testing.assert_array_equal(c.layout.to_vector(c.layout.to_dict(v)), v)
    assert np.all(c.layout.clip(v + 10) <= hi)


def test_periodic_bound_names_units():
    c = SinusoidalController(1)
    spec = c.layout.specs[c.layout.index("phi[0]")]
    assert spec.unit == "rad" and spec.upper == pytest.approx(2 * math.pi)


KINDS = ["sinusoidal", "ffc", "tfc", "neural", "invsin", "cpg", "waveform", "walking"]


@pytest.mark.parametrize("kind", KINDS)
def test_every_controller_rejects_bad_parameters(controllers, kind):
    """Out of bounds, wrong length, NaN: a ControllerParameterError naming value and source."""
    c = controllers[kind]
    good = c.layout.defaults()
    owner = type(c).__name__
    lo, hi = c.layout.bounds()
    k = len(good) - 1  # the last parameter (a per-module one where there are any)
    name = c.layout.names[k]
    bad = good.copy()
    bad[k] = hi[k] + 1.0
    with pytest.raises(ControllerParameterError, match=rf"{owner}.*{re.escape(name)} = .*outside"):
        c.prepare(bad)
    bad[k] = lo[k] - 1.0
    with pytest.raises(ControllerParameterError, match=re.escape(name)):
        c.layout.validate(bad)
    with pytest.raises(
        ControllerParameterError, match=rf"length {len(good)}.*\({len(good) + 1},\)"
    ):
        c.prepare(np.append(good, 0.0))
    bad = good.copy()
    bad[0] = np.nan
    with pytest.raises(ControllerParameterError, match=rf"{re.escape(c.layout.names[0])} = nan"):
        c.prepare(bad)
    pop = np.tile(good, (4, 1))
    pop[3, k] = np.inf
    with pytest.raises(ControllerParameterError, match=rf"row 3.*{re.escape(name)}"):
        c.simulate(pop, 10)
