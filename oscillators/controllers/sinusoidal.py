"""Sinusoidal controller (thesis eq. 3.1): ``theta_i(t) = A_i sin(2 pi f t + phi_i) + O_i``."""

from __future__ import annotations

import math
from collections.abc import Sequence

import casadi as ca

from .base import Controller
from .spec import ParameterSpec

__all__ = ["SinusoidalController"]


class SinusoidalController(Controller):
    """Open-loop sinusoid per module with a common frequency.

    Parameters (heterogeneous, the thesis' form): ``f`` (Hz) shared, then per module
    ``A`` (rad), ``O`` (rad), ``phi`` (rad); ``1 + 3 N`` values (Y-bot, 4 modules: 13).
    Ranges (R, SPEC 2.2): ``A`` in [0, pi/2], ``O`` in [-pi/2, pi/2], ``phi`` in
    [0, 2 pi], ``f`` in [0.1, 3] Hz. ``|O| + A`` beyond the servo range is clipped by the
    servo-safe output.

    References
    ----------
    Thesis (seeds/000), section 3.2.1, eq. 3.1.
    """

    kind = "sinusoidal"

    def global_specs(self) -> Sequence[ParameterSpec]:
        """Parameters shared by every module."""
        return (ParameterSpec("f", "Hz", 0.1, 3.0, 0.5, "common oscillation frequency"),)

    def module_specs(self) -> Sequence[ParameterSpec]:
        """Parameters of one module."""
        return (
            ParameterSpec("A", "rad", 0.0, math.pi / 2, math.pi / 4, "amplitude"),
            ParameterSpec("O", "rad", -math.pi / 2, math.pi / 2, 0.0, "offset"),
            ParameterSpec("phi", "rad", 0.0, 2 * math.pi, 0.0, "phase"),
        )

    def _n_internal(self) -> int:
        return 1 + 3 * self.n_modules

    def _expand(self, p):
        # q = [2 pi f, then per module (A cos phi, A sin phi, O)], once per parameter set
        g, m = self.split(p)
        amp, off, phi = m[0, :], m[1, :], m[2, :]
        per_module = ca.vertcat(amp * ca.cos(phi), amp * ca.sin(phi), off)
        return ca.vertcat(2 * math.pi * g[0], ca.vec(per_module))

    def _update(self, x, q, t, dt, y, lim):
        m = ca.reshape(q[1:], 3, self.n_modules)
        # A sin(w t + phi) + O = (A cos phi) sin(w t) + (A sin phi) cos(w t) + O:
        # one sine and one cosine per step for all modules
        wt = q[0] * t
        return x, m[0, :].T * ca.sin(wt) + m[1, :].T * ca.cos(wt) + m[2, :].T
