"""Thesis section 5.1.3: Kalman filtering of noisy potentiometer positions (sinusoidal model).

A servo follows theta = 40 sin(2 pi 0.5 t) + 90 deg; its readings carry the thesis's position-
dependent noise. The readings are converted with a calibration fitted on synthetic sweeps, then
filtered with the sinusoidal (harmonic-oscillator) model, a constant-velocity and a constant-
acceleration model, each with noise tuned by maximum innovation likelihood and R(position) from
the calibration's noise model. A deliberately wrong filter (R ten times too small) shows the NIS
leaving its chi-square band. Writes ``kalman.png``, ``filtered.csv`` and ``kalman_summary.json``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_json

from identification.calibration import CalibrationConfig, fit_calibration
from identification.io import SineMotion, synthesize_sweeps, synthesize_trace, write_table_csv
from identification.kalman import TraceFilterConfig, filter_trace, nis_test, run_filter
from identification.plots import plot_filter


def _rmse(a, b) -> float:
    return float(np.sqrt(np.mean((np.asarray(a) - np.asarray(b)) ** 2)))


def run(out_dir: Path, short: bool = False, seed: int = 2) -> dict:
    """Calibrate, filter with three models, write PNG + CSV + JSON; return the summary."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    calibration = fit_calibration(synthesize_sweeps(seed=seed), CalibrationConfig(method="forward"))
    motion = SineMotion(amplitude_deg=40.0, frequency_hz=0.5, offset_deg=90.0)
    trace = synthesize_trace(motion, duration_s=6.0 if short else 20.0, dt_s=0.02, seed=seed + 1)
    summary: dict = {"raw_rmse_deg": None, "models": {}}
    results = {}
    for name, qc in (
        ("sinusoidal", 1.0),
        ("constant_velocity", 1e3),
        ("constant_acceleration", 1e5),
    ):
        result = filter_trace(trace, calibration, TraceFilterConfig(model=name, qc=qc))
        results[name] = result
        summary["models"][name] = {
            "filtered_rmse_deg": _rmse(result.filtered.position, trace.angle_deg),
            "smoothed_rmse_deg": _rmse(result.smoothed.position, trace.angle_deg),
            "qc": result.model.qc,
            "r_scale": result.r_scale,
            "mean_nis": result.nis.mean,
            "nis_band": [result.nis.lower, result.nis.upper],
            "nis_consistent": result.nis.consistent,
        }
    best = results["sinusoidal"]
    summary["raw_rmse_deg"] = _rmse(best.raw_angle_deg, trace.angle_deg)
    summary["frequency_estimate_hz"] = best.frequency_hz
    wrong = run_filter(
        best.model,
        best.raw_angle_deg,
        lambda p: 0.1 * best.r_scale * calibration.measurement_variance_deg2(p),
    )
    wrong_nis = nis_test(wrong.nis, burn_in=10)
    summary["wrong_r_mean_nis"] = wrong_nis.mean
    summary["wrong_r_nis_consistent"] = wrong_nis.consistent
    plot_filter(best, out_dir / "kalman.png", truth_deg=trace.angle_deg)
    write_table_csv(
        out_dir / "filtered.csv",
        {
            "time_s": trace.time_s,
            "true_angle_deg": trace.angle_deg,
            "raw_angle_deg": best.raw_angle_deg,
            "filtered_angle_deg": best.filtered.position,
            "smoothed_angle_deg": best.smoothed.position,
            "nis": best.filtered.nis,
        },
    )
    save_json(out_dir / "kalman_summary.json", summary)
    return summary


def main() -> None:
    cli(run, __doc__.splitlines()[0])


if __name__ == "__main__":
    main()
