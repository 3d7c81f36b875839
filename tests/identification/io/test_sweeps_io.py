import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from identification import CalibrationFileError, IdentificationError
from identification.io import SweepData, read_sweeps_csv, write_sweeps_csv

HEADER = "servo,direction,angle_deg,reading,time_s\n"


def write(tmp_path, text, name="sweeps.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_round_trip(tmp_path, sweeps):
    path = write_sweeps_csv(sweeps, tmp_path / "s.csv")
    back = read_sweeps_csv(path)
    assert back.servos == sweeps.servos
    np.testing.assert_array_equal(back.direction, sweeps.direction)
    np.testing.assert_allclose(back.angle_deg, sweeps.angle_deg)
    np.testing.assert_allclose(back.reading, sweeps.reading)
    np.testing.assert_allclose(back.time_s, sweeps.time_s, atol=1e-6)


def test_extra_columns_comments_and_order(tmp_path):
    text = (
        "# comment line\n"
        "reading,time_s,note,servo,angle_deg,direction\n"
        "70,0.0,x,a,0,up\n"
        "# another\n"
        "71,0.1,y,a,1,up\n"
        "72,0.2,z,a,1,down\n"
    )
    data = read_sweeps_csv(write(tmp_path, text))
    assert list(data.servo) == ["a", "a", "a"]
    np.testing.assert_allclose(data.reading, [70, 71, 72])
    np.testing.assert_allclose(data.direction_sign, [1, 1, -1])


@pytest.mark.parametrize(
    ("body", "row", "column", "fragment"),
    [
        ("0,up,0,abc,0.0\n", 2, "reading", "expected a number"),
        ("0,up,0,70,0.0\n0,up,1,nan,0.1\n", 3, "reading", "not finite"),
        ("0,up,0,70,0.0\n0,up,5,75,0.1\n0,up,3,73,0.2\n", 4, "angle_deg", "out of order"),
        ("0,down,5,70,0.0\n0,down,6,75,0.1\n", 3, "angle_deg", "out of order"),
        ("0,up,0,70,0.0\n0,up,0,71,0.1\n", 3, "angle_deg", "duplicate angle"),
        ("0,sideways,0,70,0.0\n", 2, "direction", "'up' or 'down'"),
        ("0,up,0,70\n", 2, "time_s", "cells"),
        ("0,up,,70,0.0\n", 2, "angle_deg", "expected a number"),
    ],
)
def test_malformed_rows_name_file_row_column(tmp_path, body, row, column, fragment):
    path = write(tmp_path, HEADER + body)
    with pytest.raises(CalibrationFileError) as info:
        read_sweeps_csv(path)
    err = info.value
    assert (err.row, err.column) == (row, column)
    message = str(err)
    assert str(path) in message and f"row {row}" in message and repr(column) in message
    assert fragment in message


def test_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.csv"
    path.write_bytes(("\ufeff" + HEADER + "0,up,0,70,0\n").encode("utf-8"))
    assert read_sweeps_csv(path).reading.tolist() == [70.0]


def test_row_numbers_count_comment_lines(tmp_path):
    path = write(tmp_path, "# c\n" + HEADER + "# c\n0,up,0,x,0\n")
    with pytest.raises(CalibrationFileError) as info:
        read_sweeps_csv(path)
    assert info.value.row == 4


def test_missing_column(tmp_path):
    path = write(tmp_path, "servo,direction,angle_deg,time_s\n0,up,0,0\n")
    with pytest.raises(CalibrationFileError, match="missing column") as info:
        read_sweeps_csv(path)
    assert info.value.column == "reading" and info.value.row == 1
    assert str(path) in str(info.value)


def test_empty_missing_and_headless(tmp_path):
    with pytest.raises(CalibrationFileError, match="not found"):
        read_sweeps_csv(tmp_path / "nope.csv")
    with pytest.raises(CalibrationFileError, match="empty"):
        read_sweeps_csv(write(tmp_path, ""))
    with pytest.raises(CalibrationFileError, match="no data rows"):
        read_sweeps_csv(write(tmp_path, HEADER))


def test_sweep_column_separates_repeated_up_sweeps(tmp_path):
    body = "0,up,0,70,0,1\n0,up,1,71,1,1\n0,up,0,70,2,2\n0,up,1,71,3,2\n"
    data = read_sweeps_csv(write(tmp_path, HEADER.strip() + ",sweep\n" + body))
    assert len(data) == 4
    with pytest.raises(CalibrationFileError, match="out of order"):
        read_sweeps_csv(write(tmp_path, HEADER + body.replace(",1\n", "\n").replace(",2\n", "\n")))


def test_errors_share_the_base_class():
    assert issubclass(CalibrationFileError, IdentificationError)
    with pytest.raises(IdentificationError):
        SweepData(
            servo=np.array(["0"]),
            direction=np.array(["left"]),
            angle_deg=np.zeros(1),
            reading=np.zeros(1),
            time_s=np.zeros(1),
        )


finite = st.floats(-1e4, 1e4, allow_nan=False, allow_infinity=False, width=32)


@settings(max_examples=40, deadline=None)
@given(
    readings=st.lists(finite, min_size=1, max_size=30),
    servo=st.text(alphabet="abcXYZ019_-", min_size=1, max_size=6),
    up=st.booleans(),
)
def test_round_trip_property(tmp_path_factory, readings, servo, up):
    n = len(readings)
    angles = np.arange(n, dtype=float) * 0.5
    data = SweepData(
        servo=np.full(n, servo),
        direction=np.full(n, "up" if up else "down"),
        angle_deg=angles if up else angles[::-1].copy(),
        reading=np.array(readings),
        time_s=np.arange(n) * 0.01,
    )
    path = write_sweeps_csv(data, tmp_path_factory.mktemp("p") / "s.csv")
    back = read_sweeps_csv(path)
    np.testing.assert_allclose(back.reading, data.reading, rtol=1e-5, atol=1e-3)
    np.testing.assert_array_equal(back.servo, data.servo)
    assert all(math.isfinite(v) for v in back.angle_deg)


cell = st.one_of(
    st.sampled_from(["0", "1", "up", "down", "nan", "", "1e3", "-5", "x", '"q"', "inf"]),
    st.text(max_size=4),
)


@settings(max_examples=150, deadline=None)
@given(rows=st.lists(st.lists(cell, min_size=0, max_size=6), max_size=6))
def test_parser_raises_only_calibration_file_errors(tmp_path_factory, rows):
    text = HEADER + "\n".join(",".join(r) for r in rows) + "\n"
    path = tmp_path_factory.mktemp("fuzz") / "s.csv"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        data = read_sweeps_csv(path)
    except CalibrationFileError as err:
        assert str(path) in str(err)
    else:
        assert np.all(np.isfinite(data.reading)) and len(data) >= 1
