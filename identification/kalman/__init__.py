"""Kalman filtering of recorded traces: process models, filter and smoother, consistency, tuning.

Linear process models (constant velocity, constant acceleration, sinusoid) discretised exactly,
batch filtering and RTS smoothing on filterpy, NIS/NEES consistency tests with chi-square bands,
noise tuning by innovation likelihood, and :func:`filter_trace`, the library side of
``python -m identification.filter``.
"""

from identification.kalman.consistency import (
    ConsistencyTest,
    chi2_band,
    chi2_quantile,
    nees,
    nees_test,
    nis_test,
)
from identification.kalman.filter import (
    FilterResult,
    SmootherResult,
    make_filter,
    rts_smooth,
    run_filter,
)
from identification.kalman.process_models import (
    ProcessModel,
    constant_acceleration_model,
    constant_velocity_model,
    sinusoidal_model,
    sinusoidal_offset_model,
    van_loan,
)
from identification.kalman.trace_filter import (
    TraceFilterConfig,
    TraceFilterResult,
    filter_trace,
)
from identification.kalman.tuning import (
    TuningResult,
    dominant_frequency,
    innovation_log_likelihood,
    tune_noise,
)

__all__ = [
    "ConsistencyTest",
    "FilterResult",
    "ProcessModel",
    "SmootherResult",
    "TraceFilterConfig",
    "TraceFilterResult",
    "TuningResult",
    "chi2_band",
    "chi2_quantile",
    "constant_acceleration_model",
    "constant_velocity_model",
    "dominant_frequency",
    "filter_trace",
    "innovation_log_likelihood",
    "make_filter",
    "nees",
    "nees_test",
    "nis_test",
    "rts_smooth",
    "run_filter",
    "sinusoidal_model",
    "sinusoidal_offset_model",
    "tune_noise",
    "van_loan",
]
