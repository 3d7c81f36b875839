"""Analytic leg kinematics of a humanoid model: hip roll, hip pitch, knee, ankle pitch, roll.

Each leg is ``Rx(hip_roll) Ry(hip_pitch) [thigh] Ry(knee) [shank] Ry(ankle_pitch)
Rx(ankle_roll)`` from the hip point to the ankle point (hip yaw held at 0), axes as in
:mod:`multibody._humanoid_model` (x roll, y pitch; a positive knee angle bends the knee
forwards). :func:`leg_ik` solves for a foot parallel to the trunk: the hip roll takes the
ankle's sideways offset, the knee the hip-ankle distance (law of cosines), the hip pitch its
fore-aft angle, and ``ankle_pitch = -(hip_pitch + knee)``, ``ankle_roll = -hip_roll`` keep the
sole parallel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from multibody._humanoid_model import HumanoidModel, axis_rotation
from multibody.errors import SettingsError


@dataclass(frozen=True)
class LegGeometry:
    """Hip points in the trunk frame (m, per side) and the thigh and shank lengths (m)."""

    hip: dict
    thigh: float
    shank: float

    @classmethod
    def of(cls, model: HumanoidModel) -> LegGeometry:
        """Read the geometry from the model's joints."""
        j = {x.name: x for x in model.joints}
        hip = {s: np.asarray(j[f"{s}_hip_roll"].position, dtype=float) for s in "rl"}
        thigh = -float(j["r_knee_pitch"].position[2])
        shank = -float(j["r_ankle_pitch"].position[2])
        return cls(hip, thigh, shank)


def leg_fk(geo: LegGeometry, side: str, q5: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ankle position (trunk frame, m) and foot rotation of one leg's 5 angles (rad)."""
    hr, hp, kn, ap, ar = (float(v) for v in q5)
    r_thigh = axis_rotation(0, hr) @ axis_rotation(1, hp)
    r_shank = r_thigh @ axis_rotation(1, kn)
    ankle = geo.hip[side] + r_thigh @ [0.0, 0.0, -geo.thigh] + r_shank @ [0.0, 0.0, -geo.shank]
    rot = r_shank @ axis_rotation(1, ap) @ axis_rotation(0, ar)
    return ankle, rot


def _down_angle(v: np.ndarray) -> float:
    # angle of a vector in the x-z plane from straight down, positive towards +x
    return math.atan2(v[0], -v[2])


def leg_ik(geo: LegGeometry, side: str, ankle: np.ndarray) -> np.ndarray:
    """The 5 angles (rad) that put the ankle at ``ankle`` (trunk frame, m), sole parallel.

    Raises
    ------
    SettingsError
        The point is out of the leg's reach.
    """
    d = np.asarray(ankle, dtype=float) - geo.hip[side]
    a, b = geo.thigh, geo.shank
    dist = float(np.linalg.norm(d))
    if not (abs(a - b) <= dist <= a + b) or d[2] >= 0:
        raise SettingsError(
            f"leg_ik({side!r}): ankle {np.round(ankle, 4)} m is out of reach "
            f"(hip-ankle {dist:.4f} m, leg {a + b:.4f} m)"
        )
    cos_k = (a * a + b * b - dist * dist) / (2 * a * b)
    knee = math.pi - math.acos(max(-1.0, min(1.0, cos_k)))
    hip_roll = math.atan2(d[1], -d[2])
    w = axis_rotation(0, hip_roll).T @ d  # in the plane of the pitch joints (w[1] = 0)
    v = np.array([-b * math.sin(knee), 0.0, -a - b * math.cos(knee)])
    hip_pitch = _down_angle(v) - _down_angle(w)
    return np.array([hip_roll, hip_pitch, knee, -(hip_pitch + knee), -hip_roll])
