"""Walking symmetry reductions of the feature waveform for the 10 HOAP-3 leg joints.

Levels (thesis 4.3; counts with every feature on):

* ``"full"``: the common period ``T`` and 13 values per joint, ``1 + 10 x 13 = 131``.
* ``"symmetric"``: the left leg is the right leg shifted by half a common period with a
  per-joint sign (``theta_L,j(t) = s_j theta_R,j(t - T/2)``; the sign flips ``A_up``,
  ``A_down`` and ``B``): ``1 + 5 x 13 = 66``.
* ``"reduced"``: also the ankle roll takes the hip roll's shape with its own amplitudes
  (``A_up``, ``A_down``): ``1 + 4 x 13 + 2 = 55``.

Every level is an affine map ``full = W @ reduced + 0`` onto the full layout of a
10-joint :class:`FeatureWaveformController`, applied symbolically inside ``prepare``.
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca
import numpy as np

from ..compile import CompileOptions
from .errors import ControllerParameterError
from .spec import ParameterLayout
from .waveform import Features
from .waveform_controller import FeatureWaveformController

__all__ = ["LEG_JOINTS", "LEVELS", "WalkingController", "walking_joint_names"]

LEG_JOINTS = ("hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll")
LEVELS = ("full", "symmetric", "reduced")


def walking_joint_names() -> tuple[str, ...]:
    """The 10 joints: right leg then left leg, ``r_hip_roll ... l_ankle_roll``."""
    return tuple(f"{side}_{j}" for side in "rl" for j in LEG_JOINTS)


class WalkingController(FeatureWaveformController):
    """Feature waveform on the 10 leg joints with the walking symmetry reductions.

    Parameters
    ----------
    level
        ``"full"`` (131), ``"symmetric"`` (66) or ``"reduced"`` (55) with every feature on.
    features
        Free shape features per joint.
    signs
        Per leg joint (hip roll ... ankle roll), the sign relating left to right; the
        thesis states left = -right shifted by half a period, so the default is all -1.
    options
        Compiler settings.
    """

    kind = "walking"

    def __init__(
        self,
        level: str = "reduced",
        features: Features | None = None,
        signs: Sequence[float] = (-1.0,) * 5,
        options: CompileOptions | None = None,
    ) -> None:
        if level not in LEVELS:
            raise ControllerParameterError(f"walking level must be one of {LEVELS}, got {level!r}")
        signs = tuple(float(s) for s in signs)
        if len(signs) != 5 or any(s not in (-1.0, 1.0) for s in signs):
            raise ControllerParameterError(
                f"signs must be 5 values of +-1 (hip roll ... ankle roll), got {signs}"
            )
        self.level, self.signs = level, signs
        super().__init__(walking_joint_names(), features, False, options)
        self.full_layout = self.layout
        self.layout, self.walk_matrix = self._reduce()
        self.kind = f"walking_{level}"

    def _reduce(self) -> tuple[ParameterLayout, np.ndarray]:
        full = self.full_layout
        if self.level == "full":
            return full, np.eye(len(full))
        k = self._n_module
        specs = full.specs[1 : 1 + k]
        local = [s.name.split("[")[0] for s in specs]
        right = list(range(4 if self.level == "reduced" else 5))
        red = [full.specs[0]]
        for j in right:
            red += [s.renamed(f"{n}[r_{LEG_JOINTS[j]}]") for s, n in zip(specs, local, strict=True)]
        amps = [n for n in local if n in ("A_up", "A_down")]
        if self.level == "reduced":
            red += [specs[local.index(n)].renamed(f"{n}[r_ankle_roll]") for n in amps]
        red = [s.with_bounds(-5.0, 5.0) if s.name.startswith("C[") else s for s in red]
        layout = ParameterLayout(red, owner=f"WalkingController({self.level})")
        w = np.zeros((len(full), len(layout)))
        w[0, 0] = 1.0
        for side, sign_of in (("r", lambda j: 1.0), ("l", lambda j: self.signs[j])):
            for j, joint in enumerate(LEG_JOINTS):
                src = joint if (self.level == "symmetric" or j < 4) else "hip_roll"
                for n in local:
                    row = full.index(f"{n}[{side}_{joint}]")
                    if self.level == "reduced" and j == 4 and n in amps:
                        col = layout.index(f"{n}[r_ankle_roll]")
                    else:
                        col = layout.index(f"{n}[r_{src}]")
                    gain = sign_of(j) if n in ("A_up", "A_down", "B") else 1.0
                    w[row, col] = gain
                    if side == "l" and n == "C":
                        w[row, 0] = 0.5  # C_L = C_R + T/2
        return layout, w

    def expand_parameters(self, reduced: np.ndarray) -> np.ndarray:
        """The 131-value (full-level) vector of a reduced one (numpy, validated)."""
        return self.walk_matrix @ self.layout.validate(reduced)

    def _to_own_layout(self, p):
        return ca.mtimes(ca.DM(self.walk_matrix), p)
