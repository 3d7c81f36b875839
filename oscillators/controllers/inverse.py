"""Inverse sinusoidal controller and the general inverse sinusoid (thesis 3.3.3, eqs. 3.6-3.9).

Core per module: ``theta_c(t') = A sin(2 pi f t') + O`` (same ``A, O, f`` everywhere). When
the measured position ``y`` is more than ``delta`` away from the last set-point, the cycle
time is re-timed to the inverse sinusoid of ``y`` moving in the *reversed* direction::

    t' <- floor(t / T) T + t*(y, -sign(dtheta_c/dt))

so the next set-point equals ``y`` and the trajectory turns back. The controller keeps
``t'`` wrapped into ``[0, T)`` (the ``floor(t/T) T`` term then drops out; the output is
identical and the state never grows).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import casadi as ca
import numpy as np

from ..compile import CompileOptions
from .base import Controller
from .spec import ParameterSpec

__all__ = ["InverseSinusoidalController", "inverse_sinusoid", "inverse_sinusoid_sx"]


def inverse_sinusoid(
    theta: float | np.ndarray,
    direction: float | np.ndarray,
    amplitude: float,
    offset: float,
    frequency: float,
) -> np.ndarray:
    """Time within the cycle ``[0, T)`` (s) at which ``A sin(2 pi f t) + O`` passes ``theta``.

    Parameters
    ----------
    theta
        Angle(s) (rad). ``(theta - O) / A`` is clipped to [-1, 1], so values beyond the
        crest/trough map to the crest/trough time.
    direction
        Sign of the velocity: ``>= 0`` rising branch (``t = asin(s) / (2 pi f)``),
        ``< 0`` falling branch (``t = (pi - asin(s)) / (2 pi f)``).
    amplitude
        ``A`` (rad), > 0.
    offset
        ``O`` (rad).
    frequency
        ``f`` (Hz), > 0.

    Returns
    -------
    numpy.ndarray
        ``t*`` (s) in ``[0, 1/f)``. At the crest both branches give ``T/4``, at the
        trough ``3T/4``.
    """
    period = 1.0 / frequency
    s = np.minimum(np.maximum((np.asarray(theta, dtype=float) - offset) / amplitude, -1.0), 1.0)
    a = np.arcsin(s)
    ang = np.where(np.asarray(direction) >= 0, a, math.pi - a)
    t = ang / (2 * math.pi * frequency)
    return np.mod(t, period)


def inverse_sinusoid_sx(theta, direction, amplitude, offset, frequency):
    """Symbolic (CasADi) :func:`inverse_sinusoid`; same arguments, SX in and out."""
    period = 1 / frequency
    s = ca.fmin(ca.fmax((theta - offset) / ca.fmax(amplitude, 1e-12), -1), 1)
    a = ca.asin(s)
    ang = ca.if_else(direction >= 0, a, math.pi - a)
    t = ang / (2 * math.pi * frequency)
    # wrap into [0, T)
    return t - period * ca.floor(t / period)


class InverseSinusoidalController(Controller):
    """Homogeneous, uncoupled sinusoid re-timed from the measured actuator position.

    Four parameters in the thesis' homogeneous form: ``A`` (rad), ``O`` (rad), ``f`` (Hz),
    ``delta`` (rad). State per module: ``[t', u_last, dir_last, armed]`` with ``t'`` in
    ``[0, T)``; re-timing is armed after the first step (the actuator starts at rest).

    References
    ----------
    Thesis (seeds/000), section 3.3.3, eqs. 3.6-3.9, figure 3.27.
    """

    kind = "invsin"
    closed_loop = True

    def __init__(
        self,
        modules: int | Sequence[str],
        homogeneous: bool = True,
        options: CompileOptions | None = None,
    ) -> None:
        super().__init__(modules, homogeneous, options)

    def module_specs(self) -> Sequence[ParameterSpec]:
        """Parameters of one module."""
        return (
            ParameterSpec("A", "rad", 1e-3, math.pi / 2, math.pi / 4, "core amplitude"),
            ParameterSpec("O", "rad", -math.pi / 2, math.pi / 2, 0.0, "core offset"),
            ParameterSpec("f", "Hz", 0.1, 3.0, 0.5, "core frequency"),
            ParameterSpec("delta", "rad", 0.0, math.pi, 0.2, "re-timing threshold"),
        )

    @property
    def n_state(self) -> int:
        """Number of controller states."""
        return 4 * self.n_modules

    def _update(self, x, q, t, dt, y, lim):
        n = self.n_modules
        _, m = self.split(q)
        amp, off, f, delta = (m[k, :].T for k in range(4))
        tau, u_last, dir_last, armed = x[:n], x[n : 2 * n], x[2 * n : 3 * n], x[3 * n :]
        period = 1 / f
        retime = ca.logic_and(armed > 0.5, ca.fabs(y - u_last) > delta)
        t_star = inverse_sinusoid_sx(y, -dir_last, amp, off, f)
        tau_use = ca.if_else(retime, t_star, tau)
        ang = 2 * math.pi * f * tau_use
        # theta_c = A sin(2 pi f t') + O
        u = amp * ca.sin(ang) + off
        direction = ca.if_else(ca.cos(ang) >= 0, 1, -1)
        tau_next = tau_use + dt
        tau_next = tau_next - period * ca.floor(tau_next / period)
        x_next = ca.vertcat(tau_next, u, direction, ca.DM.ones(n))
        return x_next, u
