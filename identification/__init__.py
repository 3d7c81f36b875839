"""Identification of servos and sensors: potentiometer calibration, noise, Kalman filters."""

from identification._calibration import Calibration
from identification._fit_calibration import CalibrationConfig, fit_calibration
from identification._noise import (
    HeteroscedasticityTest,
    PotentiometerNoise,
    breusch_pagan_test,
    fit_noise_model,
)
from identification._polymap import MonotonicityReport, PolynomialMap
from identification._regression import (
    DegreeSelection,
    ScaledLeastSquares,
    Split,
    fit_polynomial,
    scaled_cost,
    select_degree,
    train_test_split,
)
from identification._sweeps import SweepData, read_sweeps_csv, write_sweeps_csv
from identification._synth import (
    SineMotion,
    SynthSweepConfig,
    synthesize_sweeps,
    synthesize_trace,
)
from identification._trace import TraceData, read_trace_csv, write_trace_csv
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
    "DegreeSelection",
    "FitError",
    "HeteroscedasticityTest",
    "IdentificationError",
    "ModelError",
    "MonotonicityReport",
    "PolynomialMap",
    "PotentiometerNoise",
    "ScaledLeastSquares",
    "SineMotion",
    "Split",
    "SweepData",
    "SynthSweepConfig",
    "TraceData",
    "breusch_pagan_test",
    "fit_calibration",
    "fit_noise_model",
    "fit_polynomial",
    "read_sweeps_csv",
    "read_trace_csv",
    "scaled_cost",
    "select_degree",
    "synthesize_sweeps",
    "synthesize_trace",
    "train_test_split",
    "write_sweeps_csv",
    "write_trace_csv",
]
