"""Thesis section 5.1.2: potentiometer -> angle regression and the position-dependent noise.

Six synthetic servos are swept 0 -> 180 -> 0 deg at 1 deg (thesis-like statistics: readings
~69 at 0 deg and ~206 at 180 deg, SD 1.96 -> 5.09 counts, extra variance near the end). The
sweeps go through the CSV format, then a degree-4 polynomial is fitted on an 80/20 split as in
the thesis ("direct": angle regressed on the reading), and again with the less biased
"forward" fit and with the degree chosen by cross-validation. Writes ``sweeps.csv``,
``calibration.json``, ``calibration.png`` (Figs. 5.5-5.7), ``noise_by_angle.csv`` and
``calibration_summary.json``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _common import cli, save_json

from identification.calibration import CalibrationConfig, calibration_residuals, fit_calibration
from identification.io import (
    SynthSweepConfig,
    read_sweeps_csv,
    synthesize_sweeps,
    write_sweeps_csv,
    write_table_csv,
)
from identification.noise import residual_sd_by_position
from identification.plots import plot_calibration


def _curve_error(calibration, truth: SynthSweepConfig) -> float:
    angles = np.linspace(truth.angle_min_deg, truth.angle_max_deg, 181)
    return float(np.max(np.abs(calibration.reading_to_angle(truth.mean_reading(angles)) - angles)))


def run(out_dir: Path, short: bool = False, seed: int = 1) -> dict:
    """Generate, fit, write CSV + JSON + PNG; return the summary."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    truth = SynthSweepConfig(sweeps_per_servo=1 if short else 3)
    sweeps_csv = write_sweeps_csv(synthesize_sweeps(truth, seed=seed), out_dir / "sweeps.csv")
    data = read_sweeps_csv(sweeps_csv)
    thesis = fit_calibration(data, CalibrationConfig(), source=str(sweeps_csv))
    forward = fit_calibration(data, CalibrationConfig(method="forward"))
    auto = fit_calibration(
        data, CalibrationConfig(degree=None, candidate_degrees=(1, 2, 3, 4, 5, 6))
    )
    thesis.save(out_dir / "calibration.json")
    plot_calibration(data, thesis, out_dir / "calibration.png")
    res = calibration_residuals(data, thesis).reading_residual
    centers, sd, counts = residual_sd_by_position(data.angle_deg, res, width=5.0)
    write_table_csv(
        out_dir / "noise_by_angle.csv",
        {
            "angle_deg": centers,
            "residual_sd_counts": sd,
            "model_sd_counts": np.asarray(thesis.reading_sd(centers)),
            "true_sd_counts": truth.reading_sd(centers),
            "samples": counts,
        },
    )
    het = thesis.heteroscedasticity
    summary = {
        "samples": len(data),
        "servos": len(data.servos),
        "degree": thesis.degree,
        "train_rmse_deg": thesis.train_rmse_deg,
        "test_rmse_deg": thesis.test_rmse_deg,
        "train_cost": thesis.train_cost,
        "test_cost": thesis.test_cost,
        "weights_unscaled": thesis.maps["pooled"].unscaled_coefficients,
        "noise_sd_counts_at_0_deg": float(thesis.reading_sd(0.0)),
        "noise_sd_counts_at_180_deg": float(thesis.reading_sd(180.0)),
        "breusch_pagan_p": het.p_value,
        "max_curve_error_direct_deg": _curve_error(thesis, truth),
        "max_curve_error_forward_deg": _curve_error(forward, truth),
        "cv_degree": auto.degree,
        # non-monotonic candidates score inf; written as null
        "cv_rmse_deg": {
            str(d): (e if np.isfinite(e) else None)
            for d, e in zip(
                auto.degree_selection.degrees, auto.degree_selection.cv_rmse_deg, strict=True
            )
        },
    }
    save_json(out_dir / "calibration_summary.json", summary)
    return summary


def main() -> None:
    cli(run, __doc__.splitlines()[0])


if __name__ == "__main__":
    main()
