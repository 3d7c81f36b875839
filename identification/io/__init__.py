"""Measurement files: calibration sweeps and potentiometer traces (CSV), and synthetic data sets.

Readers check every row and name the file, row and column of a bad value; writers are atomic.
The synthesisers make seeded sweeps and traces with thesis-like statistics for tests and demos.
"""

from identification.io.sweeps import (
    SweepData,
    read_sweeps_csv,
    write_sweeps_csv,
)
from identification.io.synth import (
    SineMotion,
    SynthSweepConfig,
    synthesize_sweeps,
    synthesize_trace,
)
from identification.io.trace import (
    TraceData,
    read_trace_csv,
    write_table_csv,
    write_trace_csv,
)

__all__ = [
    "SineMotion",
    "SweepData",
    "SynthSweepConfig",
    "TraceData",
    "read_sweeps_csv",
    "read_trace_csv",
    "synthesize_sweeps",
    "synthesize_trace",
    "write_sweeps_csv",
    "write_table_csv",
    "write_trace_csv",
]
