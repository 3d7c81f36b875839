"""The identification examples run in short mode and write what they promise."""

import json

import pytest


def test_calibration_example(tmp_path, load_example):
    s = load_example("30_identification_calibration.py").run(tmp_path, short=True)
    for name in ("sweeps.csv", "calibration.json", "calibration.png", "noise_by_angle.csv"):
        assert (tmp_path / name).stat().st_size > 500
    assert json.loads((tmp_path / "calibration_summary.json").read_text())["degree"] == 4
    assert s["test_cost"] < 0.004 and s["breusch_pagan_p"] < 1e-6
    assert s["noise_sd_counts_at_0_deg"] < s["noise_sd_counts_at_180_deg"]
    assert s["max_curve_error_forward_deg"] < s["max_curve_error_direct_deg"]


def test_kalman_example(tmp_path, load_example):
    s = load_example("31_identification_kalman.py").run(tmp_path, short=True)
    assert (tmp_path / "kalman.png").stat().st_size > 10_000
    assert (tmp_path / "filtered.csv").is_file()
    sin = s["models"]["sinusoidal"]
    assert sin["filtered_rmse_deg"] < 0.5 * s["raw_rmse_deg"]
    assert sin["filtered_rmse_deg"] < s["models"]["constant_velocity"]["filtered_rmse_deg"]
    assert sin["nis_consistent"] and not s["wrong_r_nis_consistent"]
    assert s["frequency_estimate_hz"] == pytest.approx(0.5, rel=0.01)


def test_dynamics_example(tmp_path, load_example):
    s = load_example("32_identification_servo_dynamics.py").run(tmp_path, short=True)
    for name in ("servo_fit.png", "cpg_amplitude.png", "cpg_step.csv", "dynamics_summary.json"):
        assert (tmp_path / name).is_file()
    assert s["servo"]["fitted"]["wn"] == pytest.approx(30.0, rel=0.05)
    cpg = s["cpg_amplitude"]["a=20"]
    assert cpg["settling_time_s"] == pytest.approx(cpg["settling_time_analytic_s"], abs=1e-3)
    assert sum(cpg["poles"], []) == pytest.approx([-10.0, 0.0, -10.0, 0.0], abs=1e-6)
