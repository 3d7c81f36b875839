"""Sensor readings of a simulated robot: the Exudyn readout, the snapshot, the potentiometer."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from multibody._contact import contact_forces
from multibody._exudyn import exu
from multibody._geometry import euler_angles_zyx
from multibody.errors import SettingsError

_OV = exu.OutputVariableType


@dataclass(frozen=True)
class PotentiometerModel:
    """Linear potentiometer with position-dependent Gaussian noise (caller supplies the values).

    ``reading = offset + gain * q + N(0, sigma(q))`` with
    ``sigma(q) = sigma0 + sigma_slope * |q|``, and ``sigma_edge`` instead where
    ``|q| > edge_start`` (the thesis saw very high variance near the end of the range).

    Parameters
    ----------
    gain : float
        Reading per radian, units/rad.
    offset : float
        Reading at q = 0, units.
    sigma0 : float
        Noise standard deviation at q = 0, units.
    sigma_slope : float
        Increase of the standard deviation per radian of |q|, units/rad.
    sigma_edge : float
        Standard deviation beyond ``edge_start``, units.
    edge_start : float
        |q| beyond which ``sigma_edge`` applies, rad.
    """

    gain: float = 1.0
    offset: float = 0.0
    sigma0: float = 0.0
    sigma_slope: float = 0.0
    sigma_edge: float = 0.0
    edge_start: float = np.inf

    def sigma(self, q: np.ndarray) -> np.ndarray:
        """Noise standard deviation at positions ``q`` (rad), units."""
        aq = np.abs(np.asarray(q, dtype=float))
        base = self.sigma0 + self.sigma_slope * aq
        return np.where(aq > self.edge_start, np.maximum(self.sigma_edge, base), base)

    def read(self, q: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Noisy readings for true positions ``q`` (rad)."""
        if not isinstance(rng, np.random.Generator):
            raise SettingsError(f"rng must be a numpy Generator, got {type(rng).__name__}")
        q = np.asarray(q, dtype=float)
        return self.offset + self.gain * q + rng.normal(0.0, 1.0, q.shape) * self.sigma(q)


@dataclass(frozen=True)
class Sensors:
    """One snapshot of the simulated robot's measurements.

    Parameters
    ----------
    time : float
        Simulated time, s.
    q, qd : ndarray, shape (n_joints,)
        True hinge positions, rad, and velocities, rad/s.
    q_target : ndarray, shape (n_joints,)
        Servo set-points after clipping, rad.
    torque : ndarray, shape (n_joints,)
        Servo torques acting on segment b about the hinge axis, N m.
    marker_position : ndarray, shape (3,)
        Position of the marker point (centre of the marker part's segment a), m.
    heading : float
        Yaw of the marker part relative to its start orientation, rad.
    roll, pitch : float
        Roll and pitch of the marker part relative to its start orientation, rad.
    upright : bool
        False when the marker part is flipped (its start "up" axis points below horizontal).
    contact_forces : ndarray, shape (n_contacts, 3)
        Ground reaction force on each corner sphere, N.
    """

    time: float
    q: np.ndarray
    qd: np.ndarray
    q_target: np.ndarray
    torque: np.ndarray
    marker_position: np.ndarray
    heading: float
    roll: float
    pitch: float
    upright: bool
    contact_forces: np.ndarray

    def potentiometer(self, model: PotentiometerModel, rng: np.random.Generator) -> np.ndarray:
        """Hinge positions as potentiometer readings (model parameters from the caller).

        Parameters
        ----------
        model : PotentiometerModel
            Gain, offset and noise parameters.
        rng : numpy.random.Generator
            Random source (seeded by the caller).

        Returns
        -------
        ndarray, shape (n_joints,)
        """
        return model.read(self.q, rng)


