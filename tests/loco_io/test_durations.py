import argparse
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from loco_io import ACCEPTED_FORMS, UNITS, DurationError, duration_argument, parse_duration


@pytest.mark.parametrize(
    "text, seconds",
    [("50ms", 0.05), ("0.05s", 0.05), ("2min", 120.0), ("250us", 250e-6), ("1h", 3600.0),
     (" 10 ms ", 0.01), ("1e-3s", 1e-3), ("+5s", 5.0), ("-0s", 0.0), (3, 3.0), (0.2, 0.2)],
)
def test_accepted(text, seconds):
    assert parse_duration(text) == pytest.approx(seconds, rel=1e-12)


@pytest.mark.parametrize("text", ["50", "5 sec", "ms", "1.2.3s", "", "50mss", "inf s", "nan s"])
def test_malformed_names_option_and_lists_forms(text):
    with pytest.raises(DurationError, match="--delay") as info:
        parse_duration(text, "--delay")
    assert ACCEPTED_FORMS in str(info.value)


def test_negative_says_negative():
    with pytest.raises(DurationError, match="cannot be negative, got '-5ms'"):
        parse_duration("-5ms", "--delay")
    with pytest.raises(DurationError, match=">= 0"):
        parse_duration(-1.0)
    with pytest.raises(DurationError, match="finite"):
        parse_duration(math.inf)
    with pytest.raises(DurationError, match="boolean"):
        parse_duration(True)


def test_underflow_is_refused_not_zero():
    with pytest.raises(DurationError, match="too small"):
        parse_duration("1e-400s")
    assert parse_duration("0e-400s") == 0.0


@given(
    st.one_of(st.just(0.0), st.floats(min_value=1e-290, max_value=1e9)),
    st.sampled_from(sorted(UNITS)),
)
def test_round_trip_of_any_written_value(value, unit):
    text = f"{value!r}{unit}"
    assert parse_duration(text) == pytest.approx(value * UNITS[unit], rel=1e-12)


def test_argparse_type_reports_the_option(capsys):
    ap = argparse.ArgumentParser(prog="p")
    ap.add_argument("--duration", type=duration_argument())
    assert ap.parse_args(["--duration", "250ms"]).duration == pytest.approx(0.25)
    with pytest.raises(SystemExit) as info:
        ap.parse_args(["--duration", "60"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "--duration" in err and "'60'" in err and "50ms" in err
