import json

import numpy as np
import pytest

from identification import CalibrationFileError, CalibrationRangeError, IdentificationError
from identification.calibration import Calibration, CalibrationConfig, fit_calibration


def test_json_round_trip(tmp_path, sweeps):
    cal = fit_calibration(
        sweeps, CalibrationConfig(degree=None, per_servo=True, hysteresis=True), source="x.csv"
    )
    path = cal.save(tmp_path / "cal.json")
    data = json.loads(path.read_text())
    for key in ("train_rmse_deg", "test_rmse_deg", "degree", "split_seed", "noise_model"):
        assert key in data
    back = Calibration.load(path)
    assert back.to_dict() == cal.to_dict()
    readings = np.linspace(60.0, 215.0, 31)
    for servo in cal.servos:
        for direction in ("up", "down", None):
            np.testing.assert_array_equal(
                back.reading_to_angle(readings, servo, direction),
                cal.reading_to_angle(readings, servo, direction),
            )
    assert back.noise == cal.noise and back.source == "x.csv"


def test_scalars_arrays_and_inverse(calibration):
    angle = calibration.reading_to_angle(140.0)
    assert isinstance(angle, float)
    assert calibration.angle_to_reading(angle) == pytest.approx(140.0, abs=1e-8)
    grid = np.linspace(0.0, 180.0, 19)
    np.testing.assert_allclose(
        calibration.reading_to_angle(calibration.angle_to_reading(grid)), grid, atol=1e-8
    )


def test_nan_in_nan_out(calibration):
    out = calibration.angle_to_reading(np.array([90.0, np.nan]))
    assert np.isfinite(out[0]) and np.isnan(out[1])
    assert np.isnan(calibration.reading_to_angle(np.nan))


def test_measurement_sd_matches_finite_difference(calibration):
    angle = np.array([10.0, 90.0, 170.0])
    reading = calibration.angle_to_reading(angle)
    h = 1e-4
    slope = (
        calibration.reading_to_angle(reading + h) - calibration.reading_to_angle(reading - h)
    ) / (2 * h)
    expected = calibration.noise.sd(angle) * np.abs(slope)
    np.testing.assert_allclose(calibration.measurement_sd_deg(angle), expected, rtol=1e-6)
    np.testing.assert_allclose(calibration.measurement_variance_deg2(angle), expected**2, rtol=1e-6)


def test_servo_lookup_errors(sweeps):
    cal = fit_calibration(sweeps, CalibrationConfig(per_servo=True))
    with pytest.raises(IdentificationError, match="per-servo"):
        cal.reading_to_angle(100.0)
    with pytest.raises(IdentificationError, match="'9'"):
        cal.reading_to_angle(100.0, servo=9)
    assert cal.reading_to_angle(100.0, servo=0) == cal.reading_to_angle(100.0, servo="0")


def test_bad_json_files(tmp_path, calibration):
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    with pytest.raises(CalibrationFileError, match="invalid JSON") as info:
        Calibration.load(bad)
    assert str(bad) in str(info.value)
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"format": "something else"}))
    with pytest.raises(CalibrationFileError, match="not a calibration file"):
        Calibration.load(other)
    data = calibration.to_dict()
    del data["noise_model"]
    broken = tmp_path / "broken.json"
    broken.write_text(json.dumps(data))
    with pytest.raises(CalibrationFileError) as info:
        Calibration.load(broken)
    assert info.value.column == "noise_model"
    with pytest.raises(CalibrationFileError, match="not found"):
        Calibration.load(tmp_path / "missing.json")


def test_range_checks_without_extrapolation(calibration):
    mapping = calibration.map_for()
    inside = 0.5 * (mapping.reading_min + mapping.reading_max)
    assert calibration.reading_to_angle(inside, extrapolate=False) == calibration.reading_to_angle(
        inside
    )
    with pytest.raises(CalibrationRangeError, match="outside the calibrated range") as info:
        calibration.reading_to_angle([inside, mapping.reading_max + 5.0], extrapolate=False)
    assert f"{mapping.reading_max + 5.0:.6g}" in str(info.value)
    with pytest.raises(CalibrationRangeError, match="angle"):
        calibration.angle_to_reading(400.0, extrapolate=False)
    # with extrapolation the map continues linearly and stays invertible
    far = calibration.angle_to_reading(400.0)
    assert calibration.reading_to_angle(far) == pytest.approx(400.0, abs=1e-8)


def test_simulate_readings_follow_the_noise_model(calibration):
    rng = np.random.default_rng(7)
    angle = np.full(20000, 120.0)
    readings = calibration.simulate_readings(angle, rng, quantize=False)
    assert readings.mean() == pytest.approx(calibration.angle_to_reading(120.0), abs=0.1)
    assert readings.std() == pytest.approx(calibration.reading_sd(120.0), rel=0.03)
    quantized = calibration.simulate_readings(angle[:10], rng)
    np.testing.assert_array_equal(quantized, np.round(quantized))
