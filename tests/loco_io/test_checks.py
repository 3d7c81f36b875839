import argparse
import os

import pytest
from hypothesis import given
from hypothesis import strategies as st

from loco_io import (
    OutputPathError,
    ResourceLimitError,
    accept_negative_values,
    available_memory_bytes,
    check_memory,
    check_output_file,
    duration_argument,
    integer_argument,
    number_argument,
)


def test_output_file_checks(tmp_path):
    (tmp_path / "file").write_text("x")
    (tmp_path / "dir").mkdir()
    assert check_output_file(tmp_path / "new.json") == tmp_path / "new.json"
    assert check_output_file(tmp_path / "file")  # replaced later: fine
    cases = [
        (tmp_path / "dir", "is a folder"),
        (tmp_path / "missing" / "x.json", "does not exist"),
        (tmp_path / "file" / "x.json", "is a file, not a folder"),
    ]
    for path, needle in cases:
        with pytest.raises(OutputPathError, match=needle) as info:
            check_output_file(path, "-o/--output")
        assert str(info.value).startswith("-o/--output: ") and "\n" not in str(info.value)


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write anywhere")
def test_read_only_folder_is_refused(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    with pytest.raises(OutputPathError, match="cannot write"):
        check_output_file(ro / "x.json")


def test_memory_limit_names_both_figures():
    avail = available_memory_bytes()
    assert avail is not None and avail > 0
    check_memory(1024, "a tiny run")
    with pytest.raises(ResourceLimitError, match=r"--duration 1e9s would need about .* TiB"):
        check_memory(2.0**42 + avail, "--duration 1e9s")


def _parser():
    ap = accept_negative_values(argparse.ArgumentParser(prog="p"))
    ap.add_argument("--seed", type=integer_argument(0))
    ap.add_argument("--gain", type=number_argument(0.0, 1.0, exclusive_maximum=True))
    ap.add_argument("--offset", type=number_argument())
    ap.add_argument("--delay", type=duration_argument())
    return ap


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--seed", "-1"], "argument --seed: expected an integer >= 0, got '-1'"),
        (["--seed", "1.5"], "expected an integer >= 0, got '1.5'"),
        (["--gain", "nan"], "expected a finite number >= 0 and < 1, got 'nan'"),
        (["--gain", "1"], "got '1'"),
        (["--offset", "inf"], "expected a finite number, got 'inf'"),
        (["--delay", "-5ms"], "argument --delay: a duration cannot be negative, got '-5ms'"),
        (["--delay", "5"], "cannot read '5' as a duration"),
    ],
)
def test_argument_errors_name_option_and_value(argv, needle, capsys):
    with pytest.raises(SystemExit) as info:
        _parser().parse_args(argv)
    assert info.value.code == 2
    assert needle in capsys.readouterr().err


def test_negative_values_are_values():
    args = _parser().parse_args(["--offset", "-2.5", "--delay", "0ms", "--seed", "3"])
    assert (args.offset, args.delay, args.seed) == (-2.5, 0.0, 3)


@given(st.integers(min_value=-(10**6), max_value=10**6))
def test_integer_argument_matches_int(value):
    parse = integer_argument(0)
    if value >= 0:
        assert parse(str(value)) == value
    else:
        with pytest.raises(argparse.ArgumentTypeError):
            parse(str(value))