class Readout:
    """Reads joints, bodies, marker, contacts and energy of one assembled system.

    Parameters
    ----------
    sys : BuiltSystem
        The system's handles (see ``multibody._build``).
    gravity : float
        Gravitational acceleration, m/s^2 (for the potential energy).
    """

    def __init__(self, sys, gravity: float) -> None:
        self.sys = sys
        self.mbs = sys.mbs
        self.gravity = gravity
        self._marker_ref = sys.body_ref[sys.marker_body][:3, :3]

    def joint_positions(self) -> np.ndarray:
        """Hinge angles, rad."""
        mbs = self.mbs
        return np.array([mbs.GetObjectOutput(s, _OV.Rotation) for s in self.sys.springs])

    def joint_velocities(self) -> np.ndarray:
        """Hinge angular velocities, rad/s."""
        mbs = self.mbs
        qd = [mbs.GetObjectOutput(s, _OV.AngularVelocityLocal) for s in self.sys.springs]
        return np.array(qd).reshape(-1)

    def joint_torques(self) -> np.ndarray:
        """Torques the servos exert on their hinges, N m."""
        mbs = self.mbs
        tq = -np.array([mbs.GetObjectOutput(s, _OV.TorqueLocal) for s in self.sys.springs])
        return tq.reshape(-1)

    def body_pose(self, bi: int) -> tuple[np.ndarray, np.ndarray]:
        """Rotation matrix and position (m) of body ``bi``'s frame."""
        mbs = self.mbs
        nd = self.sys.body_nodes[bi]
        rot = np.asarray(mbs.GetNodeOutput(nd, _OV.RotationMatrix)).reshape(3, 3)
        return rot, np.asarray(mbs.GetNodeOutput(nd, _OV.Position))

    def marker_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Orientation relative to the start and position (m) of the marker point."""
        rot, pos = self.body_pose(self.sys.marker_body)
        return rot @ self._marker_ref.T, pos + rot @ self.sys.marker_local

    def marker_state(self) -> tuple[np.ndarray, float, bool]:
        """Marker position (m), heading (rad, yaw relative to the start) and upright flag."""
        rel, pos = self.marker_pose()
        return pos, float(np.arctan2(rel[1, 0], rel[0, 0])), bool(rel[2, 2] > 0.0)

    def sensors(self, time: float, q_target: np.ndarray) -> Sensors:
        """Snapshot at simulated ``time`` (s) with the clipped set-points ``q_target`` (rad)."""
        rel, pos = self.marker_pose()
        yaw, pitch, roll = euler_angles_zyx(rel)
        return Sensors(
            time=time,
            q=self.joint_positions(),
            qd=self.joint_velocities(),
            q_target=q_target.copy(),
            torque=self.joint_torques(),
            marker_position=pos,
            heading=yaw,
            roll=roll,
            pitch=pitch,
            upright=bool(rel[2, 2] > 0.0),
            contact_forces=contact_forces(self.mbs, self.sys.contacts),
        )

    def energy(self) -> tuple[float, float]:
        """Kinetic and gravitational potential energy (z = 0 datum) of all bodies, J."""
        mbs = self.mbs
        kin = pot = 0.0
        for bi, obj in enumerate(self.sys.body_objects):
            p = mbs.GetObjectParameter(obj, "mass")
            inertia = np.asarray(mbs.GetObjectParameter(obj, "inertia"))
            com = np.asarray(mbs.GetObjectParameter(obj, "centerOfMass"))
            rot, pos = self.body_pose(bi)
            nd = self.sys.body_nodes[bi]
            v = np.asarray(mbs.GetNodeOutput(nd, _OV.Velocity))
            w_loc = np.asarray(mbs.GetNodeOutput(nd, _OV.AngularVelocityLocal))
            j = np.array(
                [
                    [inertia[0], inertia[5], inertia[4]],
                    [inertia[5], inertia[1], inertia[3]],
                    [inertia[4], inertia[3], inertia[2]],
                ]
            )
            v_com = v + rot @ np.cross(w_loc, com)
            kin += 0.5 * p * v_com @ v_com + 0.5 * w_loc @ (j - p * _skew2(com)) @ w_loc
            pot += p * self.gravity * float((pos + rot @ com)[2])
        return float(kin), float(pot)


def _skew2(c: np.ndarray) -> np.ndarray:
    # parallel-axis term: m (|c|^2 I - c c^T); inertia about the reference point -> about the COM
    return -(c @ c * np.eye(3) - np.outer(c, c))
