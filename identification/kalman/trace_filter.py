"""Filter a recorded potentiometer trace with a calibration: the library side of the filter CLI."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from identification.calibration.model import Calibration
from identification.errors import IdentificationError, ModelError
from identification.io.trace import TraceData
from identification.kalman.consistency import ConsistencyTest, nis_test
from identification.kalman.filter import FilterResult, SmootherResult, rts_smooth, run_filter
from identification.kalman.process_models import (
    ProcessModel,
    constant_acceleration_model,
    constant_velocity_model,
    sinusoidal_model,
    sinusoidal_offset_model,
)
from identification.kalman.tuning import TuningResult, dominant_frequency, tune_noise

MODELS = ("sinusoidal", "sinusoidal_offset", "constant_velocity", "constant_acceleration")


@dataclass(frozen=True)
class TraceFilterConfig:
    """Settings of :func:`filter_trace`.

    Parameters
    ----------
    model : {"sinusoidal", "sinusoidal_offset", "constant_velocity", "constant_acceleration"}
        Process model (``sinusoidal_offset`` estimates the offset as a state).
    frequency_hz : float or None
        Controller frequency (Hz) of the sinusoidal model; None estimates it from the trace.
    offset_deg : float or None
        Offset (deg) of the sinusoidal model; None uses the mean calibrated angle.
    qc : float
        Process noise density (deg^2/s^3, or deg^2/s^5 for constant acceleration); the start
        value when tuning.
    qc_offset : float
        Offset random-walk density of ``sinusoidal_offset`` (deg^2/s); not tuned.
    tune : bool
        Tune ``qc`` and a scale on R by maximum innovation likelihood.
    servo : str or None
        Servo id for the calibration; None uses the trace's ``servo`` column (or the pooled map).
    burn_in : int
        Samples skipped by the NIS test.
    alpha : float
        Significance level of the NIS band.
    """

    model: str = "sinusoidal"
    frequency_hz: float | None = None
    offset_deg: float | None = None
    qc: float = 1.0
    qc_offset: float = 1e-3
    tune: bool = True
    servo: str | None = None
    burn_in: int = 10
    alpha: float = 0.05

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise ModelError(f"model must be one of {MODELS}, got {self.model!r}")


@dataclass(frozen=True, eq=False)
class TraceFilterResult:
    """Output of :func:`filter_trace`.

    Attributes
    ----------
    time_s : ndarray
        Sample times (s).
    raw_angle_deg : ndarray
        Readings converted with the calibration (deg).
    filtered : FilterResult
        Kalman filter output.
    smoothed : SmootherResult
        RTS smoother output.
    nis : ConsistencyTest
        NIS chi-square test.
    model : ProcessModel
        Model used (tuned ``qc``).
    r_scale : float
        Factor applied to the calibration's measurement variance.
    tuning : TuningResult or None
        Tuning record.
    frequency_hz : float or None
        Frequency of the sinusoidal model (Hz).
    """

    time_s: NDArray[np.float64]
    raw_angle_deg: NDArray[np.float64]
    filtered: FilterResult
    smoothed: SmootherResult
    nis: ConsistencyTest
    model: ProcessModel
    r_scale: float
    tuning: TuningResult | None
    frequency_hz: float | None


def _servo_of(trace: TraceData, config: TraceFilterConfig) -> str | None:
    if config.servo is not None:
        return config.servo
    if trace.servo is None:
        return None
    ids = np.unique(trace.servo)
    if ids.size > 1:
        raise IdentificationError(
            f"the trace mixes servos {ids.tolist()}; filter one servo at a time (servo=...)"
        )
    return str(ids[0])


def filter_trace(
    trace: TraceData, calibration: Calibration, config: TraceFilterConfig | None = None
) -> TraceFilterResult:
    """Convert a trace with the calibration, then Kalman filter and smooth it.

    Parameters
    ----------
    trace : TraceData
        Raw readings at a uniform sample period.
    calibration : Calibration
        Reading -> angle map and noise model; R(position) comes from its noise model.
    config : TraceFilterConfig, optional
        Settings.

    Returns
    -------
    TraceFilterResult
        Raw, filtered and smoothed angles and the NIS test.
    """
    config = config or TraceFilterConfig()
    if len(trace) < 20:
        raise IdentificationError(f"the trace has {len(trace)} samples; need at least 20")
    steps = np.diff(trace.time_s)
    dt = float(np.median(steps))
    if np.max(np.abs(steps - dt)) > 0.05 * dt:
        raise IdentificationError(
            f"sample period varies from {steps.min():.4g} to {steps.max():.4g} s; the filter "
            "needs a uniform period (resample the trace)"
        )
    servo = _servo_of(trace, config)
    z = np.asarray(calibration.reading_to_angle(trace.reading, servo), dtype=float)
    frequency = None
    if config.model == "sinusoidal":
        frequency = config.frequency_hz or dominant_frequency(trace.time_s, z)
        offset = float(np.mean(z)) if config.offset_deg is None else config.offset_deg
        model = sinusoidal_model(2.0 * np.pi * frequency, config.qc, dt, offset)
    elif config.model == "sinusoidal_offset":
        frequency = config.frequency_hz or dominant_frequency(trace.time_s, z)
        model = sinusoidal_offset_model(2.0 * np.pi * frequency, config.qc, dt, config.qc_offset)
    elif config.model == "constant_velocity":
        model = constant_velocity_model(config.qc, dt)
    else:
        model = constant_acceleration_model(config.qc, dt)

    # R(position) tabulated once on a fine grid (deg^2), interpolated inside the filter loop
    span = float(np.ptp(z)) or 1.0
    grid = np.linspace(float(z.min()) - 0.5 * span, float(z.max()) + 0.5 * span, 2001)
    table = np.asarray(calibration.measurement_variance_deg2(grid, servo), dtype=float)

    def r_base(position: NDArray) -> NDArray:
        return np.interp(position, grid, table)

    tuning = None
    r_scale = 1.0
    if config.tune:
        tuning = tune_noise(model, z, r_base)
        model, r_scale = tuning.model, tuning.r_scale
    filtered = run_filter(model, z, lambda p: r_scale * r_base(p))
    return TraceFilterResult(
        time_s=trace.time_s,
        raw_angle_deg=z,
        filtered=filtered,
        smoothed=rts_smooth(filtered),
        nis=nis_test(filtered.nis, alpha=config.alpha, burn_in=config.burn_in),
        model=model,
        r_scale=r_scale,
        tuning=tuning,
        frequency_hz=frequency,
    )
