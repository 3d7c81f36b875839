"""Fourier controller, ffc and tfc variants (thesis eqs. 3.2-3.3).

Per module ``i``::

    f_i(t)     = a0_i + sum_{n=1..K} (a_n,i cos(n w t) + b_n,i sin(n w t))
    theta_i(t) = A_i f_i(t) / phi_i,      phi_i = max(|crest_i|, |trough_i|)

with a common fundamental ``w`` (rad/s); ``K = 1`` (ffc) or ``2`` (tfc). ``phi_i`` bounds
``f_i / phi_i`` to [-1, 1] by the crest and trough over one period (R: dividing by the
larger magnitude keeps ``a0`` meaningful; a (crest - trough)/2 scaling would cancel it).
For ffc the extremes are exact (``a0 +- sqrt(a1^2 + b1^2)``); for tfc they come from 256
samples per period plus the rigorous interpolation bound ``max|f''| d^2 / 8``
(``d = 2 pi / 256``), so ``|theta_i| <= A_i`` always holds and the peak is within
``~1e-4 A_i`` of ``A_i``. The normalisation is computed once per parameter set (in
``prepare``), never per step.

Parameter counts: ``1 + N (2 + 2 K)``: ffc Y-bot (4 modules) 17, tfc Y-bot 25, tfc Lizard
(6 modules) 37.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import casadi as ca
import numpy as np

from ..compile import CompileOptions
from .base import Controller
from .errors import ControllerParameterError
from .spec import ParameterSpec

__all__ = ["FourierController", "fourier_normaliser"]

_SAMPLES = 256


def fourier_normaliser(a0: ca.SX, a: ca.SX, b: ca.SX) -> ca.SX:
    """Symbolic ``phi = max(|crest|, |trough|)`` (an upper bound for ``K > 1``).

    Parameters
    ----------
    a0
        Constant term (1).
    a, b
        Cosine and sine coefficients of harmonics ``1..K`` (1), column vectors.
    """
    k = a.shape[0]
    if k == 1:
        # crest/trough = a0 +- sqrt(a1^2 + b1^2)
        return ca.fabs(a0) + ca.sqrt(a[0] ** 2 + b[0] ** 2)
    s = np.linspace(0.0, 2 * math.pi, _SAMPLES, endpoint=False)
    n = np.arange(1, k + 1)[:, None]
    cos_m, sin_m = ca.DM(np.cos(n * s)), ca.DM(np.sin(n * s))
    vals = a0 + ca.mtimes(a.T, cos_m) + ca.mtimes(b.T, sin_m)
    d = 2 * math.pi / _SAMPLES
    # |f''| <= sum n^2 (|a_n| + |b_n|);  max error of a sampled max <= |f''| d^2 / 8
    bound = ca.sum1(ca.DM(n[:, 0] ** 2) * (ca.fabs(a) + ca.fabs(b))) * d**2 / 8
    return ca.mmax(ca.fabs(vals)) + bound


class FourierController(Controller):
    """Open-loop truncated Fourier series per module, normalised and scaled by ``A_i``.

    Parameters
    ----------
    modules
        Number or names of modules.
    harmonics
        1 for ffc, 2 for tfc (any ``K >= 1`` works).
    homogeneous
        Share one module parameter set.
    options
        Compiler settings.

    References
    ----------
    Thesis (seeds/000), section 3.2.2, eqs. 3.2-3.3, tables 3.12-3.18.
    """

    def __init__(
        self,
        modules: int | Sequence[str],
        harmonics: int = 1,
        homogeneous: bool = False,
        options: CompileOptions | None = None,
    ) -> None:
        if int(harmonics) != harmonics or harmonics < 1:
            raise ControllerParameterError(
                f"FourierController.harmonics must be an integer >= 1 (1 = ffc, 2 = tfc), "
                f"got {harmonics}"
            )
        self.harmonics = int(harmonics)
        self.kind = {1: "ffc", 2: "tfc"}.get(self.harmonics, f"fourier{self.harmonics}")
        super().__init__(modules, homogeneous, options)

    def global_specs(self) -> Sequence[ParameterSpec]:
        """Parameters shared by every module."""
        return (
            ParameterSpec("w", "rad/s", 2 * math.pi * 0.1, 2 * math.pi * 3, math.pi, "fundamental"),
        )

    def module_specs(self) -> Sequence[ParameterSpec]:
        """Parameters of one module."""
        specs = [
            ParameterSpec("A", "rad", 0.0, math.pi / 2, math.pi / 4, "amplitude"),
            ParameterSpec("a0", "1", -1.0, 1.0, 0.0, "constant term"),
        ]
        for n in range(1, self.harmonics + 1):
            specs.append(ParameterSpec(f"a{n}", "1", -1.0, 1.0, 0.0, f"cos({n} w t) weight"))
            specs.append(
                ParameterSpec(f"b{n}", "1", -1.0, 1.0, 1.0 if n == 1 else 0.0, f"sin({n} w t)")
            )
        return specs

    def _n_internal(self) -> int:
        return 1 + self.n_modules * (3 + 2 * self.harmonics)

    def _expand(self, p):
        g, m = self.split(p)
        cols = []
        for i in range(self.n_modules):
            col = m[:, i]
            a, b = col[2::2], col[3::2]
            phi = ca.fmax(fourier_normaliser(col[1], a, b), 1e-12)
            cols.append(ca.vertcat(col, 1 / phi))
        return ca.vertcat(g[0], *cols)

    def _update(self, x, q, t, dt, y, lim):
        k, n = self.harmonics, self.n_modules
        w = q[0]
        m = ca.reshape(q[1:], 3 + 2 * k, n)
        amp, a0, inv_phi = m[0, :].T, m[1, :].T, m[-1, :].T
        f = a0
        for h in range(1, k + 1):
            # f += a_h cos(h w t) + b_h sin(h w t)
            f = f + m[2 * h, :].T * ca.cos(h * w * t) + m[2 * h + 1, :].T * ca.sin(h * w * t)
        return x, amp * f * inv_phi
