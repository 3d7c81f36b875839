"""The CPG's amplitude/offset dynamics as a linear system (paper eqs. 2-3).

``r'' = a (a/4 (R - r) - r')`` is ``R -> r``: ``G(s) = (a^2/4) / (s^2 + a s + a^2/4)``, critically
damped with a double pole at ``-a/2``. Step response ``1 - (1 + a t / 2) exp(-a t / 2)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import optimize

if TYPE_CHECKING:  # python-control is imported on use: it costs ~0.5 s at import
    import control

from ..errors import ParameterError

__all__ = [
    "CpgDynamicsReport",
    "analyse_cpg_amplitude",
    "cpg_amplitude_step",
    "cpg_amplitude_system",
    "cpg_settling_time",
]


def cpg_amplitude_system(a: float = 20.0) -> control.TransferFunction:
    """Transfer function ``R -> r`` of the amplitude (or offset) dynamics.

    Parameters
    ----------
    a : float
        Gain ``a_r`` or ``a_x`` (1/s); the paper uses 20.

    Returns
    -------
    control.TransferFunction
        ``(a^2/4) / (s^2 + a s + a^2/4)``.
    """
    if not a > 0:
        raise ParameterError(f"the CPG gain a must be > 0 1/s, got {a}")
    import control

    return control.tf([a**2 / 4.0], [1.0, a, a**2 / 4.0])


def cpg_amplitude_step(a: float, time_s: ArrayLike) -> NDArray[np.float64]:
    """Analytic unit step response ``1 - (1 + a t/2) exp(-a t/2)``."""
    x = 0.5 * a * np.asarray(time_s, dtype=float)
    return 1.0 - (1.0 + x) * np.exp(-x)


def cpg_settling_time(a: float, tolerance: float = 0.02) -> float:
    """Analytic settling time (s): the last time the step error equals ``tolerance``.

    Solves ``(1 + x) exp(-x) = tolerance`` for ``x = a t / 2``.
    """
    if not 0 < tolerance < 1:
        raise ParameterError(f"tolerance must be in (0, 1), got {tolerance}")
    x = optimize.brentq(lambda x: (1 + x) * np.exp(-x) - tolerance, 1e-9, 100.0)
    return 2.0 * x / a


@dataclass(frozen=True)
class CpgDynamicsReport:
    """python-control analysis of the amplitude dynamics.

    Attributes
    ----------
    a : float
        Gain (1/s).
    poles : tuple of complex
        Poles of the transfer function (1/s).
    dc_gain : float
        Static gain (-).
    settling_time_s : float
        2 % settling time from ``control.step_info`` (s).
    settling_time_analytic_s : float
        Same from the closed form (s).
    rise_time_s : float
        10-90 % rise time from ``control.step_info`` (s).
    overshoot_pct : float
        Overshoot (%), 0 for a critically damped system.
    bandwidth_rad_s : float
        -3 dB bandwidth (rad/s).
    """

    a: float
    poles: tuple[complex, ...]
    dc_gain: float
    settling_time_s: float
    settling_time_analytic_s: float
    rise_time_s: float
    overshoot_pct: float
    bandwidth_rad_s: float


def analyse_cpg_amplitude(a: float = 20.0) -> CpgDynamicsReport:
    """Poles, step-response figures and bandwidth of :func:`cpg_amplitude_system`.

    Parameters
    ----------
    a : float
        Gain (1/s).

    Returns
    -------
    CpgDynamicsReport
        The figures, from python-control and from the closed form.
    """
    import control

    sys = cpg_amplitude_system(a)
    t = np.linspace(0.0, 20.0 / a, 20001)
    info = control.step_info(sys, T=t, SettlingTimeThreshold=0.02)
    return CpgDynamicsReport(
        a=float(a),
        poles=tuple(complex(p) for p in control.poles(sys)),
        dc_gain=float(np.real(control.dcgain(sys))),
        settling_time_s=float(info["SettlingTime"]),
        settling_time_analytic_s=cpg_settling_time(a),
        rise_time_s=float(info["RiseTime"]),
        overshoot_pct=float(info["Overshoot"]),
        bandwidth_rad_s=float(control.bandwidth(sys)),
    )
