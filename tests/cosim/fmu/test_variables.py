"""The FMI type table and value checks of cosim.fmu.variables (no FMU needed)."""

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cosim import FmuError, Port
from cosim.fmu import FMI_TYPES
from cosim.fmu.variables import check_value, start_values

INTS = {k: t for k, t in FMI_TYPES["3"].items() if "Int" in k}


def _var(name, type_, start=None, items=None):
    dt = SimpleNamespace(items=items) if items else None
    return SimpleNamespace(name=name, type=type_, start=start, declaredType=dt)


def test_every_fmi_type_has_a_port_dtype():
    for version, table in FMI_TYPES.items():
        for name, t in table.items():
            assert Port("p", 2, dtype=t.dtype).zeros().shape == (2,), (version, name)
    assert set(FMI_TYPES["2"]) == {"Real", "Integer", "Boolean", "String", "Enumeration"}
    assert "Clock" not in FMI_TYPES["3"] and len(FMI_TYPES["3"]) == 14


@settings(max_examples=60, deadline=None)
@given(st.sampled_from(sorted(INTS)), st.integers(-(2**65), 2**65))
def test_integer_values_are_checked_against_their_type_range(name, x):
    t = INTS[name]
    v = _var("q", name)
    if t.lo <= x <= t.hi:
        assert check_value("F", v, t, x, 1) == [x]
        # the port's numpy dtype holds it exactly
        arr = Port("p", dtype=t.dtype).zeros()
        arr[0] = x
        assert int(arr[0]) == x
    else:
        with pytest.raises(FmuError, match=rf"variable 'q' \({name}\) needs an integer in"):
            check_value("F", v, t, x, 1)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(allow_nan=False, allow_infinity=False, width=64), min_size=1, max_size=6))
def test_float_array_start_values_round_trip(values):
    t = FMI_TYPES["3"]["Float64"]
    v = _var("a", "Float64", " ".join(repr(x) for x in values))
    assert start_values(v, t, len(values)) == values
    assert check_value("F", v, t, values, len(values)) == values
    with pytest.raises(FmuError, match=rf"'a' \(Float64, {len(values) + 1} values\) needs"):
        check_value("F", v, t, values, len(values) + 1)


@pytest.mark.parametrize(
    ("type_", "value", "match"),
    [
        ("Float64", float("nan"), "needs a finite number"),
        ("Float64", True, "needs a number"),
        ("Boolean", "yes", "needs true/false"),
        ("Binary", "666f", "needs bytes"),
        ("String", b"x", "needs a string"),
        ("Int32", 1.5, "needs an integer"),
        ("Int32", np.int64(2**40), "needs an integer in"),
    ],
)
def test_bad_values_name_the_variable_and_its_type(type_, value, match):
    with pytest.raises(FmuError, match=rf"FMU F: variable 'q' \({type_}\) {match}"):
        check_value("F", _var("q", type_), FMI_TYPES["3"][type_], value, 1)


def test_enumeration_items_and_start_values():
    items = [SimpleNamespace(name="low", value="1"), SimpleNamespace(name="high", value="3")]
    t = FMI_TYPES["3"]["Enumeration"]
    v = _var("e", "Enumeration", "3", items)
    assert check_value("F", v, t, 3, 1) == [3] and start_values(v, t, 1) == [3]
    with pytest.raises(FmuError, match=r"needs one of the items 1 \(low\), 3 \(high\), got 2"):
        check_value("F", v, t, 2, 1)
    b = FMI_TYPES["3"]["Binary"]
    assert start_values(_var("b", "Binary", "666f6f"), b, 1) == [b"foo"]
    assert start_values(_var("s", "String", None), FMI_TYPES["3"]["String"], 2) == ["", ""]
    assert start_values(_var("f", "Boolean", "true"), FMI_TYPES["2"]["Boolean"], 1) == [True]
