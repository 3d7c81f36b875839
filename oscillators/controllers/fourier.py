"""Fourier controller, ffc and tfc variants (thesis eqs. 3.2-3.3).

Per module ``i``::

    f_i(t)     = a0_i + sum_{n=1..K} (a_n,i cos(n w t) + b_n,i sin(n w t))
    theta_i(t) = A_i f_i(t) / phi_i,      phi_i = max(|crest_i|, |trough_i|)

with a common fundamental ``w`` (rad/s); ``K = 1`` (ffc) or ``2`` (tfc). ``phi_i`` bounds
``f_i / phi_i`` to [-1, 1] by the crest and trough over one period (R: dividing by the
larger magnitude keeps ``a0`` meaningful; a (crest - trough)/2 scaling would cancel it).
For ffc the extremes are exact (``a0 +- sqrt(a1^2 + b1^2)``); for tfc they are found by
Newton's method from a grid of starts (see :func:`fourier_normaliser`), exact to rounding.
The normalisation is computed once per parameter set (in ``prepare``), never per step.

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

_NEWTON = 5


def _newton_function(k: int) -> ca.Function:
    """``(a0, a, b, s0) -> max |f|`` along 5 Newton iterations on ``f' = 0`` from ``s0``."""
    a0, a, b, s0 = ca.SX.sym("a0"), ca.SX.sym("a", k), ca.SX.sym("b", k), ca.SX.sym("s0")
    n = ca.DM(np.arange(1, k + 1))
    s = s0
    best = ca.fabs(a0 + ca.sum1(a * ca.cos(n * s) + b * ca.sin(n * s)))
    for _ in range(_NEWTON):
        c, sn = ca.cos(n * s), ca.sin(n * s)
        # f' = sum n (b_n cos - a_n sin);  f'' = -sum n^2 (a_n cos + b_n sin)
        d1 = ca.sum1(n * (b * c - a * sn))
        d2 = -ca.sum1(n**2 * (a * c + b * sn))
        s = s - ca.if_else(ca.fabs(d2) > 1e-12, d1 / d2, 0)
        best = ca.fmax(best, ca.fabs(a0 + ca.sum1(a * ca.cos(n * s) + b * ca.sin(n * s))))
    return ca.Function(f"fourier_newton_k{k}", [a0, a, b, s0], [best])


def fourier_normaliser(harmonics: int) -> ca.Function:
    """``phi(a0, a, b) = max(|crest|, |trough|)`` of ``a0 + sum a_n cos(n s) + b_n sin(n s)``.

    Parameters
    ----------
    harmonics
        Number ``K`` of harmonics; ``a`` and ``b`` have ``K`` entries (1).

    Returns
    -------
    casadi.Function
        ``(a0, a, b) -> phi`` (an MX function for ``K > 1``).

    Notes
    -----
    ``K = 1``: exact, ``|a0| + sqrt(a1^2 + b1^2)``. ``K > 1``: Newton's method on
    ``f'(s) = 0`` from ``16 K`` equally spaced starts (5 iterations; crest and trough are
    both critical points, so both are found), then the largest ``|f|`` over all iterates.
    Every evaluated ``|f|`` is a lower bound of the true maximum and the iterates next to
    the extremes converge quadratically, so the result is the extreme to rounding. One
    start is a mapped function, so the generated code stays small.
    """
    k = int(harmonics)
    if k == 1:
        a0, a, b = ca.SX.sym("a0"), ca.SX.sym("a", 1), ca.SX.sym("b", 1)
        # crest/trough = a0 +- sqrt(a1^2 + b1^2)
        phi = ca.fabs(a0) + ca.sqrt(a[0] ** 2 + b[0] ** 2)
        return ca.Function("fourier_phi_k1", [a0, a, b], [phi])
    starts = np.linspace(0.0, 2 * math.pi, 16 * k, endpoint=False)
    a0, a, b = ca.MX.sym("a0"), ca.MX.sym("a", k), ca.MX.sym("b", k)
    vals = _newton_function(k).map(starts.size, "serial")(a0, a, b, ca.DM(starts).T)
    return ca.Function(f"fourier_phi_k{k}", [a0, a, b], [ca.mmax(vals)])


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

    _prepare_symbol = ca.MX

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
        n = self.n_modules
        # phi_i per module, once per parameter set
        phi = fourier_normaliser(self.harmonics).map(n, "serial")(m[1, :], m[2::2, :], m[3::2, :])
        inv_phi = 1 / ca.fmax(phi, 1e-12)
        return ca.vertcat(g[0], ca.vec(ca.vertcat(m, inv_phi)))

    def population_prepare(self, ps: np.ndarray, options) -> np.ndarray | None:
        """``prepare`` of a population with the normaliser as a population kernel (K > 1).

        The expanded ``prepare`` of tfc is ~29k SX instructions (Newton from 32 starts per
        module), 74-140 s for gcc as one kernel; here the starts are the *steps* of a
        kernel whose state is the running maximum per module (``|f|`` at start ``k`` is
        ``_newton_function`` at ``s0 = k 2 pi / (16 K)``, the same values as the
        ``linspace`` of :func:`fourier_normaliser`), compiled in ~2 s. The rest of
        ``prepare`` (``1 / max(phi, 1e-12)``, the layout of ``q``) is the same arithmetic in
        numpy. ``None`` for ffc (its ``prepare`` is small).
        """
        k, n = self.harmonics, self.n_modules
        if k == 1:
            return None
        mm = ps.shape[0]
        g, rest = ps[:, : self._n_global], ps[:, self._n_global :]
        m = rest.reshape(mm, -1, self._n_module).transpose(0, 2, 1)  # (M, 2 + 2K, N)
        if self.homogeneous:
            m = np.repeat(m, n, axis=2)
        coef = np.concatenate([m[:, 1:2], m[:, 2::2], m[:, 3::2]], axis=1)  # a0, a, b
        cache = self.__dict__.setdefault("_population_cache", {})
        key = ("normaliser", options)
        if key not in cache:
            from ..population import PopulationKernel

            best = ca.SX.sym("best", n)
            c = ca.SX.sym("coef", n * (1 + 2 * k))
            kk, h = ca.SX.sym("k"), ca.SX.sym("h")
            newton = _newton_function(k)
            nxt = []
            for i in range(n):
                c0 = i * (1 + 2 * k)
                v = newton(c[c0], c[c0 + 1 : c0 + 1 + k], c[c0 + 1 + k : c0 + 1 + 2 * k], kk * h)
                nxt.append(ca.fmax(best[i], v))
            f = ca.Function("norm", [best, c, kk, h], [ca.vertcat(*nxt)])
            name = f"{self.kind}_{n}_{options.math}_norm"
            cache[key] = PopulationKernel(f, name, ("member", "step", "shared"), options)
        n_starts = 16 * k
        step = 2 * math.pi / n_starts  # numpy.linspace(0, 2 pi, n, endpoint=False)'s step
        phi, _ = cache[key].run(
            np.full((mm, n), -np.inf),
            [coef.transpose(0, 2, 1).reshape(mm, -1), None, [step]],
            n_starts,
        )
        inv_phi = 1 / np.maximum(phi, 1e-12)
        per_module = np.concatenate([m, inv_phi[:, None, :]], axis=1)  # (M, 3 + 2K, N)
        return np.hstack([g[:, :1], per_module.transpose(0, 2, 1).reshape(mm, -1)])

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
