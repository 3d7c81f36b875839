"""Identification of servos and sensors: potentiometer calibration, noise, Kalman filters.

Plots live in :mod:`identification.plots` (matplotlib, imported on demand); command lines in
:mod:`identification.calibrate`, :mod:`identification.filter` and :mod:`identification.synth`.
See ``docs/identification.md``.
"""

from identification._calibration import Calibration
from identification._consistency import (
    ConsistencyTest,
    chi2_band,
    chi2_quantile,
    nees,
    nees_test,
    nis_test,
)
from identification._cpg_dynamics import (
    CpgDynamicsReport,
    analyse_cpg_amplitude,
    cpg_amplitude_step,
    cpg_amplitude_system,
    cpg_settling_time,
)
from identification._fit_calibration import (
    CalibrationConfig,
    CalibrationResiduals,
    calibration_residuals,
    fit_calibration,
)
from identification._kalman import (
    FilterResult,
    SmootherResult,
    make_filter,
    rts_smooth,
    run_filter,
)
from identification._noise import (
    HeteroscedasticityTest,
    PotentiometerNoise,
    breusch_pagan_test,
    fit_noise_model,
    residual_sd_by_position,
)
from identification._polymap import MonotonicityReport, PolynomialMap
from identification._process_models import (
    ProcessModel,
    constant_acceleration_model,
    constant_velocity_model,
    sinusoidal_model,
    sinusoidal_offset_model,
    van_loan,
)
from identification._regression import (
    DegreeSelection,
    ScaledLeastSquares,
    Split,
    fit_polynomial,
    scaled_cost,
    select_degree,
    train_test_split,
)
from identification._servo import ServoFit, ServoModel, ServoResponse, fit_servo_model
from identification._sweeps import SweepData, read_sweeps_csv, write_sweeps_csv
from identification._synth import (
    SineMotion,
    SynthSweepConfig,
    synthesize_sweeps,
    synthesize_trace,
)
from identification._trace import TraceData, read_trace_csv, write_table_csv, write_trace_csv
from identification._trace_filter import TraceFilterConfig, TraceFilterResult, filter_trace
from identification._tuning import (
    TuningResult,
    dominant_frequency,
    innovation_log_likelihood,
    tune_noise,
)
from identification.errors import (
    CalibrationFileError,
    CalibrationRangeError,
    FitError,
    IdentificationError,
    ModelError,
)

__all__ = [
    "Calibration",
    "CalibrationConfig",
    "CalibrationFileError",
    "CalibrationRangeError",
    "CalibrationResiduals",
    "ConsistencyTest",
    "CpgDynamicsReport",
    "DegreeSelection",
    "FilterResult",
    "FitError",
    "HeteroscedasticityTest",
    "IdentificationError",
    "ModelError",
    "MonotonicityReport",
    "PolynomialMap",
    "PotentiometerNoise",
    "ProcessModel",
    "ScaledLeastSquares",
    "ServoFit",
    "ServoModel",
    "ServoResponse",
    "SineMotion",
    "SmootherResult",
    "Split",
    "SweepData",
    "SynthSweepConfig",
    "TraceData",
    "TraceFilterConfig",
    "TraceFilterResult",
    "TuningResult",
    "analyse_cpg_amplitude",
    "breusch_pagan_test",
    "calibration_residuals",
    "chi2_band",
    "chi2_quantile",
    "constant_acceleration_model",
    "constant_velocity_model",
    "cpg_amplitude_step",
    "cpg_amplitude_system",
    "cpg_settling_time",
    "dominant_frequency",
    "filter_trace",
    "fit_calibration",
    "fit_noise_model",
    "fit_polynomial",
    "fit_servo_model",
    "innovation_log_likelihood",
    "make_filter",
    "nees",
    "nees_test",
    "nis_test",
    "read_sweeps_csv",
    "read_trace_csv",
    "residual_sd_by_position",
    "rts_smooth",
    "run_filter",
    "scaled_cost",
    "select_degree",
    "sinusoidal_model",
    "sinusoidal_offset_model",
    "synthesize_sweeps",
    "synthesize_trace",
    "train_test_split",
    "tune_noise",
    "van_loan",
    "write_sweeps_csv",
    "write_table_csv",
    "write_trace_csv",
]
