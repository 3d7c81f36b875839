"""The feature-based waveform as a controller: one waveform per joint, a common period."""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from ..compile import CompileOptions
from .base import Controller
from .spec import ParameterSpec
from .waveform import FULL_NAMES, Features, feature_layout, feature_map, feature_waveform_sx

__all__ = ["FeatureWaveformController"]

_IDX_D = FULL_NAMES.index("D")


class FeatureWaveformController(Controller):
    """Open-loop feature-based linear periodic function per joint (SPEC 2.6).

    Parameters: the common period ``T`` (s), then per joint the free features of
    :func:`~oscillators.controllers.waveform.feature_layout`, where the joint's ``D`` is
    a dimensionless *period ratio*: the joint's period is ``D T`` (1 = the common period).
    With every feature on and 10 joints: ``1 + 10 x 13 = 131`` parameters (the thesis'
    count for HOAP-3).

    Parameters
    ----------
    modules
        Number or names of joints.
    features
        Which shape features are free (the rest are held neutral).
    homogeneous
        One waveform shared by every joint.
    options
        Compiler settings.
    """

    kind = "waveform"

    def __init__(
        self,
        modules: int | Sequence[str],
        features: Features | None = None,
        homogeneous: bool = False,
        options: CompileOptions | None = None,
    ) -> None:
        self.features = features or Features()
        self._m, self._c = feature_map(self.features)
        super().__init__(modules, homogeneous, options)

    def global_specs(self) -> Sequence[ParameterSpec]:
        """Parameters shared by every module."""
        return (ParameterSpec("T", "s", 0.05, 10.0, 1.0, "common period"),)

    def module_specs(self) -> Sequence[ParameterSpec]:
        """Parameters of one module."""
        specs = list(feature_layout(self.features, period=(0.25, 4.0, 1.0)))
        d = specs[-1]
        specs[-1] = ParameterSpec(d.name, "1", d.lower, d.upper, d.default, "period ratio")
        return specs

    def _n_internal(self) -> int:
        return 1 + len(FULL_NAMES) * self.n_modules

    def _expand_from(self, p: ca.SX) -> ca.SX:
        """Internal ``[T, full_0 (13), full_1, ...]`` from this class's own layout."""
        g, mat = self.split(p)
        # full_j = M p_j + c  (neutral values for switched-off features)
        full = ca.mtimes(ca.DM(self._m), mat) + ca.repmat(ca.DM(self._c), 1, self.n_modules)
        return ca.vertcat(g[0], ca.vec(full))

    def _expand(self, p):
        return self._expand_from(p)

    def _update(self, x, q, t, dt, y, lim):
        period = q[0]
        full = ca.reshape(q[1:], len(FULL_NAMES), self.n_modules)
        out = []
        for j in range(self.n_modules):
            col = full[:, j]
            # the joint's period is ratio x common period
            col = ca.vertcat(col[:_IDX_D], col[_IDX_D] * period)
            out.append(feature_waveform_sx(t, col))
        return x, ca.vertcat(*out)

    def joint_parameters(self, params: np.ndarray) -> np.ndarray:
        """The 13 full waveform values per joint (``D`` in s), shape ``(N, 13)``."""
        q = self.prepare(params)
        full = q[1:].reshape(self.n_modules, len(FULL_NAMES)).copy()
        full[:, _IDX_D] *= q[0]
        return full
