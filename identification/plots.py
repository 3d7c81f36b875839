"""Figures of calibrations (thesis Figs. 5.5-5.7) and filtered traces (matplotlib, no pyplot)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import ArrayLike

from identification.calibration.fit import calibration_residuals
from identification.calibration.model import Calibration
from identification.io.sweeps import SweepData
from identification.kalman.consistency import chi2_quantile
from identification.kalman.trace_filter import TraceFilterResult
from identification.noise.potentiometer import residual_sd_by_position
from loco_io import save_figure


def plot_calibration(data: SweepData, calibration: Calibration, path: str | Path) -> Path:
    """Write a PNG: angle over reading with the fit, and the reading SD over the angle.

    Parameters
    ----------
    data : SweepData
        The sweeps.
    calibration : Calibration
        The fitted calibration.
    path : str or Path
        Destination ``.png``.

    Returns
    -------
    Path
        The written file.
    """
    fig = Figure(figsize=(11, 4.2), layout="constrained")
    ax_fit, ax_sd = fig.subplots(1, 2)
    for servo in data.servos:
        sel = data.servo == servo
        ax_fit.plot(data.reading[sel], data.angle_deg[sel], ".", ms=2, alpha=0.4, label=servo)
    for mapping in calibration.maps.values():
        grid = np.linspace(mapping.reading_min, mapping.reading_max, 400)
        ax_fit.plot(grid, mapping.reading_to_angle(grid), "k-", lw=1.2)
    ax_fit.set(
        xlabel="potentiometer reading (counts)",
        ylabel="servo angle (deg)",
        title=f"degree-{calibration.degree} fit, test RMSE {calibration.test_rmse_deg:.2f} deg",
    )
    ax_fit.legend(title="servo", fontsize=7, markerscale=4)
    res = calibration_residuals(data, calibration).reading_residual
    centers, sd, _ = residual_sd_by_position(data.angle_deg, res, width=5.0)
    ax_sd.plot(centers, sd, "o", ms=3, label="residual SD per 5 deg bin")
    grid = np.linspace(data.angle_deg.min(), data.angle_deg.max(), 200)
    ax_sd.plot(grid, calibration.reading_sd(grid), "r-", label=f"{calibration.noise.kind} model")
    ax_sd.set(xlabel="servo angle (deg)", ylabel="reading SD (counts)", title="noise model")
    ax_sd.legend(fontsize=8)
    return save_figure(fig, path, format="png", dpi=110)


def plot_filter(
    result: TraceFilterResult, path: str | Path, truth_deg: ArrayLike | None = None
) -> Path:
    """Write a PNG: raw, filtered and smoothed angles, and the NIS with its chi-square band.

    Parameters
    ----------
    result : TraceFilterResult
        Output of :func:`filter_trace`.
    path : str or Path
        Destination ``.png``.
    truth_deg : array_like, optional
        Reference angle (deg) to draw.

    Returns
    -------
    Path
        The written file.
    """
    fig = Figure(figsize=(10, 6), layout="constrained")
    ax_pos, ax_nis = fig.subplots(2, 1, sharex=True)
    t = result.time_s
    ax_pos.plot(t, result.raw_angle_deg, ".", ms=2, color="0.6", label="raw (calibrated)")
    if truth_deg is not None:
        ax_pos.plot(t, truth_deg, "k-", lw=1, label="reference")
    ax_pos.plot(t, result.filtered.position, "C0-", lw=1.2, label="Kalman filter")
    ax_pos.plot(t, result.smoothed.position, "C3--", lw=1, label="RTS smoother")
    ax_pos.set(ylabel="angle (deg)", title=f"{result.model.name} model, qc {result.model.qc:.3g}")
    ax_pos.legend(fontsize=8, ncol=4)
    ax_nis.semilogy(t, result.filtered.nis, ".", ms=2, label="NIS")
    nis = result.nis
    ax_nis.axhline(nis.mean, color="C0", label=f"mean NIS {nis.mean:.3f}")
    ax_nis.axhspan(nis.lower, nis.upper, color="C2", alpha=0.3, label="95 % band of the mean")
    single = chi2_quantile(np.array([nis.alpha / 2, 1 - nis.alpha / 2]), nis.dof)
    for value in single:
        ax_nis.axhline(value, color="0.3", ls=":", lw=1)
    ax_nis.plot([], [], color="0.3", ls=":", label="95 % band of one sample")
    ax_nis.set(
        xlabel="time (s)", ylabel="NIS", title="consistent" if nis.consistent else "NOT consistent"
    )
    ax_nis.legend(fontsize=8)
    return save_figure(fig, path, format="png", dpi=110)
