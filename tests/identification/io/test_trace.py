import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from identification import CalibrationFileError, IdentificationError
from identification.io import (
    SineMotion,
    TraceData,
    read_trace_csv,
    synthesize_trace,
    write_trace_csv,
)
from identification.kalman import TraceFilterConfig, filter_trace


def test_trace_round_trip(tmp_path):
    trace = synthesize_trace(duration_s=1.0, seed=3)
    back = read_trace_csv(write_trace_csv(trace, tmp_path / "t.csv"))
    np.testing.assert_allclose(back.time_s, trace.time_s)
    np.testing.assert_allclose(back.reading, trace.reading)
    np.testing.assert_allclose(back.angle_deg, trace.angle_deg, rtol=1e-8)
    assert list(back.servo) == list(trace.servo)


@pytest.mark.parametrize(
    ("text", "row", "column"),
    [
        ("time_s\n0\n", 1, "reading"),
        ("time_s,reading\n0,70\n0.1,x\n", 3, "reading"),
        ("time_s,reading\n0,70\n0,71\n", 3, "time_s"),
        ("time_s,reading\n0.1,70\n0.0,71\n", 3, "time_s"),
        ("time_s,reading\n0,inf\n", 2, "reading"),
    ],
)
def test_bad_trace_files(tmp_path, text, row, column):
    path = tmp_path / "t.csv"
    path.write_text(text)
    with pytest.raises(CalibrationFileError) as info:
        read_trace_csv(path)
    assert (info.value.row, info.value.column) == (row, column)
    assert str(path) in str(info.value)


def test_filter_trace_on_synthetic_data(calibration):
    trace = synthesize_trace(duration_s=6.0, seed=4)
    result = filter_trace(trace, calibration)
    assert result.frequency_hz == pytest.approx(0.5, rel=0.01)
    raw = np.sqrt(np.mean((result.raw_angle_deg - trace.angle_deg) ** 2))
    filt = np.sqrt(np.mean((result.filtered.position - trace.angle_deg) ** 2))
    smooth = np.sqrt(np.mean((result.smoothed.position - trace.angle_deg) ** 2))
    assert filt < 0.3 * raw and smooth < filt
    assert result.nis.consistent
    assert 0.5 < result.r_scale < 2.0  # the calibration's noise model fits the trace


def test_offset_model_estimates_an_unknown_offset(calibration):
    trace = synthesize_trace(SineMotion(30.0, 0.5, 0.0, 60.0), duration_s=8.0, seed=6)
    result = filter_trace(trace, calibration, TraceFilterConfig(model="sinusoidal_offset"))
    assert result.filtered.x_post[-1, 2] == pytest.approx(60.0, abs=2.0)
    raw = np.sqrt(np.mean((result.raw_angle_deg - trace.angle_deg) ** 2))
    filt = np.sqrt(np.mean((result.filtered.position[100:] - trace.angle_deg[100:]) ** 2))
    assert filt < 0.35 * raw
    assert result.nis.consistent


def test_filter_trace_rejects_bad_input(calibration):
    trace = synthesize_trace(duration_s=2.0, seed=4)
    t = trace.time_s.copy()
    t[10:] += 0.5
    with pytest.raises(IdentificationError, match="sample period"):
        filter_trace(TraceData(t, trace.reading), calibration)
    mixed = TraceData(trace.time_s, trace.reading, np.array(["0", "1"] * 50))
    with pytest.raises(IdentificationError, match="mixes servos"):
        filter_trace(mixed, calibration, TraceFilterConfig(tune=False))
    with pytest.raises(IdentificationError):
        TraceFilterConfig(model="unknown")


@settings(max_examples=100, deadline=None)
@given(rows=st.lists(st.lists(st.text(max_size=5), min_size=0, max_size=3), max_size=6))
def test_trace_parser_raises_only_calibration_file_errors(tmp_path_factory, rows):
    text = "time_s,reading\n" + "\n".join(",".join(r) for r in rows) + "\n"
    path = tmp_path_factory.mktemp("fuzz") / "t.csv"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        trace = read_trace_csv(path)
    except CalibrationFileError as err:
        assert str(path) in str(err)
    else:
        assert np.all(np.diff(trace.time_s) > 0)
