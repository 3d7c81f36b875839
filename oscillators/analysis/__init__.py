"""Limit-cycle and phase-locking analysis of oscillator networks and measured trajectories.

Usable from scripts: every function returns a result object with fields and a ``plot()``.
Phase definitions are documented in :mod:`oscillators.analysis.phase`.
"""

from .cpg_dynamics import (
    CpgDynamicsReport,
    analyse_cpg_amplitude,
    cpg_amplitude_step,
    cpg_amplitude_system,
    cpg_settling_time,
)
from .limit_cycle import (
    ClosedFormComparison,
    PeriodicOrbit,
    PerturbationResponse,
    closed_form_theta,
    compare_closed_form,
    desired_phases,
    periodic_orbit,
    perturbation_response,
)
from .locking import (
    Convergence,
    PhaseLocking,
    cycles_to_converge,
    kuramoto_order,
    phase_differences,
)
from .patterns import LockedPattern, locked_pattern, loop_basis
from .phase import (
    PhaseData,
    circular_mean,
    circular_sd,
    peak_times,
    phases_from_events,
    phases_from_hilbert,
    phases_from_states,
    wrap,
)
from .plots import plot_cpg_run
from .steady import SteadyState, estimate_period, steady_state

__all__ = [
    "ClosedFormComparison",
    "LockedPattern",
    "Convergence",
    "CpgDynamicsReport",
    "PeriodicOrbit",
    "PerturbationResponse",
    "PhaseData",
    "PhaseLocking",
    "SteadyState",
    "analyse_cpg_amplitude",
    "circular_mean",
    "circular_sd",
    "closed_form_theta",
    "compare_closed_form",
    "cpg_amplitude_step",
    "cpg_amplitude_system",
    "cpg_settling_time",
    "cycles_to_converge",
    "desired_phases",
    "estimate_period",
    "kuramoto_order",
    "locked_pattern",
    "loop_basis",
    "peak_times",
    "periodic_orbit",
    "perturbation_response",
    "phase_differences",
    "phases_from_events",
    "phases_from_hilbert",
    "phases_from_states",
    "plot_cpg_run",
    "steady_state",
    "wrap",
]
