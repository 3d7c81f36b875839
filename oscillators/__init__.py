"""Coupled-oscillator controllers as CasADi models compiled to C, and their analysis.

The CPG core: :class:`CpgNetwork` (amplitude-controlled phase oscillators on a
:class:`CouplingGraph`), compiled fixed-step :class:`Simulator` runs, batch evaluation,
an adaptive reference, the compile-and-cache path :func:`compile_function` that every
controller of the toolkit goes through, population-major SIMD kernels
(:class:`PopulationKernel`) and phase-locking sweeps (:meth:`CpgNetwork.sweep`).
"""

from .compile import (
    BufferedCall,
    CompileOptions,
    cache_dir,
    compile_function,
    compile_loop,
    find_compiler,
)
from .cpg import STATE_NAMES, CpgNetwork, oscillator_function
from .errors import (
    CompilationError,
    CompilerNotFoundError,
    LoopConsistencyError,
    NetworkError,
    OscillatorError,
    ParameterError,
)
from .graph import (
    Coupling,
    CouplingGraph,
    chain,
    from_connection_graph,
    resolve_biases,
    ring,
    star,
)
from .integrate import METHODS, Simulator, Trajectory, discrete_step, reference_solution
from .population import PopulationKernel, PopulationOptions
from .sweep import SweepResult, numpy_sweep

__all__ = [
    "METHODS",
    "STATE_NAMES",
    "BufferedCall",
    "CompilationError",
    "CompileOptions",
    "CompilerNotFoundError",
    "Coupling",
    "CouplingGraph",
    "CpgNetwork",
    "LoopConsistencyError",
    "NetworkError",
    "OscillatorError",
    "ParameterError",
    "PopulationKernel",
    "PopulationOptions",
    "Simulator",
    "SweepResult",
    "Trajectory",
    "cache_dir",
    "chain",
    "compile_function",
    "compile_loop",
    "discrete_step",
    "find_compiler",
    "from_connection_graph",
    "numpy_sweep",
    "oscillator_function",
    "reference_solution",
    "resolve_biases",
    "ring",
    "star",
]
