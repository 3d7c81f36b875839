"""Small rigid-body geometry helpers (rotation matrices, frames, oriented-box overlap)."""

from __future__ import annotations

import numpy as np

Vec = np.ndarray


def rot_axis(axis: Vec, angle: float) -> np.ndarray:
    """Rotation matrix about a unit axis (Rodrigues).

    Parameters
    ----------
    axis : ndarray, shape (3,)
        Rotation axis (normalised internally).
    angle : float
        Rotation angle, rad (right-handed).

    Returns
    -------
    ndarray, shape (3, 3)
    """
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    k = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    # R = I + sin(t) K + (1 - cos(t)) K^2
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def homogeneous(rot: np.ndarray, pos: Vec) -> np.ndarray:
    """4x4 homogeneous transform from a rotation matrix and a position, m."""
    t = np.eye(4)
    t[:3, :3] = rot
    t[:3, 3] = pos
    return t


def inverse(t: np.ndarray) -> np.ndarray:
    """Inverse of a 4x4 rigid transform."""
    r = t[:3, :3]
    return homogeneous(r.T, -r.T @ t[:3, 3])


def hinge_transform(origin: Vec, axis: Vec, angle: float) -> np.ndarray:
    """Transform of a rotation by ``angle`` (rad) about the line ``origin`` + s ``axis``."""
    r = rot_axis(axis, angle)
    o = np.asarray(origin, dtype=float)
    return homogeneous(r, o - r @ o)


def face_frame(normal: Vec, up: Vec) -> np.ndarray:
    """Right-handed frame with columns (up, normal x up, normal)."""
    n = np.asarray(normal, dtype=float)
    u = np.asarray(up, dtype=float)
    return np.column_stack([u, np.cross(n, u), n])


def box_vertices(center: Vec, size: Vec) -> np.ndarray:
    """The 8 vertices, shape (8, 3), of an axis-aligned box of edge lengths ``size`` (m)."""
    c = np.asarray(center, dtype=float)
    h = 0.5 * np.asarray(size, dtype=float)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return c + signs * h


def obb_overlap(c0: Vec, r0: np.ndarray, h0: Vec, c1: Vec, r1: np.ndarray, h1: Vec) -> bool:
    """Separating-axis test of two oriented boxes.

    Parameters
    ----------
    c0, c1 : ndarray, shape (3,)
        Box centres, m.
    r0, r1 : ndarray, shape (3, 3)
        Box orientations (columns are the box axes).
    h0, h1 : ndarray, shape (3,)
        Half edge lengths, m.

    Returns
    -------
    bool
        True if the boxes' interiors intersect.
    """
    d = np.asarray(c1) - np.asarray(c0)
    axes = [r0[:, i] for i in range(3)] + [r1[:, i] for i in range(3)]
    for i in range(3):
        for j in range(3):
            cr = np.cross(r0[:, i], r1[:, j])
            if np.linalg.norm(cr) > 1e-9:
                axes.append(cr / np.linalg.norm(cr))
    for ax in axes:
        p0 = np.sum(np.abs(r0.T @ ax) * h0)
        p1 = np.sum(np.abs(r1.T @ ax) * h1)
        if abs(d @ ax) >= p0 + p1:
            return False
    return True


def euler_angles_zyx(rot: np.ndarray) -> tuple[float, float, float]:
    """Yaw, pitch, roll (rad) of ``rot = Rz(yaw) Ry(pitch) Rx(roll)``."""
    yaw = float(np.arctan2(rot[1, 0], rot[0, 0]))
    pitch = float(np.arcsin(np.clip(-rot[2, 0], -1.0, 1.0)))
    roll = float(np.arctan2(rot[2, 1], rot[2, 2]))
    return yaw, pitch, roll
