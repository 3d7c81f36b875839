"""The feature-based waveform as a controller: one waveform per joint, a common period."""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property

import casadi as ca
import numpy as np

from ..compile import CompileOptions
from .base import Controller
from .spec import ParameterSpec
from .waveform import (
    FULL_NAMES,
    N_DERIVED,
    Features,
    derive,
    derived_waveform_sx,
    feature_layout,
    feature_map,
)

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
        return N_DERIVED * self.n_modules

    def _full_from(self, p):
        """``(13, N)`` full waveform values per joint (``D`` in s) from this class's layout."""
        g, mat = self.split(p)
        # full_j = M p_j + c  (neutral values for switched-off features)
        full = ca.mtimes(ca.DM(self._m), mat) + ca.repmat(ca.DM(self._c), 1, self.n_modules)
        # the joint's period is ratio x common period
        return ca.vertcat(full[:_IDX_D, :], full[_IDX_D, :] * g[0], full[_IDX_D + 1 :, :])

    def _to_own_layout(self, p):
        """Hook: this class's parameter vector from the user's (walking: the symmetry map)."""
        return p

    def _expand(self, p):
        full = self._full_from(self._to_own_layout(p))
        rows = derive([full[k, :] for k in range(len(FULL_NAMES))])
        return ca.vec(ca.vertcat(*rows))  # derived values, joint by joint

    def _update(self, x, q, t, dt, y, lim):
        g = ca.reshape(q, N_DERIVED, self.n_modules)
        out = [derived_waveform_sx(t, [g[k, j] for k in range(N_DERIVED)])
               for j in range(self.n_modules)]  # fmt: skip
        return x, ca.vertcat(*out)

    @cached_property
    def _full_function(self) -> ca.Function:
        p = ca.SX.sym("p", self.n_params)
        return ca.Function("full", [p], [self._full_from(self._to_own_layout(p))])

    def joint_parameters(self, params: np.ndarray) -> np.ndarray:
        """The 13 full waveform values per joint (``D`` in s), shape ``(N, 13)``."""
        return np.asarray(self._full_function(self.layout.validate(params))).T.copy()
